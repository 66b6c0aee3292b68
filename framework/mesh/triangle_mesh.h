// A manifold, consistently oriented triangle mesh with halfedge connectivity.
//
// Halfedge h = 3*f + i runs from triangles[f][i] to triangles[f][(i+1)%3].
// Connectivity is implicit in the triangle array plus an `opposite` table, so
// it is contiguous and cheap to build. Refinement only appends vertices (edge
// splits) or flips edges, so vertex ids stored elsewhere (cycles) stay valid.
#pragma once

#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tailor::mesh {

using Index = std::int32_t;
inline constexpr Index kInvalid = -1;

class TriangleMesh {
 public:
  TriangleMesh() = default;
  /// Builds connectivity. \pre every edge has at most two faces, used in
  /// opposite directions, and every vertex has a single fan (checked by
  /// mesh::check_mesh; here asserted).
  TriangleMesh(std::vector<Eigen::Vector3d> positions, std::vector<std::array<Index, 3>> triangles);
  /// Same, with the twin table already known (e.g. a cut copy of another
  /// mesh, whose twins are the parent's except along the cut): O(n), no pairing.
  TriangleMesh(std::vector<Eigen::Vector3d> positions, std::vector<std::array<Index, 3>> triangles,
               std::vector<Index> opposite);

  Index n_vertices() const { return static_cast<Index>(positions_.size()); }
  Index n_faces() const { return static_cast<Index>(triangles_.size()); }
  Index n_halfedges() const { return 3 * n_faces(); }
  /// Number of undirected edges.
  Index n_edges() const { return n_edges_; }

  const std::vector<Eigen::Vector3d>& positions() const { return positions_; }
  const Eigen::Vector3d& position(Index v) const { return positions_[v]; }
  const std::vector<std::array<Index, 3>>& triangles() const { return triangles_; }
  const std::array<Index, 3>& triangle(Index f) const { return triangles_[f]; }

  // Halfedge navigation.
  static Index face(Index h) { return h / 3; }
  static Index next(Index h) { return h - h % 3 + (h % 3 + 1) % 3; }
  static Index prev(Index h) { return h - h % 3 + (h % 3 + 2) % 3; }
  Index tail(Index h) const { return triangles_[h / 3][h % 3]; }
  Index head(Index h) const { return triangles_[h / 3][(h % 3 + 1) % 3]; }
  /// The twin halfedge, or kInvalid on a boundary edge.
  Index opposite(Index h) const { return opposite_[h]; }
  /// The whole twin table (for building a copy without re-pairing).
  const std::vector<Index>& opposite_table() const { return opposite_; }
  bool is_boundary_halfedge(Index h) const { return opposite_[h] == kInvalid; }

  /// An outgoing halfedge of v. For a boundary vertex it is the outgoing
  /// boundary halfedge, so rotating counter-clockwise from it visits the fan.
  Index vertex_halfedge(Index v) const { return vertex_halfedge_[v]; }
  bool is_boundary_vertex(Index v) const { return is_boundary_vertex_[v] != 0; }
  /// Next outgoing halfedge counter-clockwise around tail(h) (faces are
  /// counter-clockwise seen from outside), or kInvalid at a boundary.
  Index rotate_ccw(Index h) const { return opposite_[prev(h)]; }
  /// Next outgoing halfedge clockwise around tail(h), or kInvalid at a boundary.
  Index rotate_cw(Index h) const {
    Index o = opposite_[h];
    return o == kInvalid ? kInvalid : next(o);
  }

  /// Calls f(u) for each neighbour u of v, counter-clockwise, starting at
  /// head(vertex_halfedge(v)). A boundary vertex has one neighbour more than
  /// outgoing halfedges; it is reported last.
  template <class F>
  void for_each_neighbor(Index v, F&& f) const;

  /// The outgoing halfedge v -> u, or kInvalid. For boundary vertices the last
  /// spoke has no outgoing halfedge; then this returns kInvalid too (use
  /// find_edge_face to locate an edge in either direction).
  Index find_halfedge(Index v, Index u) const;
  /// A halfedge of edge {v,u} in either direction, or kInvalid.
  Index find_edge(Index v, Index u) const;

  double edge_length(Index a, Index b) const { return (positions_[a] - positions_[b]).norm(); }

