// Output folder of a decomposition (see decomposition_io.h).
#include "framework/pd/decomposition_io.h"

#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "framework/core/error.h"
#include "framework/core/run_id.h"
#include "framework/io/atomic_file.h"
#include "framework/io/colors.h"
#include "framework/io/json_file.h"
#include "framework/io/write_mesh.h"

namespace tailor::pd {

namespace fs = std::filesystem;

nlohmann::json boundary_ref_to_json(const BoundaryRef& r) {
  if (r.is_cycle()) return {{"cycle", r.cycle}, {"side", r.side}};
  return {{"boundary", r.boundary}};
}

BoundaryRef boundary_ref_from_json(const nlohmann::json& j, int n_cycles, int n_boundaries) {
  if (!j.is_object())
    throw InvalidInput(
        fmt::format("a slot must be {{\"cycle\": c, \"side\": +-1}} or "
                    "{{\"boundary\": b}}, got {}",
                    io::json_excerpt(j)));
  BoundaryRef r;
  if (j.contains("cycle")) {
    r.cycle = io::json_index(j.at("cycle"), n_cycles,
                             fmt::format("a slot's cycle (of {} cycles)", n_cycles));
    r.side =
        io::json_int(j.contains("side") ? j.at("side") : nlohmann::json(), -1, 1, "a slot's side");
    if (r.side == 0) throw InvalidInput("a slot's side must be 1 or -1, got 0");
  } else {
    r.boundary = io::json_index(j.contains("boundary") ? j.at("boundary") : nlohmann::json(),
                                n_boundaries, "a slot's boundary");
  }
  return r;
}

nlohmann::json decomposition_to_json(const Decomposition& dec, const std::string& mesh_file,
                                     const nlohmann::json& extra) {
  nlohmann::json j;
  j["format"] = "tailor-decomposition";
  j["version"] = 1;
  // The run that wrote it (apps/run_folder.h); none outside a command.
  if (!core::current_run_id().empty()) j["run_id"] = core::current_run_id();
  j["mesh"] = mesh_file;
  j["vertices"] = dec.positions.size();
  j["faces"] = dec.triangles.size();
  j["genus"] = dec.genus;
  j["boundaries"] = dec.boundaries;
  j["criterion"] = dec.criterion;
  j["cycles"] = dec.cycles;
  j["boundary_loops"] = dec.boundary_loops;  // the order boundary slots index
  j["cycle_costs"] = dec.cycle_costs;
  j["total_cost"] = dec.total_cost;
  nlohmann::json pants = nlohmann::json::array();
  for (const auto& p : dec.pants) {
    nlohmann::json slots = nlohmann::json::array();
    for (const auto& s : p.slots) slots.push_back(boundary_ref_to_json(s));
    pants.push_back({{"slots", slots}});
  }
  j["pants"] = pants;
  j["refined_vertices"] = dec.refined_vertices();
  j["input_vertices"] = dec.input_vertices;
  nlohmann::json timings = nlohmann::json::object();
  double total = 0;
  for (const auto& [phase, s] : dec.timings) {
    timings[phase] = s;
    total += s;
  }
  timings["total"] = total;
  j["timings"] = timings;
  for (auto it = extra.begin(); it != extra.end(); ++it) j[it.key()] = it.value();
  return j;
}

namespace {

// True when `dir` holds only what a Tailor run killed before its first
// output leaves: temporary files or folders of its atomic writers (a name
// with ".tmp.", io/atomic_file.h) and subfolders (not links) holding only
// such leftovers, e.g. a surface's folder it had begun. Anything else (a
// file of someone else's) makes it foreign.
bool only_leftovers(const fs::path& dir, int depth) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; it != end; it.increment(ec)) {
    if (ec) return false;
    if (it->path().filename().string().find(".tmp.") != std::string::npos) continue;
    if (depth > 0 && !it->is_symlink(ec) && it->is_directory(ec) &&
        only_leftovers(it->path(), depth - 1))
      continue;
    return false;
  }
  return !ec;
}

}  // namespace

