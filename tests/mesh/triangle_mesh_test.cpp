// Tests of TriangleMesh: halfedge connectivity, navigation, and incremental split_edge.
#include "framework/mesh/triangle_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "framework/generate/genus_surface.h"

namespace {

using tailor::mesh::Index;
using tailor::mesh::kInvalid;
using tailor::mesh::TriangleMesh;
using Tri = std::array<Index, 3>;

TriangleMesh tetrahedron() {
  return TriangleMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                      {Tri{0, 2, 1}, Tri{0, 1, 3}, Tri{0, 3, 2}, Tri{1, 2, 3}});
}

TriangleMesh octahedron() {
  return TriangleMesh({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}},
                      {Tri{0, 2, 4}, Tri{2, 1, 4}, Tri{1, 3, 4}, Tri{3, 0, 4}, Tri{2, 0, 5},
                       Tri{1, 2, 5}, Tri{3, 1, 5}, Tri{0, 3, 5}});
}

/// A disk: vertex 0 at the centre, rim 1..n counter-clockwise (seen from +z).
TriangleMesh closed_fan(int n) {
  std::vector<Eigen::Vector3d> p = {{0, 0, 0}};
  std::vector<Tri> t;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    p.emplace_back(std::cos(a), std::sin(a), 0);
    t.push_back({0, 1 + k, 1 + (k + 1) % n});
  }
  return TriangleMesh(p, t);
}

/// An (n x n)-quad planar grid, counter-clockwise seen from +z.
TriangleMesh planar_grid(int n) {
  std::vector<Eigen::Vector3d> p;
  std::vector<Tri> t;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) p.emplace_back(i, j, 0);
  auto id = [&](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return TriangleMesh(p, t);
}

std::vector<Index> neighbors(const TriangleMesh& m, Index v) {
  std::vector<Index> out;
  m.for_each_neighbor(v, [&](Index u) { out.push_back(u); });
  return out;
}

/// Neighbours of each vertex from the triangle list alone.
std::vector<std::set<Index>> neighbor_sets(const TriangleMesh& m) {
  std::vector<std::set<Index>> s(m.n_vertices());
  for (const Tri& t : m.triangles())
    for (int i = 0; i < 3; ++i) {
      s[t[i]].insert(t[(i + 1) % 3]);
      s[t[(i + 1) % 3]].insert(t[i]);
    }
  return s;
}

/// Generic invariants of a manifold mesh's connectivity.
void expect_valid_connectivity(const TriangleMesh& m) {
  const auto nbr = neighbor_sets(m);
  for (Index h = 0; h < m.n_halfedges(); ++h) {
    EXPECT_EQ(TriangleMesh::face(h), h / 3);
    EXPECT_EQ(TriangleMesh::next(TriangleMesh::prev(h)), h);
    EXPECT_EQ(TriangleMesh::next(TriangleMesh::next(TriangleMesh::next(h))), h);
    EXPECT_EQ(m.head(h), m.tail(TriangleMesh::next(h)));
    const Index o = m.opposite(h);
    EXPECT_EQ(m.is_boundary_halfedge(h), o == kInvalid);
    if (o == kInvalid) continue;
    EXPECT_NE(o, h);
    EXPECT_EQ(m.opposite(o), h);
    EXPECT_EQ(m.tail(o), m.head(h));
    EXPECT_EQ(m.head(o), m.tail(h));
  }
  std::vector<char> boundary(m.n_vertices(), 0);
  for (Index h = 0; h < m.n_halfedges(); ++h)
    if (m.opposite(h) == kInvalid) boundary[m.tail(h)] = boundary[m.head(h)] = 1;
  for (Index v = 0; v < m.n_vertices(); ++v) {
    SCOPED_TRACE(::testing::Message() << "vertex " << v);
    EXPECT_EQ(m.is_boundary_vertex(v), boundary[v] != 0);
    const Index h0 = m.vertex_halfedge(v);
    ASSERT_NE(h0, kInvalid);
    EXPECT_EQ(m.tail(h0), v);
    if (m.is_boundary_vertex(v)) {
      EXPECT_TRUE(m.is_boundary_halfedge(h0));
    }
    const std::vector<Index> n = neighbors(m, v);
    const std::set<Index> ns(n.begin(), n.end());
    EXPECT_EQ(ns.size(), n.size()) << "a neighbour visited twice";
    EXPECT_EQ(ns, nbr[v]);
    ASSERT_FALSE(n.empty());
    EXPECT_EQ(n.front(), m.head(h0));
    // Rotation: ccw from vertex_halfedge visits all outgoing halfedges, and
    // cw undoes ccw.
    int outgoing = 0;
    Index h = h0;
    while (h != kInvalid) {
      EXPECT_EQ(m.tail(h), v);
      ++outgoing;
      const Index n2 = m.rotate_ccw(h);
      if (n2 != kInvalid) {
        EXPECT_EQ(m.rotate_cw(n2), h);
      }
      h = n2;
      if (h == h0 || outgoing > m.n_halfedges()) break;
    }
    EXPECT_EQ(static_cast<std::size_t>(outgoing + (m.is_boundary_vertex(v) ? 1 : 0)), n.size());
    if (!m.is_boundary_vertex(v)) {
      EXPECT_EQ(h, h0);
    }
    for (Index u : n) {
      const Index e = m.find_edge(v, u);
      ASSERT_NE(e, kInvalid) << "edge " << v << "-" << u;
      EXPECT_TRUE((m.tail(e) == v && m.head(e) == u) || (m.tail(e) == u && m.head(e) == v));
    }
  }
  // Edge count: pairs of twins count once.
  Index edges = 0;
  for (Index h = 0; h < m.n_halfedges(); ++h)
    if (m.opposite(h) == kInvalid || m.opposite(h) > h) ++edges;
  EXPECT_EQ(m.n_edges(), edges);
}