  /// Splits the interior edge of halfedge h at its midpoint (or at `point`),
  /// appending one vertex and two faces. Returns the new vertex.
  /// \pre h is not a boundary halfedge.
  Index split_edge(Index h);
  Index split_edge(Index h, const Eigen::Vector3d& point);
  /// The vertices and faces of one split: faces (a, b, c) and (b, a, d)
  /// became f1 = (a, m, c), f2 = (b, m, d), f3 = (m, b, c), f4 = (m, a, d).
  struct SplitParts {
    Index a, b, c, d, m, f1, f2, f3, f4;
  };
  /// split_edge on bare arrays (positions, triangles, twins; no vertex
  /// tables), for a caller that only needs the refined arrays: std::vectors
  /// or copy-on-write arrays (core/cow_array.h), which clone only the chunks
  /// the split writes.
  template <class Positions, class Triangles, class Twins>
  static SplitParts split_edge_arrays(Positions& positions, Triangles& triangles, Twins& opposite,
                                      Index h, const Eigen::Vector3d& point);
  /// Moves the positions, triangles and twin table out (for an output that
  /// keeps them), leaving this mesh empty.
  void release_arrays(std::vector<Eigen::Vector3d>& positions,
                      std::vector<std::array<Index, 3>>& triangles, std::vector<Index>& opposite);
  /// Flips the interior edge of halfedge h: faces (a, b, c) and (b, a, d)
  /// become (c, a, d) and (d, b, c), in the same two face slots, so the
  /// edge a-b is replaced by c-d. Vertices are unchanged.
  /// \pre h is not a boundary halfedge, c != d and c-d is not an edge.
  void flip_edge(Index h);

 private:
  void build_connectivity();
  void build_vertex_tables();  // vertex halfedges, boundary flags, edge count from opposite_

  std::vector<Eigen::Vector3d> positions_;
  std::vector<std::array<Index, 3>> triangles_;
  std::vector<Index> opposite_;
  std::vector<Index> vertex_halfedge_;
  std::vector<std::uint8_t> is_boundary_vertex_;
  Index n_edges_ = 0;
};

/// Mean length of the mesh's edges (each edge once).
double mean_edge_length(const TriangleMesh& mesh);
/// The angle at corner `at` of triangle (at, b, c), in [0, pi].
inline double corner_angle(const Eigen::Vector3d& at, const Eigen::Vector3d& b,
                           const Eigen::Vector3d& c) {
  const Eigen::Vector3d u = b - at, v = c - at;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}
/// Length of the diagonal of the vertices' axis-aligned bounding box.
double bounding_box_diagonal(const TriangleMesh& mesh);

template <class F>
void TriangleMesh::for_each_neighbor(Index v, F&& f) const {
  const Index start = vertex_halfedge_[v];
  if (start == kInvalid) return;
  Index h = start;
  while (true) {
    f(head(h));
    const Index n = opposite_[prev(h)];
    if (n == kInvalid) {
      f(tail(prev(h)));  // the closing boundary spoke
      return;
    }
    h = n;
    if (h == start) return;
  }
}

// Defined here: a template over the array types.
template <class Positions, class Triangles, class Twins>
TriangleMesh::SplitParts TriangleMesh::split_edge_arrays(Positions& positions, Triangles& triangles,
                                                         Twins& opposite, Index h,
                                                         const Eigen::Vector3d& point) {
  const Index o = std::as_const(opposite)[h];
  assert(o != kInvalid && "split_edge needs an interior edge");
  auto corner = [&](Index x) { return std::as_const(triangles)[x / 3][x % 3]; };
  // Face f1 = (a, b, c) with h: a->b;  face f2 = (b, a, d) with o: b->a.
  SplitParts s;
  const Index f1 = face(h), f2 = face(o);
  const Index a = corner(h), b = corner(next(h));
  const Index c = corner(prev(h)), d = corner(prev(o));
  // Outer halfedges' twins before the change.
  const auto& twins = std::as_const(opposite);
  const Index t_bc = twins[next(h)], t_ca = twins[prev(h)];
  const Index t_ad = twins[next(o)], t_db = twins[prev(o)];

  const Index m = static_cast<Index>(positions.size());
  positions.push_back(point);

  // New faces: f1 = (a, m, c), f3 = (m, b, c), f2 = (b, m, d), f4 = (m, a, d).
  const Index f3 = static_cast<Index>(triangles.size()), f4 = f3 + 1;
  triangles[f1] = {a, m, c};
  triangles[f2] = {b, m, d};
  triangles.push_back({m, b, c});
  triangles.push_back({m, a, d});
  opposite.resize(3 * (f4 + 1), kInvalid);
  auto he = [](Index f, int i) { return 3 * f + i; };
  auto link = [&](Index x, Index y) {
    opposite[x] = y;
    if (y != kInvalid) opposite[y] = x;
  };
  // f1: a->m (0), m->c (1), c->a (2);  f3: m->b (0), b->c (1), c->m (2)
  // f2: b->m (0), m->d (1), d->b (2);  f4: m->a (0), a->d (1), d->m (2)
  link(he(f1, 0), he(f4, 0));
  link(he(f1, 1), he(f3, 2));
  link(he(f1, 2), t_ca);
  link(he(f3, 0), he(f2, 0));
  link(he(f3, 1), t_bc);
  link(he(f2, 1), he(f4, 2));
  link(he(f2, 2), t_db);
  link(he(f4, 1), t_ad);
  s = {a, b, c, d, m, f1, f2, f3, f4};
  return s;
}

}  // namespace tailor::mesh
