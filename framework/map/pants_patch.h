// The pants of a decomposition as separate meshes (paper §5.1 works on one
// pants at a time): each pants is cut out along the cycles, with its own
// vertex ids, and its three boundaries are identified with the pants' slots
// and with the *curves* they lie on (cycle c, or original boundary j), each
// listed in the curve's canonical direction. The same slot of the same pants
// on two consistent decompositions is then the same curve, run the same way.
#pragma once

#include <array>
#include <vector>

#include "framework/mesh/triangle_mesh.h"
#include "framework/pd/decomposition.h"

namespace tailor::map {

using mesh::Index;

/// A piece of a decomposition's mesh with its own vertex ids.
struct Patch {
  mesh::TriangleMesh mesh;
  /// Per vertex: its vertex in the decomposition's mesh, or kInvalid for a
  /// vertex added here by refinement.
  std::vector<Index> to_dec;
};

/// The mesh made of the given faces of `mesh`, with its own vertex ids;
/// *parent (when given) receives each new vertex's id in `mesh`.
mesh::TriangleMesh submesh(const mesh::TriangleMesh& mesh, const std::vector<Index>& faces,
                           std::vector<Index>* parent);

/// The closed curves pants boundaries lie on: cycle c is curve c (in the
/// cycle's direction), original boundary j is curve n_cycles + j (in the
/// direction of the mesh's boundary halfedges, i.e. surface on the left).
struct CurveSet {
  std::vector<std::vector<Index>> curves;  // decomposition vertex ids, first not repeated
  int n_cycles = 0;
  bool is_cycle(int curve) const { return curve < n_cycles; }
};
CurveSet decomposition_curves(const pd::Decomposition& dec, const mesh::TriangleMesh& mesh);

struct PantsPatch : Patch {
  int pants = -1;
  /// Per slot: the curve it lies on ...
  std::array<int, 3> curve{-1, -1, -1};
  /// ... and its local vertices in the curve's canonical order (entry i is
  /// the copy of curve vertex i on this pants' side).
  std::array<std::vector<Index>, 3> curve_vertices;
  /// Per slot: true when the boundary, run with the pants on its left, goes
  /// against the curve's direction (the pants lies right of a cycle).
  std::array<bool, 3> reversed{false, false, false};
};

/// Cuts every pants out of the decomposition's mesh (one pass: the mesh is
/// cut open along all cycles once). \throw AlgorithmError when a pants'
/// boundaries are not its slots (an inconsistent decomposition).
std::vector<PantsPatch> extract_pants(const pd::Decomposition& dec, const mesh::TriangleMesh& mesh,
                                      const CurveSet& curves);

/// Splits (at its midpoint) every interior edge whose two ends are boundary
/// vertices. Afterwards no triangle has three boundary vertices and no
/// interior edge joins two points of one polygon side, which Tutte's and
/// Floater's embedding theorems for convex boundaries need. Returns the
/// number of splits.
int split_boundary_chords(Patch& patch);

/// Splits every interior edge once (at its midpoint): the patch's interior
/// gets about four times the triangles, its boundary is unchanged. Used when
/// a pants is too coarse for three disjoint seams.
int split_interior_edges(Patch& patch);

}  // namespace tailor::map
