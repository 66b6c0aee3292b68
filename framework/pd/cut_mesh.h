// Cutting a triangle mesh open along a set of its edges. Faces keep their
// indices and corner order; a vertex keeps its id for one wedge of its fan and
// gets a new (appended) id for every further wedge, so the parent's halfedge
// ids stay valid in the cut mesh.
#pragma once

#include <utility>
#include <vector>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::pd {

using mesh::Index;
using mesh::TriangleMesh;

struct CutResult {
  TriangleMesh mesh;
  /// For each vertex of the cut mesh, its vertex in the input mesh.
  std::vector<Index> to_parent;
};

/// Cuts along the given undirected edges (vertex pairs). Each must be an edge
/// of the mesh; interior edges become two boundary edges.
CutResult cut_along_edges(const TriangleMesh& mesh,
                          const std::vector<std::pair<Index, Index>>& edges);

/// Consecutive vertex pairs of a closed loop (closed = true) or an open path.
std::vector<std::pair<Index, Index>> edges_of(const std::vector<Index>& vertices, bool closed);

/// Connected components of faces (across edges). Returns the component of
/// each face and sets *count.
std::vector<int> face_components(const TriangleMesh& mesh, int* count);

}  // namespace tailor::pd
