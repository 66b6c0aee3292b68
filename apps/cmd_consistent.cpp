// `tailor consistent A B [C ...] --out DIR`: consistent pants decompositions
// of N >= 2 surfaces of the same topology (paper §4): corresponding initial
// boundaries (matched automatically, or from loops files / a correspondence
// file), the same pairing sequence on every surface, then one search in
// which every move is applied to all surfaces and the summed cost decides.
// DIR gets a folder per surface (the files `decompose` writes, pants
// coloured alike across surfaces), correspondence.json, consistent.json and
// the shared trajectory.h5.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include <fmt/format.h>

#include "apps/commands.h"
#include "apps/consistent_run.h"
#include "apps/profile_output.h"
#include "apps/run_folder.h"
#include "apps/run_options.h"
#include "framework/consistent/consistent_decomposition.h"
#include "framework/consistent/extremity_surgery.h"
#include "framework/consistent/surgery.h"
#include "framework/core/error.h"
#include "framework/core/run_id.h"
#include "framework/io/atomic_file.h"
#include "framework/io/json_file.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/cut_system.h"
#include "framework/pd/decomposition_io.h"
#include "framework/pd/pd_graph.h"
#include "framework/pd/validate.h"
#include "framework/topology/topology.h"
#include "search/log_observer.h"
#include "search/search.h"
#include "search/search_driver.h"
#include "search/sha256.h"
#include "search/trajectory_log.h"

