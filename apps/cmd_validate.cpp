// `tailor validate DIR/decomposition.json` or `tailor validate LOG.h5
// [--step K]`: recomputes from the files alone whether the cycles form a
// pants decomposition of the mesh (for a trajectory log: of one step, or of
// every step). Exit 0 valid, 1 invalid (or unreadable), with the reason.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/map_file_checks.h"
#include "apps/run_folder.h"
#include "apps/validate_facts.h"
#include "apps/validate_map.h"
#include "framework/consistent/consistent_decomposition.h"
#include "framework/consistent/handle_tearing.h"
#include "framework/core/error.h"
#include "framework/io/guarded_read.h"
#include "framework/io/json_file.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/decomposition_io.h"
#include "framework/pd/validate.h"
#include "search/trajectory_log.h"

namespace tailor::apps {
namespace {

struct ValidateOptions {
  std::string input;
  int step = -1;  // trajectory logs: -1 = every step
  bool quiet = false;
};

// A step's mesh: the run-wide vertices restricted to those its faces use.
pd::ValidationReport validate_logged_step(const search::TrajectoryContents& log,
                                          const search::LoggedStep& step) {
  const auto& faces = step.faces.empty() ? log.faces : step.faces;
  std::vector<mesh::Index> new_id(log.positions.size(), mesh::kInvalid);
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<mesh::Index, 3>> tris;
  for (const auto& f : faces) {
    std::array<mesh::Index, 3> t;
    for (int k = 0; k < 3; ++k) {
      if (f[k] < 0 || f[k] >= static_cast<int>(log.positions.size()))
        throw ReadError("a face uses a vertex outside /mesh/vertices");
      if (new_id[f[k]] == mesh::kInvalid) {
        new_id[f[k]] = static_cast<mesh::Index>(positions.size());
        positions.push_back(log.positions[f[k]]);
      }
      t[k] = new_id[f[k]];
    }
    tris.push_back(t);
  }
  mesh::PolygonSoup soup;
  for (const auto& p : positions) soup.points.push_back({p.x(), p.y(), p.z()});
  for (const auto& t : tris) {
    const std::int64_t ids[3] = {t[0], t[1], t[2]};
    soup.add_face(ids, 3);
  }
  mesh::MeshCheckResult check = mesh::check_mesh(soup);
  pd::ValidationReport bad;
  if (!check.ok()) {
    bad.reason = "the step's mesh is unusable: " + check.first_error();
    return bad;
  }
  std::vector<std::vector<mesh::Index>> cycles;
  for (const auto& c : step.cycles) {
    std::vector<mesh::Index> mapped;
    for (int v : c) {
      if (v < 0 || v >= static_cast<int>(new_id.size()) || new_id[v] == mesh::kInvalid) {
        bad.reason = fmt::format("cycle uses vertex {}, which no face of the step uses", v);
        return bad;
      }
      mapped.push_back(new_id[v]);
    }
    cycles.push_back(std::move(mapped));
  }
  std::vector<std::vector<mesh::Index>> boundary_loops;
  for (const auto& l : log.boundary_loops) {
    std::vector<mesh::Index> mapped;
    for (int v : l)
      mapped.push_back(v >= 0 && v < static_cast<int>(new_id.size()) ? new_id[v] : mesh::kInvalid);
    boundary_loops.push_back(std::move(mapped));
  }
  std::vector<pd::Pants> pants;
  for (const auto& p : step.pants) {
    pd::Pants q;
    for (int k = 0; k < 3; ++k) q.slots[k] = {p[k].cycle, p[k].side, p[k].boundary};
    pants.push_back(q);
  }
  return pd::validate_decomposition(*check.mesh, cycles, &pants,
                                    boundary_loops.empty() ? nullptr : &boundary_loops);
}

// Whether two surfaces' logged states have the same PD-graph under the
// correspondence (cycle c <-> c, pants p <-> p, slots with their sides).
std::string consistency_problem(const search::LoggedStep& a, const search::LoggedStep& b) {
  if (a.cycles.size() != b.cycles.size())
    return fmt::format("{} cycles against {} on surface 0", b.cycles.size(), a.cycles.size());
  if (a.pants.size() != b.pants.size())
    return fmt::format("{} pants against {} on surface 0", b.pants.size(), a.pants.size());
  for (std::size_t p = 0; p < a.pants.size(); ++p)
    if (a.pants[p] != b.pants[p])
      return fmt::format("pants {} has other boundary slots than on surface 0", p);
  return {};
}

int run_validate_log(const ValidateOptions& o) {
  std::vector<search::TrajectoryContents> logs;
  try {
    logs.push_back(search::read_trajectory_mesh(o.input, 0));
    for (int s = 1; s < logs[0].n_surfaces; ++s)
      logs.push_back(search::read_trajectory_mesh(o.input, s));
  } catch (const std::exception& e) {
    std::cerr << "invalid: " << e.what() << "\n";
    return 1;
  }
  const int n_steps = logs[0].n_steps, n_surfaces = logs[0].n_surfaces;
  if (o.step >= n_steps) {
    std::cerr << fmt::format("invalid: {}: no step {} (the log has {} steps)\n", o.input, o.step,
                             n_steps);
    return 1;
  }
  const int first = o.step >= 0 ? o.step : 0, last = o.step >= 0 ? o.step : n_steps - 1;
  for (int k = first; k <= last; ++k) {
    std::vector<search::LoggedStep> states;
    for (int s = 0; s < n_surfaces; ++s) {
      const std::string where =
          n_surfaces > 1 ? fmt::format("step {}, surface {}", k, s) : fmt::format("step {}", k);
      pd::ValidationReport r;
      try {
        states.push_back(search::read_trajectory_step(o.input, k, s));
        r = validate_logged_step(logs[s], states.back());
      } catch (const std::exception& e) {
        std::cerr << fmt::format("invalid: {}: {}: {}\n", o.input, where, e.what());
        return 1;
      }
      if (!r.valid) {
        std::cerr << fmt::format("invalid: {}: {}: {}\n", o.input, where, r.reason);
        return 1;
      }
      if (s > 0) {
        const std::string problem = consistency_problem(states[0], states[s]);
        if (!problem.empty()) {
          std::cerr << fmt::format("invalid: {}: {}: not consistent: {}\n", o.input, where,
                                   problem);
          return 1;
        }
      }
      if (!o.quiet)
        std::cout << fmt::format("valid: {}: {}: genus {}, {} boundaries, {} cycles, {} pants{}\n",
                                 o.input, where, r.genus, r.boundaries, r.n_cycles, r.n_patches,
                                 s > 0 ? " (same PD-graph as surface 0)" : "");
    }
  }
  return 0;
}

// The torn handles a decomposition.json records (none for most surfaces).
// \throw nlohmann::json::exception or InvalidInput for a malformed record.
std::vector<consistent::TornCycle> torn_cycles_of(const nlohmann::json& j) {
  std::vector<consistent::TornCycle> cycles;
  constexpr int most = std::numeric_limits<int>::max();
  if (j.contains("torn_handles"))
    for (const auto& t : j.at("torn_handles"))
      cycles.push_back({.cycle = io::json_int(t.at("cycle"), 0, most, "a torn cycle"),
                        .left_boundary = io::json_int(t.at("left_boundary"), 0, most,
                                                      "a torn handle's left boundary"),
                        .right_boundary = io::json_int(t.at("right_boundary"), 0, most,
                                                       "a torn handle's right boundary")});
  return cycles;
}

// Surgery recorded in a decomposition.json: every hole is a boundary of the
// mesh, and every pair is one pants [hole a, hole b, its cycle].
std::string surgery_problem(const nlohmann::json& j, const std::vector<pd::Pants>& pants,
                            const pd::ValidationReport& r,
                            const std::vector<std::vector<mesh::Index>>& boundary_loops) {
  try {
    const std::vector<int> holes =
        io::json_index_list(j.at("hole_boundaries"), io::kMaxIndexLimit, "hole_boundaries");
    std::vector<std::array<int, 2>> pairs;
    for (const auto& p : j.at("pairs")) {
      const std::vector<int> q =
          io::json_index_list(p, io::kMaxIndexLimit, fmt::format("pairs[{}]", pairs.size()));
      if (q.size() != 2) return fmt::format("pair {} is not two point indices", pairs.size());
      pairs.push_back({q[0], q[1]});
    }
    std::vector<int> cycles;
    for (const auto& c : j.at("pair_cycles"))  // -1: the surface is one pants
      cycles.push_back(io::json_int(c, -1, std::numeric_limits<int>::max(),
                                    fmt::format("pair_cycles[{}]", cycles.size())));
    for (int h : holes) {
      if (h < 0 || h >= r.boundaries)
        return fmt::format("hole boundary {} is not a boundary of the mesh ({} boundaries)", h,
                           r.boundaries);
      // A hole is the one-ring of a removed vertex (or of its split edges):
      // a short loop, never a large opening.
      if (h < static_cast<int>(boundary_loops.size()) && boundary_loops[h].size() > 64)
        return fmt::format("hole boundary {} has {} vertices: not a one-ring hole", h,
                           boundary_loops[h].size());
    }
    if (pairs.size() != cycles.size()) return "one cycle per surgery pair is needed";
    for (std::size_t q = 0; q < pairs.size(); ++q) {
      const int a = pairs[q][0], b = pairs[q][1];
      if (a < 0 || b < 0 || a >= static_cast<int>(holes.size()) ||
          b >= static_cast<int>(holes.size()))
        return fmt::format("pair {} names a point without a hole", q);
      bool found = false;
      for (const pd::Pants& p : pants) {
        int hits = 0;
        for (const auto& s : p.slots)
          hits += (!s.is_cycle() && (s.boundary == holes[a] || s.boundary == holes[b])) ||
                  (cycles[q] >= 0 && s.cycle == cycles[q]);
        found = found || hits == (cycles[q] >= 0 ? 3 : 2);  // -1: the surface is one pants
      }
      if (!found)
        return fmt::format("pair {} (holes {} and {}) is not one pants with cycle {}", q, holes[a],
                           holes[b], cycles[q]);
    }
  } catch (const nlohmann::json::exception& e) {
    return fmt::format("malformed surgery record ({})", e.what());
  } catch (const InvalidInput& e) {
    return fmt::format("malformed surgery record ({})", e.what());
  }
  return {};
}

int run_validate_one(const std::string& path, bool quiet, pd::DecompositionFile* out);

// The problem of a consistent (or map) folder's correspondence.json against
// the surfaces' decompositions (read and checked), "" when none: the schema
// and its version; what Correspondence::from_json checks (exact integers,
// 32-bit indices, the shape); one entry per surface, whose cut and boundary
// loops are loops (3 vertices at least) of vertex ids of that surface's mesh,
// cut loops given wherever the surface has a genus to cut; every pairing
// step (i, j) positions in Algorithm 1's list W (0 <= i < j < |W|, which
// shrinks by one per step, from the initial boundaries), no more steps than
// the surfaces need.
std::string correspondence_problem(const std::filesystem::path& path,
                                   const std::vector<pd::DecompositionFile>& files) {
  try {
    const nlohmann::json j = io::read_json_file(path.string(), "correspondence");
    if (!j.is_object()) return "not a JSON object";
    if (j.value("schema", "") != "tailor-correspondence")
      return "not a Tailor correspondence (schema is not tailor-correspondence)";
    io::json_integer(j.contains("schema_version") ? j.at("schema_version") : nlohmann::json(), 1, 1,
                     "'schema_version' (this tailor reads version 1)");
    const consistent::Correspondence c = consistent::Correspondence::from_json(j);
    if (c.surfaces.size() != files.size())
      return fmt::format("{} surfaces for {} decompositions", c.surfaces.size(), files.size());
    for (std::size_t k = 0; k < files.size(); ++k) {
      const nlohmann::json& dec = files[k].json;
      const std::int64_t n = io::json_integer(dec.at("vertices"), 0, io::kMaxIndexLimit,
                                              "the decomposition's 'vertices'");
      const std::int64_t genus =
          io::json_integer(dec.at("genus"), 0, io::kMaxIndexLimit, "the decomposition's 'genus'");
      const consistent::SurfaceCorrespondence& s = c.surfaces[k];
      if (genus > 0 && s.cut_loops.empty())
        return fmt::format("surface {} has no cut loops, but its surface has genus {}", k, genus);
      for (const auto& [name, loops] :
           {std::pair{"cut_loops", &s.cut_loops}, std::pair{"boundary_loops", &s.boundary_loops}})
        for (std::size_t l = 0; l < loops->size(); ++l) {
          const auto& loop = (*loops)[l];
          if (loop.size() < 3)
            return fmt::format("surface {} {}[{}] has {} vertices (a loop has 3 at least)", k, name,
                               l, loop.size());
          for (std::size_t i = 0; i < loop.size(); ++i)
            if (loop[i] >= n)
              return fmt::format("surface {} {}[{}][{}] is vertex {}, but its mesh has {} vertices",
                                 k, name, l, i, loop[i], n);
        }
    }
    if (!c.pairing.empty() && !c.surfaces.empty()) {
      const nlohmann::json& first = j.at("surfaces").at(0);
      const std::int64_t w0 =
          first.contains("initial_boundaries") && first.at("initial_boundaries").is_array()
              ? static_cast<std::int64_t>(first.at("initial_boundaries").size())
              : static_cast<std::int64_t>(2 * c.surfaces[0].cut_loops.size() +
                                          c.surfaces[0].boundary_loops.size());
      if (static_cast<std::int64_t>(c.pairing.size()) > std::max<std::int64_t>(0, w0 - 3))
        return fmt::format("{} pairing steps for {} initial boundaries (at most {})",
                           c.pairing.size(), w0, std::max<std::int64_t>(0, w0 - 3));
      for (std::size_t step = 0; step < c.pairing.size(); ++step) {
        const auto [i, jj] = c.pairing[step];
        const std::int64_t w = w0 - static_cast<std::int64_t>(step);
        if (!(i >= 0 && i < jj && jj < w))
          return fmt::format("pairing step {} is [{}, {}], not two positions i < j of {}", step, i,
                             jj, w);
      }
    }
  } catch (const nlohmann::json::exception& e) {
    return fmt::format("malformed ({})", e.what());
  } catch (const std::exception& e) {
    const std::string what = e.what();
    const std::string prefix = path.string() + ": ";
    return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
  }
  return {};
}

// A consistent output folder's consistent.json (or the folder): every
// surface's decomposition valid, and all of them with the same PD-graph.
int run_validate_consistent(const ValidateOptions& o, const std::filesystem::path& summary) {
  nlohmann::json j;
  try {
    j = io::read_json_file(summary.string(), "consistent summary");
    if (j.value("schema", "") != "tailor-consistent")
      throw ReadError(fmt::format("{}: not a consistent.json (schema is not tailor-consistent)",
                                  summary.string()));
  } catch (const std::exception& e) {
    std::cerr << "invalid: " << e.what() << "\n";
    return 1;
  }
  std::vector<pd::DecompositionFile> files;
  try {
    for (const auto& s : j.at("surfaces")) {
      const std::string dec =
          (summary.parent_path() / s.at("decomposition").get<std::string>()).string();
      files.emplace_back();
      if (run_validate_one(dec, o.quiet, &files.back()) != 0) return 1;
    }
  } catch (const nlohmann::json::exception& e) {
    std::cerr << fmt::format("invalid: {}: malformed ({})\n", summary.string(), e.what());
    return 1;
  }
  // Surfaces of different genus: a torn handle's cycle stands for two holes
  // of the others, so each surface is compared as it was torn.
  std::vector<std::vector<pd::Pants>> torn(files.size());
  std::vector<std::size_t> shared_cycles(files.size());
  bool any_torn = false;
  for (std::size_t k = 0; k < files.size(); ++k) {
    std::vector<consistent::TornCycle> cycles;
    try {
      cycles = torn_cycles_of(files[k].json);
      torn[k] =
          consistent::torn_pants(files[k].pants, static_cast<int>(files[k].cycles.size()), cycles);
    } catch (const std::exception& e) {
      std::cerr << fmt::format("invalid: {}: surface {}: malformed torn_handles ({})\n",
                               summary.string(), k, e.what());
      return 1;
    }
    shared_cycles[k] = files[k].cycles.size() - cycles.size();
    any_torn = any_torn || !cycles.empty();
  }
  for (std::size_t k = 1; k < files.size(); ++k) {
    std::string problem;
    if (shared_cycles[k] != shared_cycles[0])
      problem = fmt::format("{} cycles against {} on surface 0 (torn handles not counted)",
                            shared_cycles[k], shared_cycles[0]);
    else if (torn[k] != torn[0])
      problem = "its pants have other boundary slots than surface 0's (another PD-graph)";
    if (!problem.empty()) {
      std::cerr << fmt::format("invalid: {}: surface {} is not consistent: {}\n", summary.string(),
                               k, problem);
      return 1;
    }
  }
  // The correspondence the folder records (consistent.json names it).
  {
    std::string name;
    if (j.contains("correspondence") && j.at("correspondence").is_string())
      name = j.at("correspondence").get<std::string>();
    else if (j.contains("correspondence"))
      name = "?";
    const std::filesystem::path rel(name);
    if (!name.empty() && (rel.is_absolute() || name.find("..") != std::string::npos ||
                          !j.at("correspondence").is_string())) {
      std::cerr << fmt::format("invalid: {}: 'correspondence' is not a file name in the folder\n",
                               summary.string());
      return 1;
    }
    const std::filesystem::path corr =
        summary.parent_path() / (name.empty() ? "correspondence.json" : name);
    if (!name.empty() || std::filesystem::exists(corr))
      if (const std::string problem = correspondence_problem(corr, files); !problem.empty()) {
        std::cerr << fmt::format("invalid: {}: {}\n", corr.string(), problem);
        return 1;
      }
  }
  if (!o.quiet)
    std::cout << fmt::format("valid: {}: {} consistent decompositions (same PD-graph{})\n",
                             summary.string(), files.size(),
                             any_torn ? ", torn handles as the others' surgery holes" : "");
  return 0;
}

// Reads the .h5 file once in a guarded child first (libhdf5 itself may crash
// or hang on a corrupt file); false after printing why it cannot be read.
bool hdf5_file_is_safe(const std::string& path) {
  try {
    io::guard_hdf5_file(path);
    return true;
  } catch (const std::exception& e) {
    std::cerr << "invalid: " << e.what() << "\n";
    return false;
  }
}

// A map folder (`tailor map` output): its consistent decompositions (unless
// the map was made `--from` another folder into this one), then the map.
int run_validate_map_folder(const ValidateOptions& o, const std::filesystem::path& dir) {
  if (std::filesystem::exists(dir / "consistent.json"))
    if (const int r = run_validate_consistent(o, dir / "consistent.json"); r != 0) return r;
  std::string map_file;
  try {
    const nlohmann::json m = io::read_json_file((dir / "metrics.json").string(), "map metrics");
    // What the viewer and the summary show must be numbers, never text.
    if (std::string why; !metrics_are_numeric(m, &why)) {
      std::cerr << fmt::format("invalid: {}: {}\n", (dir / "metrics.json").string(), why);
      return 1;
    }
    map_file = (dir / m.at("files").at("map").get<std::string>()).string();
  } catch (const nlohmann::json::exception& e) {
    std::cerr << fmt::format("invalid: {}: malformed ({})\n", (dir / "metrics.json").string(),
                             e.what());
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "invalid: " << e.what() << "\n";
    return 1;
  }
  if (!hdf5_file_is_safe(map_file)) return 1;
  return run_validate_map(map_file, o.quiet);
}

int run_validate(const ValidateOptions& o) {
  // A folder (or a file in one) must be complete and of one run; a log or
  // map file given by itself is read as it is (a killed run keeps its log).
  if (std::filesystem::path(o.input).extension() != ".h5") {
    const std::string problem = std::filesystem::is_directory(o.input)
                                    ? run_folder_problem(o.input)
                                    : run_folder_problem_of_file(o.input);
    if (!problem.empty()) {
      std::cerr << "invalid: " << problem << "\n";
      return 1;
    }
  }
  if (std::filesystem::path(o.input).extension() == ".h5") {
    if (!hdf5_file_is_safe(o.input)) return 1;
    return is_map_file(o.input) ? run_validate_map(o.input, o.quiet) : run_validate_log(o);
  }
  if (std::filesystem::is_directory(o.input) &&
      std::filesystem::exists(std::filesystem::path(o.input) / "metrics.json") &&
      (std::filesystem::exists(std::filesystem::path(o.input) / "consistent.json") ||
       !std::filesystem::exists(std::filesystem::path(o.input) / "decomposition.json")))
    return run_validate_map_folder(o, o.input);
  if (std::filesystem::is_directory(o.input) &&
      std::filesystem::exists(std::filesystem::path(o.input) / "consistent.json"))
    return run_validate_consistent(o, std::filesystem::path(o.input) / "consistent.json");
  if (std::filesystem::path(o.input).filename() == "consistent.json")
    return run_validate_consistent(o, o.input);
  if (o.step >= 0) {
    std::cerr << "invalid: --step applies to trajectory logs (.h5)\n";
    return 1;
  }
  if (std::filesystem::is_directory(o.input)) {  // a `decompose` output folder
    const std::filesystem::path dec = std::filesystem::path(o.input) / "decomposition.json";
    if (!std::filesystem::exists(dec)) {
      std::cerr << fmt::format(
          "invalid: {}: not a Tailor output folder (no decomposition.json or consistent.json)\n",
          o.input);
      return 1;
    }
    return run_validate_one(dec.string(), o.quiet, nullptr);
  }
  return run_validate_one(o.input, o.quiet, nullptr);
}

int run_validate_one(const std::string& path, bool quiet, pd::DecompositionFile* out) {
  pd::DecompositionFile local;
  pd::DecompositionFile& file = out ? *out : local;
  mesh::TriangleMesh m;
  try {
    file = pd::read_decomposition_json(path);
    m = mesh::load_mesh(file.mesh_path);
  } catch (const std::exception& e) {
    std::cerr << "invalid: " << e.what() << "\n";
    return 1;
  }
  const pd::ValidationReport r =
      pd::validate_decomposition(m, file.cycles, file.pants.empty() ? nullptr : &file.pants,
                                 file.boundary_loops.empty() ? nullptr : &file.boundary_loops);
  if (!r.valid) {
    std::cerr << fmt::format("invalid: {}: {}\n", path, r.reason);
    return 1;
  }
  if (file.json.contains("surgery")) {
    // A torn handle's two sides are holes of the surgery record: check the
    // pants as the torn surface has them.
    std::vector<pd::Pants> pants = file.pants;
    pd::ValidationReport torn_report = r;
    try {
      const std::vector<consistent::TornCycle> torn = torn_cycles_of(file.json);
      pants = consistent::torn_pants(file.pants, static_cast<int>(file.cycles.size()), torn);
      torn_report.boundaries += 2 * static_cast<int>(torn.size());
    } catch (const std::exception& e) {
      std::cerr << fmt::format("invalid: {}: malformed torn_handles ({})\n", path, e.what());
      return 1;
    }
    const std::string problem =
        surgery_problem(file.json.at("surgery"), pants, torn_report, file.boundary_loops);
    if (!problem.empty()) {
      std::cerr << fmt::format("invalid: {}: surgery: {}\n", path, problem);
      return 1;
    }
  }
  // What the file records beyond the cycles: counts, genus, costs, version.
  if (const std::string problem = recorded_facts_problem(file.json, m, file.cycles, r);
      !problem.empty()) {
    std::cerr << fmt::format("invalid: {}: {}\n", path, problem);
    return 1;
  }
  if (!quiet)
    std::cout << fmt::format(
        "valid: {}: genus {}, {} boundaries, {} cycles, {} pants (each Euler "
        "characteristic -1 with 3 boundary loops)\n",
        path, r.genus, r.boundaries, r.n_cycles, r.n_patches);
  return 0;
}

}  // namespace

Runner add_validate_command(CLI::App& app) {
  auto o = std::make_shared<ValidateOptions>();
  CLI::App* sub = app.add_subcommand("validate", "Check a decomposition.json independently");
  sub->add_option("file", o->input,
                  "decomposition.json, a trajectory log or map (.h5), or an output folder of "
                  "consistent or map")
      ->required();
  sub->add_option("--step", o->step,
                  "Trajectory logs: validate only this step (default: every step)");
  sub->add_flag("-q,--quiet", o->quiet, "Print nothing when valid");
  return [o] { return run_validate(*o); };
}

}  // namespace tailor::apps
