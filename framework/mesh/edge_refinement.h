// Longest-edge bisection of a triangle mesh: the longest interior edge is
// split at its midpoint until none is longer than a bound. The surface stays
// the same point set (every new vertex lies on an old edge, every new face in
// an old face), the old vertices keep their ids and the new ones are
// appended, so a decomposition of the refined mesh is one of the input with
// refinement vertices, like those Algorithm 1 adds itself.
//
// Why: cycles and paths run along edges. On a coarse mesh (CAD parts with
// long slivers, a 19-vertex polygonal model) an edge path can be twice as
// long as the geodesic, so the cycles of two consistent decompositions of a
// coarse and a fine mesh of one shape lie in different places and a map
// between them is strongly distorted. The consistent decomposition refines
// every surface to the finest one's resolution first (see
// ConsistentOptions::match_resolution).
#pragma once

#include "framework/mesh/triangle_mesh.h"

namespace tailor::mesh {

struct EdgeRefinementStats {
  int splits = 0;
  double max_edge_before = 0, max_edge_after = 0;  // interior edges
  bool hit_vertex_limit = false;
};

/// Splits the longest interior edge while it is longer than `max_length` and
/// the mesh has fewer than `max_vertices` vertices, an edge only where it is
/// the longest edge of both its faces (so angles stay at least half the
/// input's). Boundary edges are kept (boundary loops keep their vertices),
/// so a face whose longest edge is on the boundary is left whole, as is a
/// face with collinear corners (its split would repeat for ever).
EdgeRefinementStats split_long_edges(TriangleMesh& mesh, double max_length, Index max_vertices);

}  // namespace tailor::mesh
