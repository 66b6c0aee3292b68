// Loading a consistent output folder (see map_from.h).
#include "apps/map_from.h"

#include <algorithm>
#include <filesystem>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/run_folder.h"
#include "framework/core/error.h"
#include "framework/io/json_file.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/decomposition_io.h"
#include "framework/pd/validate.h"

namespace tailor::apps {

namespace fs = std::filesystem;

consistent::Similarity similarity_from_json(const nlohmann::json& j) {
  consistent::Similarity s;
  s.scale = j.at("scale").get<double>();
  const auto r = j.at("rotation").get<std::vector<double>>();
  const auto t = j.at("translation").get<std::vector<double>>();
  if (r.size() != 9 || t.size() != 3) throw InvalidInput("malformed to_first");
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) s.rotation(i, k) = r[3 * i + k];
  s.translation = Eigen::Vector3d(t[0], t[1], t[2]);
  return s;
}

namespace {}  // namespace

ConsistentOutputs load_consistent_outputs(const std::string& dir) {
  const fs::path root(dir);
  if (const std::string problem = run_folder_problem(dir); !problem.empty())
    throw ReadError("--from " + problem);  // not complete, or parts of different runs
  const nlohmann::json summary =
      io::read_json_file((root / "consistent.json").string(), "consistent summary (--from)");
  if (summary.value("schema", "") != "tailor-consistent")
    throw ReadError(fmt::format("{}: not a consistent.json", (root / "consistent.json").string()));
  const nlohmann::json corr =
      io::read_json_file((root / "correspondence.json").string(), "correspondence (--from)");
  ConsistentOutputs out;
  try {
    const nlohmann::json& options = summary.at("options");
    const mesh::MeshCheckOptions read_options{
        .keep_largest_component = options.value("largest_component", false),
        .reorient = options.value("reorient", false)};
    const auto& surfaces = summary.at("surfaces");
    for (std::size_t k = 0; k < surfaces.size(); ++k) {
      const std::string input = surfaces[k].at("input").get<std::string>();
      const std::string json_path =
          (root / surfaces[k].at("decomposition").get<std::string>()).string();
      out.inputs.push_back(input);
      out.meshes.push_back(mesh::load_mesh(input, read_options));
      const pd::DecompositionFile file = pd::read_decomposition_json(json_path);
      if (file.json.contains("torn_handles"))
        throw InvalidInput(fmt::format(
            "{}: the surfaces have different genus (this one's handles were torn to match the "
            "other's surgery pairs): maps between torn and untorn surfaces are not supported yet",
            json_path));
      const mesh::TriangleMesh m = mesh::load_mesh(file.mesh_path);
      const pd::ValidationReport report =
          pd::validate_decomposition(m, file.cycles, &file.pants, &file.boundary_loops);
      if (!report.valid) throw InvalidInput(fmt::format("{}: {}", json_path, report.reason));
      pd::Decomposition dec;
      dec.positions = m.positions();
      dec.triangles = m.triangles();
      dec.cycles = file.cycles;
      dec.pants = file.pants;
      dec.boundary_loops = file.boundary_loops;
      dec.genus = report.genus;
      dec.boundaries = report.boundaries;
      dec.input_vertices = file.json.value("input_vertices", m.n_vertices());
      try {
        dec.face_patch = pd::pants_of_faces(report, file.pants);
      } catch (const InvalidInput& e) {
        throw InvalidInput(fmt::format("{}: {}", json_path, e.what()));
      }
      out.decompositions.push_back(std::move(dec));
      out.folders.push_back((root / surfaces[k].at("folder").get<std::string>()).string());

      consistent::SurfaceCorrespondence sc;
      const nlohmann::json& cj = corr.at("surfaces").at(k);
      if (cj.contains("to_first")) sc.to_first = similarity_from_json(cj.at("to_first"));
      sc.arc_guided = cj.value("arc_guided", false);
      sc.resolution_splits =
          cj.contains("resolution_splits")
              ? io::json_int(cj.at("resolution_splits"), 0, std::numeric_limits<int>::max(),
                             "resolution_splits")
              : 0;  // a refined surface is mapped so
      if (file.json.contains("surgery")) {
        const nlohmann::json& s = file.json.at("surgery");
        const consistent::SurgeryPlan plan = consistent::SurgeryPlan::from_json(s.at("plan"));
        out.surgery.push_back(consistent::apply_surgery(out.meshes.back(), plan));
        sc.surgery_vertices = out.surgery.back().vertex_of_point;
        sc.hole_boundaries = io::json_index_list(
            s.at("hole_boundaries"),
            file.boundary_loops.empty() ? io::kMaxIndexLimit
                                        : static_cast<std::int64_t>(file.boundary_loops.size()),
            json_path + ": hole_boundaries");
        if (out.surgery.back().mesh.n_vertices() != out.decompositions.back().input_vertices)
          throw InvalidInput(fmt::format(
              "{}: re-applying the recorded surgery gives {} vertices, the decomposition was "
              "made of {} (did the input change?)",
              json_path, out.surgery.back().mesh.n_vertices(),
              out.decompositions.back().input_vertices));
      } else if (out.meshes.back().n_vertices() != out.decompositions.back().input_vertices) {
        throw InvalidInput(
            fmt::format("{}: {} has {} vertices, the decomposition was made of {} "
                        "(did the input change?)",
                        json_path, input, out.meshes.back().n_vertices(),
                        out.decompositions.back().input_vertices));
      }
      out.correspondence.surfaces.push_back(std::move(sc));
    }
  } catch (const nlohmann::json::exception& e) {
    throw ReadError(fmt::format("{}: malformed consistent output ({})", dir, e.what()));
  }
  return out;
}

}  // namespace tailor::apps
