// Wall refinement by flips and splits (see wall_refinement.h).
#include "framework/pd/wall_refinement.h"

#include <atomic>
#include <cmath>
#include <deque>

#include <Eigen/Geometry>

#include "framework/core/profile.h"

namespace tailor::pd {

namespace {

using Vec = Eigen::Vector3d;

// How far a fan may reach: a flipped edge is at most this many times the
// longest wall edge of its quad (or no longer than the edge it replaces).
constexpr double kReach = 2.0;
// Flips only across nearly flat edges (cosine of the dihedral angle), so the
// surface keeps its shape.
const double kFlatCos = std::cos(30.0 * M_PI / 180.0);
// A new triangle's area relative to its longest edge squared, at least.
constexpr double kMinShape = 1e-4;

// Whether flipping edge a-b of faces (a, b, c) and (b, a, d) into c-d keeps
// the surface's shape and both new triangles proper.
bool flip_keeps_shape(const Vec& a, const Vec& b, const Vec& c, const Vec& d) {
  const Vec n1 = (b - a).cross(c - a), n2 = (a - b).cross(d - b);
  const double l1 = n1.norm(), l2 = n2.norm();
  if (!(l1 > 0) || !(l2 > 0) || n1.dot(n2) < kFlatCos * l1 * l2) return false;
  const Vec n = n1 / l1 + n2 / l2;
  for (const auto& [p, q, r] : {std::tuple{c, a, d}, std::tuple{d, b, c}}) {
    const Vec nt = (q - p).cross(r - p);
    const double longest =
        std::max({(q - p).squaredNorm(), (r - q).squaredNorm(), (p - r).squaredNorm()});
    // Same side as the old faces (a convex quad), and not a sliver.
    if (nt.dot(n) <= 0 || 0.5 * nt.norm() < kMinShape * longest) return false;
  }
  return true;
}

std::atomic<bool> sparse_on{true};

}  // namespace

void set_sparse_wall_refinement(bool on) { sparse_on = on; }
bool sparse_wall_refinement() { return sparse_on; }

int refine_walls_sparse(LayeredMesh& lm, const std::vector<int>& face_component, int component) {
  const core::ScopedTimer timer("refine_boundary");
  const TriangleMesh& m = lm.top();  // the levels are changed in place; the reference stays valid
  const Index n_known = static_cast<Index>(face_component.size());
  auto in_region = [&](Index f) { return f >= n_known || face_component[f] == component; };
  if (!sparse_on)
    return lm.make_walls_full([](Index) { return false; }, [](Index, Index) { return false; },
                              in_region);
  auto wall = [&](Index v) { return m.is_boundary_vertex(v); };
  std::deque<std::pair<Index, Index>> todo;
  for (Index h = 0; h < m.n_halfedges(); ++h) {
    const Index o = m.opposite(h);
    if (o == mesh::kInvalid || o < h) continue;
    if (wall(m.tail(h)) && wall(m.head(h)) && in_region(TriangleMesh::face(h)))
      todo.emplace_back(m.tail(h), m.head(h));
  }
  // Sides of a changed quad that are wall-wall edges come next: they can now
  // flip onto the quad's free vertex. Every step removes one wall-wall
  // edge and adds none, so this ends.
  auto queue_sides = [&](std::initializer_list<std::pair<Index, Index>> sides) {
    for (const auto& [x, y] : sides) {
      if (!wall(x) || !wall(y)) continue;
      const Index h = m.find_edge(x, y);
      if (h != mesh::kInvalid && m.opposite(h) != mesh::kInvalid) todo.emplace_front(x, y);
    }
  };
  int splits = 0;
  while (!todo.empty()) {
    const auto [a, b] = todo.front();
    todo.pop_front();
    const Index h = m.find_edge(a, b);
    if (h == mesh::kInvalid || m.opposite(h) == mesh::kInvalid) continue;
    const Index ta = m.tail(h), hb = m.head(h);
    const Index c = m.tail(TriangleMesh::prev(h)), d = m.tail(TriangleMesh::prev(m.opposite(h)));
    if (!wall(c) || !wall(d)) {
      const Vec &pa = m.position(ta), &pb = m.position(hb), &pc = m.position(c),
                &pd = m.position(d);
      double wall_edge = 0;
      for (const auto& [x, y] :
           {std::pair{ta, c}, std::pair{c, hb}, std::pair{hb, d}, std::pair{d, ta}}) {
        const Index e = m.find_edge(x, y);
        if (e != mesh::kInvalid && m.opposite(e) == mesh::kInvalid)
          wall_edge = std::max(wall_edge, m.edge_length(x, y));
      }
      const double new_length = (pc - pd).norm();
      if (new_length <= std::max((pa - pb).norm(), kReach * wall_edge) &&
          flip_keeps_shape(pa, pb, pc, pd) && lm.can_flip(h)) {
        lm.flip_edge(h);
        queue_sides({{ta, c}, {c, hb}, {hb, d}, {d, ta}});
        continue;
      }
    }
    lm.split_edge(h);
    ++splits;
    queue_sides({{ta, c}, {c, hb}, {hb, d}, {d, ta}});
  }
  return splits;
}

}  // namespace tailor::pd
