// `tailor validate` of a decomposition.json: besides the decomposition itself
// (framework/pd/validate.h), every fact the file records that its mesh and
// cycles let us recompute: the format and schema version, the vertex and face
// counts (input + refined vertices), genus and boundary count, each cycle's
// cost under the recorded criterion and the total cost. A mesh.off replaced
// by another mesh (e.g. the original input) or edited numbers are refused.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/mesh/triangle_mesh.h"
#include "framework/pd/validate.h"

namespace tailor::apps {

/// The newest decomposition.json schema version this tailor reads.
inline constexpr int kDecompositionVersion = 1;

/// Relative tolerance of a recomputed cost. Criteria without per-vertex
/// fields (length, length2) are recomputed exactly up to rounding. Field
/// criteria (minima, symmetry, combined) carry fields computed on the input
/// and averaged onto refined vertices, which the files do not record: their
/// recorded cost must lie between the cycle's cost with every field at the
/// recorded field_floor and at 1 (the fields' range).
inline constexpr double kExactCostTolerance = 1e-9;

/// Why the recorded facts of decomposition `j` disagree with its mesh `m`,
/// `cycles` and their validation report `r`, or "" when they agree. Costs
/// under a criterion this tailor does not have are not checked.
std::string recorded_facts_problem(const nlohmann::json& j, const mesh::TriangleMesh& m,
                                   const std::vector<std::vector<mesh::Index>>& cycles,
                                   const pd::ValidationReport& r);

}  // namespace tailor::apps
