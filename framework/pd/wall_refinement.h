// Making a region's walls a full subcomplex with few new vertices: edge
// flips first, splits only where no flip helps.
//
// After a cut, an interior edge whose two endpoints lie on walls (region
// boundaries) leaves no free vertex between them, so a later cycle could not
// pass there. Splitting every such edge (refine_boundary_full) works, but
// where walls run side by side it puts one new vertex on every edge of the
// strip between them; the next cycle runs along those vertices, and the next
// strip has as many edges as both of its walls together. Nested cycles
// (high genus, many boundaries) then grow the mesh geometrically: 2.8K ->
// 53K vertices on elephant_holes, 8.6K -> 300K on cheese. Here a strip
// gets one split, and its neighbouring edges are flipped onto the new vertex
// while the flipped edge stays short (at most twice the strip's wall edges)
// and the surface keeps its shape (nearly flat, convex quads); then the next
// split. A new row so keeps the spacing of its walls instead of their sum.
#pragma once

#include <vector>

#include "framework/pd/layered_mesh.h"

namespace tailor::pd {

/// Makes the boundary of one face component of the top level (given the
/// component of every face) a full subcomplex: afterwards no interior edge of
/// the component joins two boundary vertices. Flips and splits apply to
/// every level. Returns the number of splits.
int refine_walls_sparse(LayeredMesh& lm, const std::vector<int>& face_component, int component);

/// Off: refine_walls_sparse splits every wall-wall edge, the earlier way (for
/// the benchmark that compares the two in one run). Process-wide; default on.
void set_sparse_wall_refinement(bool on);
bool sparse_wall_refinement();

}  // namespace tailor::pd
