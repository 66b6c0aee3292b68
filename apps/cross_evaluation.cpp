// Every built-in criterion's cost of one decomposition (see cross_evaluation.h).
#include "apps/cross_evaluation.h"

#include <cmath>
#include <filesystem>

#include <Eigen/Geometry>

#include "criteria/builtin.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/decomposition_io.h"
#include "framework/pd/validate.h"

namespace tailor::apps {

nlohmann::json cross_evaluation(const mesh::TriangleMesh& m,
                                const std::vector<std::vector<mesh::Index>>& cycles,
                                const std::vector<int>& face_patch, int n_patches) {
  nlohmann::json out = nlohmann::json::object();
  for (const std::string& name : criteria::criterion_names()) {
    const auto criterion = criteria::make_criterion(name);
    const auto fields = criterion->vertex_fields(m);
    double total = criterion->patch_cost(m.positions(), m.triangles(), face_patch, n_patches);
    for (const auto& cycle : cycles) total += criterion->cycle_cost(m.positions(), fields, cycle);
    out["eval_" + name] = total;
  }
  std::vector<double> area(n_patches, 0);
  for (mesh::Index f = 0; f < m.n_faces(); ++f) {
    const auto& t = m.triangle(f);
    area[face_patch[f]] +=
        0.5 *
        (m.position(t[1]) - m.position(t[0])).cross(m.position(t[2]) - m.position(t[0])).norm();
  }
  double mean = 0, var = 0;
  for (double a : area) mean += a / area.size();
  for (double a : area) var += (a - mean) * (a - mean) / area.size();
  out["pants_area_cv"] = mean > 0 ? std::sqrt(var) / mean : 0.0;
  return out;
}

nlohmann::json cross_evaluation_of_folder(const std::string& folder) {
  try {
    const pd::DecompositionFile file = pd::read_decomposition_json(
        (std::filesystem::path(folder) / "decomposition.json").string());
    const mesh::TriangleMesh m = mesh::load_mesh(file.mesh_path);
    const pd::ValidationReport r =
        pd::validate_decomposition(m, file.cycles, &file.pants, &file.boundary_loops);
    if (!r.valid) return nlohmann::json::object();
    return cross_evaluation(m, file.cycles, r.face_patch, r.n_patches);
  } catch (const std::exception&) {
    return nlohmann::json::object();  // an unreadable job: no evaluation
  }
}

}  // namespace tailor::apps
