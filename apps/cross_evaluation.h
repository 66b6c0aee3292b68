// Cross-evaluation for ablations: a decomposition scored by every built-in
// criterion (default parameters; per-vertex fields such as curvature and
// symmetry distances computed on the decomposition's own refined mesh), plus
// patch-shape measures (the coefficient of variation of the pants' areas),
// so a table can show how optimizing criterion X changes measure Y. An
// experiment job computes it in its own process (`decompose
// --cross-evaluate`, which writes DIR/evaluation.json), so it runs in
// parallel with the other jobs and on every MPI rank.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::apps {

/// {"eval_<criterion>": total cost, ..., "pants_area_cv": cv}.
nlohmann::json cross_evaluation(const mesh::TriangleMesh& mesh,
                                const std::vector<std::vector<mesh::Index>>& cycles,
                                const std::vector<int>& face_patch, int n_patches);

/// The same from a decomposition folder (its decomposition.json and mesh);
/// an empty object when the folder cannot be read or does not validate.
nlohmann::json cross_evaluation_of_folder(const std::string& folder);

}  // namespace tailor::apps