/// The cyclic (interior) or linear (boundary) neighbour sequence of v.
std::vector<Index> canonical_fan(const TriangleMesh& m, Index v) {
  std::vector<Index> n = neighbors(m, v);
  if (!m.is_boundary_vertex(v) && !n.empty())
    std::rotate(n.begin(), std::min_element(n.begin(), n.end()), n.end());
  return n;
}

/// An incrementally edited mesh must equal one built from scratch from its
/// positions and triangles.
void expect_same_as_rebuilt(const TriangleMesh& inc) {
  const TriangleMesh fresh(inc.positions(), inc.triangles());
  ASSERT_EQ(fresh.n_vertices(), inc.n_vertices());
  ASSERT_EQ(fresh.n_faces(), inc.n_faces());
  EXPECT_EQ(fresh.n_edges(), inc.n_edges());
  int bad_opposite = 0, bad_boundary = 0, bad_vh = 0, bad_fan = 0;
  for (Index h = 0; h < inc.n_halfedges(); ++h)
    if (fresh.opposite(h) != inc.opposite(h)) ++bad_opposite;
  for (Index v = 0; v < inc.n_vertices(); ++v) {
    if (fresh.is_boundary_vertex(v) != inc.is_boundary_vertex(v)) ++bad_boundary;
    const Index h = inc.vertex_halfedge(v);
    if (h == kInvalid || inc.tail(h) != v ||
        (inc.is_boundary_vertex(v) && h != fresh.vertex_halfedge(v)))
      ++bad_vh;
    else if (canonical_fan(inc, v) != canonical_fan(fresh, v))
      ++bad_fan;
  }
  EXPECT_EQ(bad_opposite, 0);
  EXPECT_EQ(bad_boundary, 0);
  EXPECT_EQ(bad_vh, 0);
  EXPECT_EQ(bad_fan, 0);
}

int euler(const TriangleMesh& m) { return m.n_vertices() - m.n_edges() + m.n_faces(); }

TEST(TriangleMesh, EmptyMesh) {
  const TriangleMesh m;
  EXPECT_EQ(m.n_vertices(), 0);
  EXPECT_EQ(m.n_faces(), 0);
  EXPECT_EQ(m.n_edges(), 0);
  EXPECT_EQ(m.n_halfedges(), 0);
}

TEST(TriangleMesh, HalfedgeNumbering) {
  EXPECT_EQ(TriangleMesh::next(3), 4);
  EXPECT_EQ(TriangleMesh::next(5), 3);
  EXPECT_EQ(TriangleMesh::prev(3), 5);
  EXPECT_EQ(TriangleMesh::prev(7), 6);
  EXPECT_EQ(TriangleMesh::face(8), 2);
  const TriangleMesh t = tetrahedron();
  // Halfedge 3*f+i runs from triangles[f][i] to triangles[f][(i+1)%3].
  EXPECT_EQ(t.tail(3), 0);
  EXPECT_EQ(t.head(3), 1);
  EXPECT_EQ(t.tail(5), 3);
  EXPECT_EQ(t.head(5), 0);
}

