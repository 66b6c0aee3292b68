// Automatic corresponding surgery points at the surfaces' extremities (the
// tips of legs, fingers, head, tail), for `--surgery auto:N`: genus-0 and
// genus-1 surfaces become decomposable (paper §2.5), and a protrusion whose
// tip is a hole is its own pants boundary, matched on both surfaces, instead
// of being squeezed into a pants where the two surfaces' flattenings put it
// in different places (cow / horse with 4 principal-axis points: map round
// trips 3.2 / 3.9 % of the diagonal; with 6 extremities 1.2 %).
//
// Surface 0's extremities are farthest-point samples of the geodesic (edge
// graph) distance, the first farthest from the vertex nearest the centroid.
// Every other surface takes twice as many of its own, and those that
// correspond are chosen by an optimal assignment on their distances to
// surface 0's after aligning the surfaces (align_surfaces). The plans punch
// holes only (no pairs).
#pragma once

#include <vector>

#include "framework/consistent/alignment.h"
#include "framework/consistent/surgery.h"
#include "framework/mesh/triangle_mesh.h"

namespace tailor::consistent {

/// The first `n` farthest-point samples of the geodesic distance on `mesh`
/// (vertex ids), as described above. Fewer when the mesh has fewer vertices.
std::vector<Index> geodesic_extremities(const mesh::TriangleMesh& mesh, int n);

/// One plan per mesh, `n` corresponding points each (vertex ids).
/// \throw InvalidInput for n < 1 or an unusable surface (see align_surfaces).
std::vector<SurgeryPlan> extremity_surgery_plans(
    const std::vector<const mesh::TriangleMesh*>& meshes, int n,
    const AlignmentOptions& alignment = {});

/// "auto:N" -> N; 0 when `spec` is not of that form.
/// \throw InvalidInput for "auto:" with a bad count.
int parse_auto_surgery(const std::string& spec);

}  // namespace tailor::consistent