void prepare_output_folder(const std::string& dir) {
  const fs::path target = fs::absolute(dir).lexically_normal();
  if (fs::exists(target)) {
    const bool ok =
        fs::is_directory(target) &&
        (fs::is_empty(target) || fs::exists(target / "decomposition.json") ||
         fs::exists(target / "trajectory.h5") || fs::exists(target / "consistent.json") ||
         fs::exists(target / ".tailor-run") ||  // a run's marker (apps/run_folder.h)
         only_leftovers(target, 2));            // a run killed before its marker
    if (!ok)
      throw InvalidInput(
          fmt::format("{}: exists and is not a previous tailor output folder; refusing to "
                      "overwrite it",
                      dir));
    return;
  }
  fs::create_directories(target);
}

void write_decomposition_folder(const std::string& dir, const Decomposition& dec,
                                const nlohmann::json& extra) {
  prepare_output_folder(dir);
  const fs::path target = fs::absolute(dir).lexically_normal();
  const std::vector<Eigen::Vector3d> positions = dec.positions.to_vector();
  const std::vector<std::array<Index, 3>> triangles = dec.triangles.to_vector();
  const std::vector<int> face_patch = dec.face_patch.to_vector();
  io::write_off((target / "mesh.off").string(), positions, triangles);
  std::vector<std::array<std::uint8_t, 3>> colors;
  colors.reserve(face_patch.size());
  for (int p : face_patch) colors.push_back(io::distinct_color(p));
  io::write_ply((target / "patches.ply").string(), positions, triangles, &face_patch, &colors);
  io::write_polylines_obj((target / "cycles.obj").string(), positions, dec.cycles);
  io::write_text_atomically((target / "decomposition.json").string(),
                            decomposition_to_json(dec, "mesh.off", extra).dump(1) + "\n");
}

DecompositionFile read_decomposition_json(const std::string& path) {
  DecompositionFile f;
  f.json = io::read_json_file(path, "decomposition");
  try {
    if (!f.json.is_object()) throw InvalidInput("not a JSON object");
    const fs::path mesh_rel = f.json.at("mesh").get<std::string>();
    f.mesh_path = (fs::path(path).parent_path() / mesh_rel).string();
    // Every index is checked here, against the counts the file records
    // (the mesh itself is checked by whoever loads it).
    const std::int64_t n_vertices =
        f.json.contains("vertices")
            ? io::json_integer(f.json.at("vertices"), 0, io::kMaxIndexLimit, "'vertices'")
            : io::kMaxIndexLimit;
    f.cycles = io::json_index_lists(f.json.at("cycles"), n_vertices, "cycles");
    if (f.json.contains("boundary_loops"))
      f.boundary_loops =
          io::json_index_lists(f.json.at("boundary_loops"), n_vertices, "boundary_loops");
    const int n_boundaries = !f.boundary_loops.empty() ? static_cast<int>(f.boundary_loops.size())
                             : f.json.contains("boundaries")
                                 ? io::json_int(f.json.at("boundaries"), 0,
                                                std::numeric_limits<int>::max(), "'boundaries'")
                                 : std::numeric_limits<int>::max();
    if (f.json.contains("pants")) {
      if (!f.json.at("pants").is_array()) throw InvalidInput("'pants' must be an array");
      for (const auto& p : f.json.at("pants")) {
        Pants pants;
        const auto& slots = p.is_object() && p.contains("slots") ? p.at("slots") : p;
        if (!slots.is_array() || slots.size() != 3)
          throw InvalidInput(fmt::format("pants {} does not have 3 slots", f.pants.size()));
        for (int k = 0; k < 3; ++k) {
          try {
            pants.slots[k] =
                boundary_ref_from_json(slots[k], static_cast<int>(f.cycles.size()), n_boundaries);
          } catch (const InvalidInput& e) {
            throw InvalidInput(fmt::format("pants {} slot {}: {}", f.pants.size(), k, e.what()));
          }
        }
        f.pants.push_back(pants);
      }
    }
  } catch (const InvalidInput& e) {
    throw ReadError(fmt::format("{}: not a valid decomposition file ({})", path, e.what()));
  } catch (const nlohmann::json::exception& e) {
    throw ReadError(fmt::format("{}: not a valid decomposition file ({})", path, e.what()));
  }
  return f;
}

}  // namespace tailor::pd