TEST(TriangleMesh, Tetrahedron) {
  const TriangleMesh t = tetrahedron();
  EXPECT_EQ(t.n_vertices(), 4);
  EXPECT_EQ(t.n_faces(), 4);
  EXPECT_EQ(t.n_halfedges(), 12);
  EXPECT_EQ(t.n_edges(), 6);
  EXPECT_EQ(euler(t), 2);
  for (Index h = 0; h < 12; ++h) EXPECT_NE(t.opposite(h), kInvalid);
  // Face 0 = (0, 2, 1): halfedge 0 is 0->2; its twin 2->0 is in face 2 = (0, 3, 2).
  EXPECT_EQ(t.opposite(0), 8);
  for (Index v = 0; v < 4; ++v) {
    EXPECT_FALSE(t.is_boundary_vertex(v));
    EXPECT_EQ(neighbors(t, v).size(), 3u);
  }
  for (Index v = 0; v < 4; ++v)
    for (Index u = 0; u < 4; ++u) {
      if (u == v) continue;
      const Index h = t.find_halfedge(v, u);
      ASSERT_NE(h, kInvalid);
      EXPECT_EQ(t.tail(h), v);
      EXPECT_EQ(t.head(h), u);
      EXPECT_EQ(t.find_edge(v, u), h);
    }
  EXPECT_EQ(t.find_halfedge(2, 2), kInvalid);
  EXPECT_DOUBLE_EQ(t.edge_length(1, 2), std::sqrt(2.0));
  expect_valid_connectivity(t);
}

TEST(TriangleMesh, OctahedronRotationIsCounterClockwiseSeenFromOutside) {
  const TriangleMesh m = octahedron();
  EXPECT_EQ(m.n_edges(), 12);
  EXPECT_EQ(euler(m), 2);
  expect_valid_connectivity(m);
  // Opposite vertices share no edge.
  EXPECT_EQ(m.find_edge(0, 1), kInvalid);
  EXPECT_EQ(m.find_edge(4, 5), kInvalid);
  for (Index v = 0; v < 6; ++v) {
    const std::vector<Index> n = neighbors(m, v);
    ASSERT_EQ(n.size(), 4u);
    const Eigen::Vector3d c = m.position(v);
    for (std::size_t k = 0; k < 4; ++k) {
      const Eigen::Vector3d a = m.position(n[k]) - c, b = m.position(n[(k + 1) % 4]) - c;
      EXPECT_GT(a.cross(b).dot(c), 0) << "vertex " << v << " spoke " << k;
    }
    // rotate_ccw goes the same way as for_each_neighbor.
    const Index h = m.vertex_halfedge(v);
    EXPECT_EQ(m.head(m.rotate_ccw(h)), n[1]);
    EXPECT_EQ(m.head(m.rotate_cw(h)), n[3]);
  }
}

TEST(TriangleMesh, ClosedFanDisk) {
  const TriangleMesh m = closed_fan(6);
  EXPECT_EQ(m.n_vertices(), 7);
  EXPECT_EQ(m.n_faces(), 6);
  EXPECT_EQ(m.n_edges(), 12);
  EXPECT_EQ(euler(m), 1);
  expect_valid_connectivity(m);
  EXPECT_FALSE(m.is_boundary_vertex(0));
  int boundary_halfedges = 0;
  for (Index h = 0; h < m.n_halfedges(); ++h) boundary_halfedges += m.is_boundary_halfedge(h);
  EXPECT_EQ(boundary_halfedges, 6);
  // The centre's neighbours are the rim, counter-clockwise (cyclic order).
  std::vector<Index> n = canonical_fan(m, 0);
  EXPECT_EQ(n, (std::vector<Index>{1, 2, 3, 4, 5, 6}));
  for (Index v = 1; v <= 6; ++v) {
    EXPECT_TRUE(m.is_boundary_vertex(v));
    const Index h = m.vertex_halfedge(v);
    ASSERT_TRUE(m.is_boundary_halfedge(h));
    // Rim v -> v+1 is the outgoing boundary halfedge (surface to the left).
    const Index next_rim = v % 6 + 1, prev_rim = (v + 4) % 6 + 1;
    EXPECT_EQ(m.head(h), next_rim);
    // Boundary vertex: its neighbours from the boundary spoke round to the
    // closing spoke: next rim, centre, previous rim.
    EXPECT_EQ(neighbors(m, v), (std::vector<Index>{next_rim, 0, prev_rim}));
    EXPECT_EQ(m.rotate_cw(h), kInvalid);
    // The closing spoke prev_rim -> v has no outgoing halfedge from v.
    EXPECT_EQ(m.find_halfedge(v, prev_rim), kInvalid);
    const Index e = m.find_edge(v, prev_rim);
    ASSERT_NE(e, kInvalid);
    EXPECT_EQ(m.tail(e), prev_rim);
    EXPECT_EQ(m.head(e), v);
  }
}