namespace tailor::apps {
namespace {

namespace fs = std::filesystem;

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// "DIR/<k>-<stem>": one folder per surface, unique even for equal file names.
std::string surface_folder(const std::string& out, int k, const std::string& input) {
  return (fs::path(out) / fmt::format("{}-{}", k, fs::path(input).stem().string())).string();
}

consistent::Correspondence read_correspondence(const std::string& path) {
  const nlohmann::json j = io::read_json_file(path, "correspondence file");
  try {
    return consistent::Correspondence::from_json(j);
  } catch (const InvalidInput& e) {
    throw InvalidInput(fmt::format("{}: {}", path, e.what()));
  }
}

std::size_t landmarks_count(const std::vector<std::vector<consistent::SurgeryPoint>>& landmarks) {
  return landmarks.empty() ? 0 : landmarks[0].size();
}

}  // namespace

ConsistentOutputs run_consistent(const ConsistentCliOptions& c, const CLI::App& app) {
  const RunOptions& o = c.run;
  const auto threads = limit_threads(o.threads);
  auto log = [&](const std::string& s) {
    if (!o.quiet) std::cerr << s << "\n";
  };
  const int n = static_cast<int>(c.inputs.size());
  // Everything that can be checked before work starts is checked here.
  if (n < 2) throw InvalidInput("consistent needs at least two surfaces");
  const nlohmann::json strategy_opts = strategy_options(o, app);
  std::unique_ptr<search::SearchStrategy> strategy = search::make_strategy(o.search, strategy_opts);
  search::SearchOptions sopts = search_options(o);
  sopts.surface_weights = c.weights;
  if (!(c.cycle_matching >= 0) || !std::isfinite(c.cycle_matching))
    throw InvalidInput(
        fmt::format("--cycle-matching must be a number >= 0, not {}", c.cycle_matching));
  sopts.cycle_matching = c.cycle_matching;
  if (!c.weights.empty() && static_cast<int>(c.weights.size()) != n)
    throw InvalidInput(fmt::format("--weights: {} weights for {} surfaces", c.weights.size(), n));
  std::string why;
  if (!sopts.is_valid(&why)) throw InvalidInput(why);
  const nlohmann::json copts = criterion_options(o, app);
  consistent::ConsistentOptions copt;
  copt.initial = initial_options(o);
  copt.loop_transfer = consistent::parse_loop_transfer(c.loop_transfer);
  copt.arc_guide = consistent::parse_arc_guide(c.arc_guide);
  copt.match_resolution = parse_on_off(c.match_resolution, "--match-resolution");
  if (!c.loops_files.empty()) {
    if (static_cast<int>(c.loops_files.size()) != n)
      throw InvalidInput(
          fmt::format("--loops: {} files for {} surfaces (give one per surface, in "
                      "the surfaces' order)",
                      c.loops_files.size(), n));
    for (const auto& f : c.loops_files) copt.given_loops.push_back(pd::read_loops_file(f));
    for (int k = 1; k < n; ++k)
      if (copt.given_loops[k].size() != copt.given_loops[0].size())
        throw InvalidInput(
            fmt::format("--loops: {} has {} loops but {} has {}: the loops files "
                        "must list corresponding loops",
                        c.loops_files[k], copt.given_loops[k].size(), c.loops_files[0],
                        copt.given_loops[0].size()));
  }
  if (!c.correspondence_file.empty()) {
    copt.correspondence = read_correspondence(c.correspondence_file);
    if (!c.loops_files.empty() && !copt.correspondence->surfaces.empty())
      throw InvalidInput(
          "--correspondence gives the loops and so does --loops: use one (a correspondence file "
          "with landmarks only may be combined with --loops)");
  }
  const int auto_points = consistent::parse_auto_surgery(o.surgery_file);
  if (!o.surgery_file.empty() && auto_points == 0)
    copt.surgery = consistent::read_surgery_file(o.surgery_file, n);
  // --landmarks: surgery points after the plan's own (per surface, in order),
  // and, without a correspondence file, the alignment's landmarks.
  std::vector<std::vector<consistent::SurgeryPoint>> landmarks;
  std::string landmarks_file = c.landmarks_file;
  // `map`: a --correspondence file of landmarks only is taken as --landmarks
  // (a map that honours the user's landmarks exactly, not only in alignment).
  if (landmarks_file.empty() && c.landmark_holes && copt.correspondence &&
      copt.correspondence->surfaces.empty() && !copt.correspondence->landmarks.empty()) {
    landmarks_file = c.correspondence_file;
    log(
        fmt::format("{}: landmarks only: they are punched as surgery holes and mapped exactly "
                    "(as --landmarks)",
                    landmarks_file));
  }
  if (!landmarks_file.empty()) {
    const consistent::Correspondence given = read_correspondence(landmarks_file);
    if (!given.surfaces.empty() || given.landmarks.empty())
      throw InvalidInput(
          fmt::format("--landmarks: {} must hold \"landmarks\" only (loops go in --correspondence)",
                      landmarks_file));
    if (static_cast<int>(given.landmarks.size()) != n)
      throw InvalidInput(fmt::format("{}: landmarks for {} surfaces, not {}", landmarks_file,
                                     given.landmarks.size(), n));
    landmarks = given.landmarks;
    if (!copt.correspondence) {
      consistent::Correspondence align;
      align.landmarks = landmarks;
      copt.correspondence = align;
    }
  }
  auto add_landmark_points = [&] {
    if (landmarks.empty()) return;
    if (copt.surgery.empty()) copt.surgery.assign(n, {});
    for (int k = 0; k < n; ++k)
      copt.surgery[k].points.insert(copt.surgery[k].points.end(), landmarks[k].begin(),
                                    landmarks[k].end());
  };
  if (auto_points == 0) add_landmark_points();
  if (!copt.is_valid(&why)) throw InvalidInput(why);

  core::Profile profile(o.profile);  // the whole joint run
  const core::ProfileScope profile_scope(&profile);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<mesh::TriangleMesh> meshes;
  std::vector<topology::SurfaceType> types;
  for (int k = 0; k < n; ++k) {
    std::vector<mesh::MeshProblem> warnings;
    meshes.push_back(mesh::load_mesh(
        c.inputs[k], {.keep_largest_component = o.largest_component, .reorient = o.reorient},
        &warnings));
    for (const auto& w : warnings) log(fmt::format("warning: {}: {}", c.inputs[k], w.message));
    const topology::Topology topo = topology::compute_topology(meshes.back());
    if (copt.surgery.empty() && auto_points == 0 && !topo.type.admits_pants_decomposition())
      throw InvalidInput(
          fmt::format("{}: {} (surgery points, --surgery, would make it decomposable)", c.inputs[k],
                      topo.type.why_no_decomposition()));
    types.push_back(topo.type);
    log(fmt::format("surface {}: {}: {} vertices, {} faces, genus {}, {} boundaries", k,
                    c.inputs[k], meshes.back().n_vertices(), meshes.back().n_faces(),
                    topo.type.genus, topo.type.boundaries));
  }
  if (auto_points > 0) {
    std::vector<const mesh::TriangleMesh*> all;
    for (const auto& m : meshes) all.push_back(&m);
    copt.surgery = consistent::extremity_surgery_plans(all, auto_points, copt.alignment);
    // An automatic point near a landmark (within 4 mean edges, on any
    // surface) is left out on every surface: the landmark's hole already
    // opens that extremity, and two holes there would touch.
    if (!landmarks.empty()) {
      std::vector<char> drop(copt.surgery[0].points.size(), 0);
      for (int k = 0; k < n; ++k) {
        const double near = 4 * mesh::mean_edge_length(meshes[k]);
        std::vector<Eigen::Vector3d> at;  // the landmarks' vertices, snapped once
        for (std::size_t l = 0; l < landmarks[k].size(); ++l)
          at.push_back(meshes[k].position(
              consistent::snap_point(meshes[k], landmarks[k][l], fmt::format("landmark {}", l))));
        for (std::size_t i = 0; i < drop.size(); ++i) {
          const Eigen::Vector3d x = meshes[k].position(consistent::snap_point(
              meshes[k], copt.surgery[k].points[i], fmt::format("surgery point {}", i)));
          for (const Eigen::Vector3d& y : at)
            if ((y - x).norm() < near) drop[i] = 1;
        }
      }
      // The landmarks count towards the N holes of auto:N: automatic points
      // are matched by the alignment only, and beside a semantic
      // correspondence a mismatched extremity pair distorts the whole map
      // (bob / donut with 9 landmarks: symmetric Dirichlet 5.9 alone, 2e7
      // with 6 more extremity points).
      const std::size_t wanted = static_cast<std::size_t>(auto_points) > landmarks[0].size()
                                     ? static_cast<std::size_t>(auto_points) - landmarks[0].size()
                                     : 0;
      std::size_t kept_count = 0;
      for (std::size_t i = 0; i < drop.size(); ++i)
        if (!drop[i] && kept_count++ >= wanted) drop[i] = 2;
      for (int k = 0; k < n; ++k) {
        std::vector<consistent::SurgeryPoint> kept;
        for (std::size_t i = 0; i < drop.size(); ++i)
          if (!drop[i]) kept.push_back(copt.surgery[k].points[i]);
        copt.surgery[k].points = std::move(kept);
      }
      const long near_landmark = std::count(drop.begin(), drop.end(), 1);
      if (near_landmark > 0)
        log(fmt::format("surgery: {} automatic point{} left out beside landmarks", near_landmark,
                        near_landmark == 1 ? "" : "s"));
    }
    add_landmark_points();
    if (!copt.is_valid(&why)) throw InvalidInput(why);
    const std::size_t automatic = copt.surgery[0].points.size() - landmarks_count(landmarks);
    log(fmt::format("surgery: {} point{} at the surfaces' extremities{}", automatic,
                    automatic == 1 ? "" : "s",
                    landmarks.empty() ? ""
                                      : fmt::format(", {} at landmarks (auto:{} counts both)",
                                                    landmarks_count(landmarks), auto_points)));
  }
  const double read_seconds = since(t0);
  for (int k = 1; k < n && c.refuse_torn_handles; ++k)
    if (types[k].genus != types[0].genus)
      throw InvalidInput(fmt::format(
          "the surfaces have different genus ({} and {}): a map needs the same genus (tailor "
          "consistent matches them by tearing handles, but maps between torn and untorn "
          "surfaces are not supported yet)",
          types[0].genus, types[k].genus));

  std::unique_ptr<criteria::Criterion> criterion = criteria::make_criterion(o.criterion, copts);
  copt.initial.progress = [&](const std::string& s) { log("  surface 0: " + s); };
  std::vector<const mesh::TriangleMesh*> ptrs;
  for (const auto& m : meshes) ptrs.push_back(&m);
  consistent::ConsistentResult init =
      consistent::consistent_initial_decomposition(ptrs, *criterion, copt);
  for (const auto& w : init.correspondence.warnings) log("warning: " + w);
  const bool torn = !init.tears.empty();
  if (torn && c.refuse_torn_handles)
    throw InvalidInput(
        "the surfaces have different genus: their consistent decomposition tears handles "
        "(tailor consistent does it), but maps between torn and untorn surfaces are not "
        "supported yet");
  for (int k = 0; k < n && torn; ++k)
    if (!init.tears[k].empty())
      log(fmt::format("surface {}: {} handle{} torn to stand for surgery pairs", k,
                      init.tears[k].loops.size(), init.tears[k].loops.size() == 1 ? "" : "s"));
  for (int k = 0; k < n; ++k)
    if (init.resolution_splits[k] > 0)
      log(
          fmt::format("surface {}: coarser than the finest surface: refined first by {} edge "
                      "splits (--match-resolution)",
                      k, init.resolution_splits[k]));
  for (int k = 1; k < n; ++k)
    if (init.correspondence.mode == "automatic")
      log(fmt::format(
          "surface {}: aligned to surface 0 (Chamfer {:.4f} of its radius); cut loops "
          "{}{}",
          k, init.correspondence.surfaces[k].chamfer, init.correspondence.surfaces[k].loops,
          init.correspondence.surfaces[k].arc_guided
              ? "; Algorithm 1 follows surface 0's connecting paths"
              : ""));
  std::vector<double> initial_costs;
  for (int k = 0; k < n; ++k) {
    init.decompositions[k].timings.insert(init.decompositions[k].timings.begin(),
                                          {"read", read_seconds});
    initial_costs.push_back(init.decompositions[k].total_cost);
  }
  log(fmt::format("consistent initial decomposition: {} cycles and {} pants per surface, {:.2f} s",
                  init.decompositions[0].cycles.size(), init.decompositions[0].pants.size(),
                  init.seconds));

  nlohmann::json config = run_config(o, *criterion, copts, strategy_opts, sopts);
  config["surfaces"] = c.inputs;
  config["weights"] = c.weights;
  config["cycle_matching"] = sopts.cycle_matching;
  config["correspondence"] = c.correspondence_file;
  config["landmarks"] = landmarks_file;
  config["loops"] = c.loops_files;
  config["correspondence_mode"] = init.correspondence.mode;
  config["loop_transfer"] = c.loop_transfer;
  config["arc_guide"] = c.arc_guide;
  config["match_resolution"] = c.match_resolution;

  // The output folder exists from here on, so an interrupted run keeps its log.
  pd::prepare_output_folder(c.out);
  begin_run_folder(c.out, c.run_command);  // marked in progress (apps/run_folder.h)
  std::unique_ptr<search::TrajectoryLog> trajectory;
  std::unique_ptr<search::LoggingObserver> observer;
  // The state takes the decompositions over (no copy of the meshes); their
  // timings are kept for the outputs.
  std::vector<std::vector<std::pair<std::string, double>>> initial_timings;
  for (const auto& d : init.decompositions) initial_timings.push_back(d.timings);
  const search::SearchState initial = search::make_state(std::move(init.decompositions), c.weights);
  if (!copt.surgery.empty())  // each surgery pair stays one pants with its two holes
    sopts.frozen_cycles = init.correspondence.surfaces[0].pair_cycles;
  sopts.move_guide = consistent::move_guides(init);  // moves follow surface 0's, as Algorithm 1
  std::string log_path;
  if (!o.no_log) {
    log_path = o.log_path.empty() ? (fs::path(c.out) / "trajectory.h5").string() : o.log_path;
    if (auto parent = fs::path(log_path).parent_path(); !parent.empty())
      fs::create_directories(parent);
    std::vector<search::RunInfo> infos;
    for (int k = 0; k < n; ++k)
      infos.push_back({.input_path = fs::absolute(c.inputs[k]).string(),
                       .input_sha256 = search::sha256_of_file(c.inputs[k]),
                       .input_vertices = meshes[k].n_vertices(),
                       .input_faces = meshes[k].n_faces(),
                       .genus = types[k].genus,
                       .boundaries = types[k].boundaries,
                       .config_json = config.dump()});
    trajectory = std::make_unique<search::TrajectoryLog>(log_path, infos);
    observer = std::make_unique<search::LoggingObserver>(*trajectory, initial);
  }
  sopts.progress = [&](const std::string& s) { log("  " + s); };
  const auto ts = std::chrono::steady_clock::now();
  const search::SearchResult sr = strategy->run(initial, *criterion, sopts, observer.get());
  const std::vector<double> matching_scales = search::cycle_matching_scales(initial);
  const double initial_total =
      initial.total_cost +
      sopts.cycle_matching * search::cycle_matching_term(initial, matching_scales);
  const double search_seconds = since(ts);
  if (o.search != "none")
    log(fmt::format(
        "search {}: {} after {} accepted steps, {} moves evaluated ({} reused); best is step {} "
        "with summed total {:.6g} ({:.2f} s)",
        o.search, search::to_string(sr.status), sr.accepted_steps, sr.evaluated, sr.reused,
        sr.best_step, sr.best.total_cost, search_seconds));

  // Self-check before the outputs are written: every surface valid, same PD-graph.
  std::vector<pd::Decomposition> decs;
  for (int k = 0; k < n; ++k) {
    pd::Decomposition dec = sr.best_surface(k);
    dec.timings = initial_timings[k];
    dec.timings.push_back({"search", search_seconds});
    const auto tv = std::chrono::steady_clock::now();
    const pd::ValidationReport report = pd::validate_decomposition(
        mesh::TriangleMesh(dec.positions.to_vector(), dec.triangles.to_vector()), dec.cycles,
        &dec.pants, &dec.boundary_loops);
    if (!report.valid)
      throw AlgorithmError(
          fmt::format("internal check failed on surface {}: {}", k, report.reason));
    if (k > 0 && dec.pants != decs[0].pants)  // Pants compare slot by slot
      throw AlgorithmError(fmt::format("internal check failed: surface {} is not consistent", k));
    dec.timings.push_back({"self_check", since(tv)});
    decs.push_back(std::move(dec));
  }
  // Torn surfaces are written glued back: each torn handle is a cycle again.
  std::vector<pd::Decomposition> written;
  std::vector<std::vector<consistent::TornCycle>> torn_cycles(n);
  for (int k = 0; k < n; ++k) {
    if (!torn || init.tears[k].empty()) continue;
    if (written.empty()) written.resize(n);
    const auto tv = std::chrono::steady_clock::now();
    written[k] = consistent::glue_torn_handles(decs[k], init.tears[k], *criterion);
    const pd::Decomposition& g = written[k];
    const pd::ValidationReport report = pd::validate_decomposition(
        mesh::TriangleMesh(g.positions.to_vector(), g.triangles.to_vector()), g.cycles, &g.pants,
        &g.boundary_loops);
    if (!report.valid)
      throw AlgorithmError(
          fmt::format("internal check failed on surface {} with its torn handles glued back: {}", k,
                      report.reason));
    const int shared = static_cast<int>(decs[k].cycles.size());
    for (int t = 0; t < static_cast<int>(init.tears[k].loops.size()); ++t)
      torn_cycles[k].push_back({.cycle = shared + t,
                                .left_boundary = g.boundaries + 2 * t,
                                .right_boundary = g.boundaries + 2 * t + 1});
    if (consistent::torn_pants(g.pants, static_cast<int>(g.cycles.size()), torn_cycles[k]) !=
        decs[0].pants)
      throw AlgorithmError(fmt::format(
          "internal check failed: surface {} with its torn handles glued back is not consistent",
          k));
    written[k].timings.back().second += since(tv);
  }
  if (trajectory) observer->write_final_mesh(sr.best);
  core::profile_count("moves_evaluated", sr.evaluated);
  const std::map<std::string, double> profile_now =
      profile_values(profile, {{"read", read_seconds}, {"search", search_seconds}});
  if (trajectory) {
    trajectory->write_profile(profile_now);
    trajectory->finish(sr.best_step, sr.best.total_cost, sr.status);
  }

  std::vector<std::string> folders, names;
  for (int k = 0; k < n; ++k) {
    folders.push_back(surface_folder(c.out, k, c.inputs[k]));
    names.push_back(fs::path(folders[k]).filename().string());
  }
  nlohmann::json search_json = {{"strategy", o.search},
                                {"status", search::to_string(sr.status)},
                                {"accepted_steps", sr.accepted_steps},
                                {"evaluated", sr.evaluated},
                                {"reused", sr.reused},
                                {"best_step", sr.best_step},
                                {"initial_cost", initial_total},
                                {"final_cost", sr.best.total_cost},
                                {"seconds", search_seconds}};
  // The totals hold the cycle matching term (weight x term) beside the
  // weighted surface costs.
  search_json["cycle_matching"] = {
      {"weight", sopts.cycle_matching},
      {"initial_term", search::cycle_matching_term(initial, matching_scales)},
      {"final_term", search::cycle_matching_term(sr.best, matching_scales)}};
  for (int k = 0; k < n; ++k) {
    const pd::Decomposition& out_dec =
        written.empty() || written[k].positions.empty() ? decs[k] : written[k];
    const pd::PdGraph graph = pd::build_pd_graph(
        out_dec.pants, static_cast<int>(out_dec.cycles.size()), out_dec.boundaries);
    nlohmann::json extra;
    extra["input"] = fs::absolute(c.inputs[k]).string();
    extra["search"] = search_json;
    extra["search"]["surface_initial_cost"] = initial_costs[k];
    extra["consistent"] = {{"surface", k},
                           {"surfaces", n},
                           {"correspondence", "../correspondence.json"},
                           {"summary", "../consistent.json"}};
    extra["trajectory"] = log_path.empty() ? nlohmann::json() : nlohmann::json(log_path);
    if (!copt.surgery.empty()) {
      const consistent::SurfaceCorrespondence& sc = init.correspondence.surfaces[k];
      // The pairs the holes form: the plan's, then every torn handle's two sides.
      nlohmann::json pairs = copt.surgery[k].to_json()["pairs"];
      const int own_points = static_cast<int>(copt.surgery[k].points.size());
      for (int t = 0; t < static_cast<int>(torn_cycles[k].size()); ++t)
        pairs.push_back({own_points + 2 * t, own_points + 2 * t + 1});
      extra["surgery"] = {{"plan", copt.surgery[k].to_json()},
                          {"vertices", sc.surgery_vertices},
                          {"snap_distance", init.surgery[k].snap_distance},
                          {"rings_refined", init.surgery[k].rings_refined},
                          {"hole_boundaries", sc.hole_boundaries},
                          {"pairs", pairs},
                          {"pair_cycles", sc.pair_cycles}};
    }
    if (!torn_cycles[k].empty()) {
      nlohmann::json t = nlohmann::json::array();
      for (std::size_t h = 0; h < torn_cycles[k].size(); ++h)
        t.push_back({{"cycle", torn_cycles[k][h].cycle},
                     {"left_boundary", torn_cycles[k][h].left_boundary},
                     {"right_boundary", torn_cycles[k][h].right_boundary},
                     {"pair_cycle", init.correspondence.surfaces[k].pair_cycles.at(
                                        init.correspondence.surfaces[k].pair_cycles.size() -
                                        torn_cycles[k].size() + h)},
                     {"pair_distance", init.tears[k].pair_distance[h]}});
      extra["torn_handles"] = t;
    }
    extra["pd_graph"] = graph.to_string();
    extra["self_loops"] = graph.n_self_loops();
    extra["options"] = config;
    extra["stats"] = {{"kernel_searches", init.stats[k].kernel_searches},
                      {"kernel_settled", init.stats[k].kernel_settled},
                      {"refinement_splits", init.stats[k].refinement_splits}};
    pd::write_decomposition_folder(folders[k], out_dec, extra);
  }
  nlohmann::json correspondence = init.correspondence.to_json(names);
  correspondence["run_id"] = core::current_run_id();
  io::write_text_atomically((fs::path(c.out) / "correspondence.json").string(),
                            correspondence.dump(1) + "\n");
  nlohmann::json summary;
  summary["schema"] = "tailor-consistent";
  summary["run_id"] = core::current_run_id();
  summary["surfaces"] = nlohmann::json::array();
  for (int k = 0; k < n; ++k)
    summary["surfaces"].push_back({{"input", fs::absolute(c.inputs[k]).string()},
                                   {"folder", names[k]},
                                   {"decomposition", names[k] + "/decomposition.json"},
                                   {"initial_cost", initial_costs[k]},
                                   {"final_cost", decs[k].total_cost},
                                   {"torn_handles", torn_cycles[k].size()},
                                   {"weight", c.weights.empty() ? 1.0 : c.weights[k]}});
  summary["search"] = search_json;
  summary["correspondence"] = "correspondence.json";
  summary["trajectory"] = log_path.empty() ? nlohmann::json() : nlohmann::json(log_path);
  summary["options"] = config;
  summary["profile"] = profile_json(profile_now);
  if (o.profile) write_profile_table(c.out, profile, profile_now);
  io::write_text_atomically((fs::path(c.out) / "consistent.json").string(), summary.dump(1) + "\n");
  log(
      fmt::format("consistent decomposition of {} surfaces: summed total {:.6g} (initial {:.6g}); "
                  "wrote {}/consistent.json, correspondence.json, one folder per surface{}",
                  n, sr.best.total_cost, initial_total, c.out,
                  log_path.empty() ? "" : " and the trajectory " + log_path));
  ConsistentOutputs outputs;
  outputs.inputs = c.inputs;
  outputs.meshes = std::move(meshes);
  outputs.decompositions = std::move(decs);
  outputs.correspondence = std::move(init.correspondence);
  outputs.surgery = std::move(init.surgery);
  outputs.folders = std::move(folders);
  return outputs;
}

void add_consistent_options(CLI::App* sub, ConsistentCliOptions& o, bool pair) {
  if (pair)
    sub->add_option("meshes", o.inputs, "The two input meshes A and B")
        ->expected(0, 1 << 20);  // counted by the command, with a one-line error
  else
    sub->add_option("meshes", o.inputs, "Input meshes (two or more, same genus and boundaries)")
        ->required()
        ->expected(2, 1 << 20);
  CLI::Option* out = sub->add_option("--out", o.out, "Output folder");
  if (!pair) out->required();
  sub->add_option("--correspondence", o.correspondence_file,
                  "correspondence.json of an earlier run (or hand-written): loops, their order "
                  "and direction, and the pairing sequence; overrides automatic matching");
  sub->add_option("--landmarks", o.landmarks_file,
                  "Corresponding landmarks, {\"landmarks\": [[A's vertex ids or {\"xyz\": "
                  "[x, y, z]}], [B's ...]]} (a correspondence file's format): each is punched as "
                  "a surgery hole, holes correspond in order, so a map sends every landmark "
                  "exactly onto its partner; they also align the surfaces. Added after the "
                  "points of --surgery (a file or auto:N)");
  sub->add_option("--loops", o.loops_files,
                  "One loops file per surface, in the surfaces' order, listing corresponding "
                  "cut loops in the same order (directions are matched after alignment)")
      ->expected(1, 1 << 20);
  sub->add_option("--loop-transfer", o.loop_transfer,
                  "Automatic correspondence: trace the other surfaces' cut loops along surface "
                  "0's: auto (where their own loops match badly) | always | never")
      ->capture_default_str();
  sub->add_option("--arc-guide", o.arc_guide,
                  "Algorithm 1 on the other surfaces follows surface 0's connecting paths "
                  "(carried over by the alignment), so corresponding cycles lie in corresponding "
                  "places: auto (when the alignment's Chamfer distance is <= 0.05 of the radius, "
                  "or with landmarks) | always | never (each surface's own shortest paths)")
      ->capture_default_str();
  sub->add_option("--match-resolution", o.match_resolution,
                  "Refine surfaces whose edges are over twice as long as the finest surface's "
                  "(longest-edge bisection to 1.5x its mean edge; the input's vertices keep their "
                  "ids), so cycles can run alike on all: on | off")
      ->capture_default_str();
  sub->add_option("--weights", o.weights,
                  "Weight of each surface's cost in the summed cost (default 1 each)")
      ->delimiter(',');
  sub->add_option("--cycle-matching", o.cycle_matching,
                  "Weight of the cycles' length matching in the joint search: adds W x the "
                  "summed difference of corresponding cycles' costs (surface k's scaled by its "
                  "initial total over surface 0's), so corresponding pants are alike in shape; "
                  "0 = off")
      ->capture_default_str();
  add_run_options(sub, o.run);
}

Runner add_consistent_command(CLI::App& app) {
  auto o = std::make_shared<ConsistentCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "consistent", "Consistent pants decompositions of two or more surfaces (paper §4)");
  add_consistent_options(sub, *o);
  return [o, sub] {
    run_consistent(*o, *sub);
    finish_run_folder(o->out);
    return 0;
  };
}

}  // namespace tailor::apps
