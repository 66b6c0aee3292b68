// Inserting points on edges of a triangle mesh given as arrays: each point
// splits the one or two faces at its edge. The cross-surface map uses it to
// put a vertex of surface B exactly at the image of every seam endpoint of
// surface A, on cycles (interior edges) and original boundaries alike.
#pragma once

#include <array>
#include <map>
#include <vector>

#include <Eigen/Core>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::map {

using mesh::Index;

/// The point (1 - lambda) * x_a + lambda * x_b of edge {a, b}.
struct EdgePoint {
  Index a = mesh::kInvalid, b = mesh::kInvalid;
  double lambda = 0;
};

struct EdgeInsertion {
  /// Per request: the vertex now at its point (a or b when lambda is within
  /// `snap` of 0 or 1, else a new vertex; equal points share one vertex).
  std::vector<Index> vertex;
  /// Per face after the insertion: the face it was cut from (itself if kept).
  std::vector<Index> parent_face;
  /// Per edge {a, b} that received points: the new vertices from a to b,
  /// keyed by (a, b) as requested first; use inserted_between().
  std::map<std::pair<Index, Index>, std::vector<Index>> chains;
  /// The vertices inserted strictly between a and b, in order from a to b.
  std::vector<Index> inserted_between(Index a, Index b) const;
};

/// Inserts the points. \throw AlgorithmError when {a, b} is not an edge.
/// `snap` is relative to the edge: a point within snap * length of an end is
/// that end (a vertex right beside another would make sliver triangles).
EdgeInsertion insert_edge_points(std::vector<Eigen::Vector3d>& positions,
                                 std::vector<std::array<Index, 3>>& triangles,
                                 const std::vector<EdgePoint>& points, double snap = 1e-4);

/// A closed curve with the vertices inserted on its edges spliced in.
std::vector<Index> splice_curve(const std::vector<Index>& curve, const EdgeInsertion& insertion);

}  // namespace tailor::map