TEST(TriangleMesh, OpenFanWithBoundaryCentre) {
  // Centre 0 on the boundary; rim 1..4; three triangles.
  const TriangleMesh m({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 1, 0}},
                       {Tri{0, 1, 2}, Tri{0, 2, 3}, Tri{0, 3, 4}});
  EXPECT_EQ(m.n_edges(), 7);
  EXPECT_EQ(euler(m), 1);
  expect_valid_connectivity(m);
  for (Index v = 0; v < 5; ++v) EXPECT_TRUE(m.is_boundary_vertex(v));
  const Index h = m.vertex_halfedge(0);
  EXPECT_EQ(m.head(h), 1);
  EXPECT_EQ(neighbors(m, 0), (std::vector<Index>{1, 2, 3, 4}));
  const Index h2 = m.rotate_ccw(h);
  ASSERT_NE(h2, kInvalid);
  EXPECT_EQ(m.head(h2), 2);
  const Index h3 = m.rotate_ccw(h2);
  ASSERT_NE(h3, kInvalid);
  EXPECT_EQ(m.head(h3), 3);
  EXPECT_EQ(m.rotate_ccw(h3), kInvalid);
  EXPECT_EQ(m.rotate_cw(h3), h2);
  EXPECT_EQ(m.rotate_cw(h2), h);
  EXPECT_EQ(m.rotate_cw(h), kInvalid);
  EXPECT_EQ(m.find_halfedge(0, 4), kInvalid);
  EXPECT_NE(m.find_edge(0, 4), kInvalid);
  EXPECT_EQ(m.find_edge(1, 3), kInvalid);
  EXPECT_EQ(m.find_edge(1, 4), kInvalid);
  // Rim vertex 2: interior spokes only to 1, 0, 3.
  EXPECT_EQ(neighbors(m, 2), (std::vector<Index>{3, 0, 1}));
}

TEST(TriangleMesh, PlanarGrid) {
  const TriangleMesh m = planar_grid(5);
  EXPECT_EQ(m.n_vertices(), 36);
  EXPECT_EQ(m.n_faces(), 50);
  EXPECT_EQ(m.n_edges(), 85);  // 60 axis edges + 25 diagonals
  EXPECT_EQ(euler(m), 1);
  expect_valid_connectivity(m);
  int boundary = 0;
  for (Index v = 0; v < m.n_vertices(); ++v) boundary += m.is_boundary_vertex(v);
  EXPECT_EQ(boundary, 20);
}

