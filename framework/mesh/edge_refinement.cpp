// Longest-edge bisection (see edge_refinement.h).
#include "framework/mesh/edge_refinement.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <queue>
#include <utility>

namespace tailor::mesh {

double mean_edge_length(const TriangleMesh& m) {
  double sum = 0;
  Index n = 0;
  for (Index h = 0; h < m.n_halfedges(); ++h)
    if (const Index o = m.opposite(h); o == kInvalid || h < o) {
      sum += (m.position(m.head(h)) - m.position(m.tail(h))).norm();
      ++n;
    }
  return n > 0 ? sum / n : 0.0;
}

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
  auto push = [&](Index h) {
    const Index o = opposite[h];
    if (o == kInvalid) return;
    const Index key = std::min(h, o);
    const double l = length(key);
    if (l > max_length) queue.push({l, key, corner(key), head(key)});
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

int flip_flat_edges_to_delaunay(TriangleMesh& m, double max_angle) {
  const double cos_max = std::cos(max_angle);
  auto angle_at = [&](Index apex, Index x, Index y) {
    const Eigen::Vector3d u = m.position(x) - m.position(apex), w = m.position(y) - m.position(apex);
    return std::atan2(u.cross(w).norm(), u.dot(w));
  };
  auto normal = [&](Index f) {
    const auto& t = m.triangle(f);
    return (m.position(t[1]) - m.position(t[0])).cross(m.position(t[2]) - m.position(t[0]));
  };
  std::vector<Index> stack;
  for (Index h = 0; h < m.n_halfedges(); ++h)
    if (const Index o = m.opposite(h); o != kInvalid && h < o) stack.push_back(h);
  std::reverse(stack.begin(), stack.end());
  // Lawson's flips end on a flat triangulation; the cap guards the
  // nearly-flat tolerance.
  const long cap = 10L * static_cast<long>(stack.size()) + 100;
  int flips = 0;
  while (!stack.empty() && flips < cap) {
    const Index h = stack.back();
    stack.pop_back();
    const Index o = m.opposite(h);
    if (o == kInvalid) continue;
    const Index a = m.tail(h), b = m.head(h);
    const Index c = m.tail(TriangleMesh::prev(h)), d = m.tail(TriangleMesh::prev(o));
    if (c == d) continue;
    const Eigen::Vector3d n1 = normal(TriangleMesh::face(h)), n2 = normal(TriangleMesh::face(o));
    const double n1n = n1.norm(), n2n = n2.norm();
    if (!(n1n > 0 && n2n > 0) || n1.dot(n2) < cos_max * n1n * n2n) continue;
    if (angle_at(c, a, b) + angle_at(d, b, a) <= std::numbers::pi * (1 + 1e-12)) continue;
    if (m.find_edge(c, d) != kInvalid) continue;
    m.flip_edge(h);
    ++flips;
    // The quad's four outer edges may have become non-Delaunay.
    const Index f1 = TriangleMesh::face(h), f2 = TriangleMesh::face(o);
    for (Index f : {f1, f2})
      for (int k = 0; k < 3; ++k) {
        const Index x = 3 * f + k;
        if (m.opposite(x) != kInvalid && (m.tail(x) == c) + (m.head(x) == c) +
                                                 (m.tail(x) == d) + (m.head(x) == d) <
                                             2)
          stack.push_back(std::min(x, m.opposite(x)));
      }
  }
  return flips;
}

}  // namespace tailor::mesh
