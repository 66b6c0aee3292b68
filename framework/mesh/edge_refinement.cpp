// Longest-edge bisection (see edge_refinement.h).
#include "framework/mesh/edge_refinement.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <queue>
#include <utility>

namespace tailor::mesh {

EdgeRefinementStats split_long_edges(TriangleMesh& mesh, double max_length, Index max_vertices) {
  EdgeRefinementStats stats;
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<Index, 3>> triangles;
  std::vector<Index> opposite;
  mesh.release_arrays(positions, triangles, opposite);
  auto corner = [&](Index h) { return triangles[h / 3][h % 3]; };
  auto head = [&](Index h) { return corner(TriangleMesh::next(h)); };
  auto length = [&](Index h) { return (positions[head(h)] - positions[corner(h)]).norm(); };
  // Entries (length, halfedge, tail, head); stale ones (the halfedge now
  // names another edge) are skipped when popped. Ties go to the smaller
  // halfedge, so the result does not depend on the heap's internals.
  struct Entry {
    double length;
    Index h, a, b;
    bool operator<(const Entry& o) const {
      return length != o.length ? length < o.length : h > o.h;
    }
  };
  std::priority_queue<Entry> queue;
  // An edge is split only where it is the longest edge of both its faces
  // (Rivara's longest-edge bisection): a face whose longest edge cannot be
  // split (a boundary edge, kept so that boundary loops keep their vertices)
  // is left whole. Splitting a shorter edge of such a face would leave the
  // long edge with an apex half as high each time, down to slivers.
  auto longest_of_face = [&](Index f) {
    return std::max({length(3 * f), length(3 * f + 1), length(3 * f + 2)});
  };
  // A face of (nearly) collinear corners is left alone too: the split of its
  // long edge would put the new vertex onto its third corner's line again.
  auto degenerate = [&](Index f) {
    const auto& t = triangles[f];
    const Eigen::Vector3d u = positions[t[1]] - positions[t[0]],
                          w = positions[t[2]] - positions[t[0]];
    return u.cross(w).norm() <= 1e-10 * std::max(u.squaredNorm(), w.squaredNorm());
  };
  auto push = [&](Index h) {
    const Index o = opposite[h];
    if (o == kInvalid) return;
    const Index key = std::min(h, o);
    const double l = length(key);
    const Index f = TriangleMesh::face(h), g = TriangleMesh::face(o);
    if (l > max_length && l >= longest_of_face(f) && l >= longest_of_face(g) && !degenerate(f) &&
        !degenerate(g))
      queue.push({l, key, corner(key), head(key)});
  };
  for (Index h = 0; h < static_cast<Index>(opposite.size()); ++h) {
    if (opposite[h] == kInvalid || h > opposite[h]) continue;
    stats.max_edge_before = std::max(stats.max_edge_before, length(h));
    push(h);
  }
  while (!queue.empty()) {
    const Entry e = queue.top();
    queue.pop();
    if (corner(e.h) != e.a || head(e.h) != e.b) continue;  // stale
    if (static_cast<Index>(positions.size()) >= max_vertices) {
      stats.hit_vertex_limit = true;
      break;
    }
    const Eigen::Vector3d mid = 0.5 * (positions[e.a] + positions[e.b]);
    const TriangleMesh::SplitParts s =
        TriangleMesh::split_edge_arrays(positions, triangles, opposite, e.h, mid);
    ++stats.splits;
    for (Index f : {s.f1, s.f2, s.f3, s.f4})
      for (int c = 0; c < 3; ++c) push(3 * f + c);
  }
  for (Index h = 0; h < static_cast<Index>(opposite.size()); ++h)
    if (opposite[h] != kInvalid && h < opposite[h])
      stats.max_edge_after = std::max(stats.max_edge_after, length(h));
  mesh = TriangleMesh(std::move(positions), std::move(triangles), std::move(opposite));
  return stats;
}

}  // namespace tailor::mesh