TEST(TriangleMesh, SplitEdgeOnTetrahedron) {
  TriangleMesh t = tetrahedron();
  const Index h = t.find_halfedge(1, 2);
  ASSERT_NE(h, kInvalid);
  const Index m = t.split_edge(h);
  EXPECT_EQ(m, 4);
  EXPECT_EQ(t.n_vertices(), 5);
  EXPECT_EQ(t.n_faces(), 6);
  EXPECT_EQ(t.n_edges(), 9);
  EXPECT_EQ(euler(t), 2);
  EXPECT_TRUE(t.position(4).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
  EXPECT_EQ(t.find_edge(1, 2), kInvalid);
  for (Index u : {0, 1, 2, 3}) EXPECT_NE(t.find_edge(4, u), kInvalid) << u;
  expect_valid_connectivity(t);
  expect_same_as_rebuilt(t);
  // Splitting at a given point.
  const Index m2 = t.split_edge(t.find_halfedge(0, 3), Eigen::Vector3d(0, 0, 0.25));
  EXPECT_EQ(m2, 5);
  EXPECT_EQ(t.position(5), Eigen::Vector3d(0, 0, 0.25));
  expect_valid_connectivity(t);
  expect_same_as_rebuilt(t);
}

TEST(TriangleMesh, SplitEdgeKeepsOrientation) {
  TriangleMesh t = octahedron();
  for (Index h : {0, 7, 13, 20}) t.split_edge(h);
  double volume = 0;
  for (const Tri& f : t.triangles())
    volume += t.position(f[0]).dot(t.position(f[1]).cross(t.position(f[2]))) / 6.0;
  EXPECT_NEAR(volume, 4.0 / 3.0, 1e-12);  // midpoints lie on the faces: same volume
  for (Index h = 0; h < t.n_halfedges(); ++h) EXPECT_NE(t.opposite(h), kInvalid);
  expect_same_as_rebuilt(t);
}

TEST(TriangleMesh, ManyRandomSplitsOnGenus2Surface) {
  const auto s = tailor::generate::generate_genus_surface({.genus = 2, .target_vertices = 1000});
  TriangleMesh m(s.positions, s.triangles);
  const int chi = euler(m);
  EXPECT_EQ(chi, -2);
  expect_valid_connectivity(m);
  std::mt19937 rng(12345);
  for (int batch = 0; batch < 10; ++batch) {
    for (int k = 0; k < 50; ++k) {
      const Index nv = m.n_vertices(), nf = m.n_faces(), ne = m.n_edges();
      const Index h = std::uniform_int_distribution<Index>(0, m.n_halfedges() - 1)(rng);
      ASSERT_FALSE(m.is_boundary_halfedge(h));
      const Index a = m.tail(h), b = m.head(h);
      const Eigen::Vector3d mid = 0.5 * (m.position(a) + m.position(b));
      const Index v = m.split_edge(h);
      ASSERT_EQ(v, nv);
      ASSERT_EQ(m.n_vertices(), nv + 1);
      ASSERT_EQ(m.n_faces(), nf + 2);
      ASSERT_EQ(m.n_edges(), ne + 3);
      EXPECT_TRUE(m.position(v).isApprox(mid));
      EXPECT_EQ(m.find_edge(a, b), kInvalid);
      EXPECT_NE(m.find_halfedge(a, v), kInvalid);
      EXPECT_NE(m.find_halfedge(v, b), kInvalid);
      EXPECT_NE(m.find_halfedge(b, v), kInvalid);
      EXPECT_NE(m.find_halfedge(v, a), kInvalid);
      EXPECT_EQ(neighbors(m, v).size(), 4u);
    }
    SCOPED_TRACE(::testing::Message() << "after batch " << batch);
    expect_same_as_rebuilt(m);
    EXPECT_EQ(euler(m), chi);
    if (::testing::Test::HasFailure()) break;
  }
  expect_valid_connectivity(m);
}

TEST(TriangleMesh, RandomSplitsNextToTheBoundary) {
  // On an open grid, splits of interior edges touch boundary vertices, whose
  // vertex_halfedge must stay their outgoing boundary halfedge.
  TriangleMesh m = planar_grid(4);
  std::mt19937 rng(777);
  int splits = 0;
  while (splits < 300) {
    const Index h = std::uniform_int_distribution<Index>(0, m.n_halfedges() - 1)(rng);
    if (m.is_boundary_halfedge(h)) continue;
    m.split_edge(h);
    ++splits;
    SCOPED_TRACE(::testing::Message() << "after split " << splits);
    expect_same_as_rebuilt(m);
    EXPECT_EQ(euler(m), 1);
    if (::testing::Test::HasFailure()) break;
  }
  expect_valid_connectivity(m);
}

TEST(TriangleMesh, FlipEdgeReplacesTheDiagonal) {
  TriangleMesh t = octahedron();
  const Index h = 0;
  const Index a = t.tail(h), b = t.head(h);
  const Index c = t.tail(TriangleMesh::prev(h)), d = t.tail(TriangleMesh::prev(t.opposite(h)));
  ASSERT_EQ(t.find_edge(c, d), kInvalid);  // opposite octahedron corners
  const Index edges = t.n_edges();
  t.flip_edge(h);
  EXPECT_EQ(t.find_edge(a, b), kInvalid);
  EXPECT_NE(t.find_edge(c, d), kInvalid);
  EXPECT_EQ(t.n_edges(), edges);
  EXPECT_EQ(euler(t), 2);
  expect_valid_connectivity(t);
  expect_same_as_rebuilt(t);
}

TEST(TriangleMesh, RandomFlipsAndSplitsNextToTheBoundary) {
  // Flips of interior edges next to the boundary must keep boundary
  // vertices pointing at their outgoing boundary halfedge.
  TriangleMesh m = planar_grid(5);
  std::mt19937 rng(4242);
  int flips = 0;
  for (int k = 0; k < 400; ++k) {
    const Index h = std::uniform_int_distribution<Index>(0, m.n_halfedges() - 1)(rng);
    if (m.is_boundary_halfedge(h)) continue;
    if (k % 5 == 0) {
      m.split_edge(h);
      continue;
    }
    const Index c = m.tail(TriangleMesh::prev(h)), d = m.tail(TriangleMesh::prev(m.opposite(h)));
    if (c == d || m.find_edge(c, d) != kInvalid) continue;
    m.flip_edge(h);
    ++flips;
  }
  EXPECT_GT(flips, 100);
  expect_valid_connectivity(m);
  expect_same_as_rebuilt(m);
  for (Index v = 0; v < m.n_vertices(); ++v)
    if (m.is_boundary_vertex(v)) {
      EXPECT_TRUE(m.is_boundary_halfedge(m.vertex_halfedge(v))) << v;
    }
}

}  // namespace
