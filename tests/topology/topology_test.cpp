// Tests of compute_topology, boundary_loops and SurfaceType on analytic and generated meshes.
#include "framework/topology/topology.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <set>
#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "framework/generate/genus_surface.h"

namespace {

using tailor::mesh::Index;
using tailor::mesh::kInvalid;
using tailor::mesh::TriangleMesh;
using tailor::topology::compute_topology;
using tailor::topology::SurfaceType;
using tailor::topology::Topology;
using Tri = std::array<Index, 3>;
constexpr double kPi = std::numbers::pi;

struct Mesh {
  std::vector<Eigen::Vector3d> p;
  std::vector<Tri> t;
  TriangleMesh build() const { return TriangleMesh(p, t); }
};

Mesh tetrahedron() {
  return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
          {Tri{0, 2, 1}, Tri{0, 1, 3}, Tri{0, 3, 2}, Tri{1, 2, 3}}};
}

Mesh octahedron() {
  return {{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}},
          {Tri{0, 2, 4}, Tri{2, 1, 4}, Tri{1, 3, 4}, Tri{3, 0, 4}, Tri{2, 0, 5}, Tri{1, 2, 5},
           Tri{3, 1, 5}, Tri{0, 3, 5}}};
}

/// Unit square [0,n]^2 split into n x n quads, counter-clockwise seen from +z.
Mesh square_disk(int n) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.p.emplace_back(i, j, 0);
  auto id = [&](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

/// Planar annulus with `sectors` sectors and `rings` rings of quads between
/// radius 1 and 1 + rings, counter-clockwise seen from +z.
Mesh planar_annulus(int sectors, int rings) {
  Mesh m;
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s < sectors; ++s) {
      const double a = 2 * kPi * s / sectors;
      m.p.emplace_back((1 + r) * std::cos(a), (1 + r) * std::sin(a), 0);
    }
  auto id = [&](int s, int r) { return static_cast<Index>(r * sectors + s % sectors); };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < sectors; ++s) {
      m.t.push_back({id(s, r), id(s, r + 1), id(s + 1, r + 1)});
      m.t.push_back({id(s, r), id(s + 1, r + 1), id(s + 1, r)});
    }
  return m;
}

/// Torus grid (major radius 3, minor 1), nu x nv quads, outward.
Mesh torus(int nu, int nv) {
  Mesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double a = 2 * kPi * i / nu, b = 2 * kPi * j / nv;
      m.p.emplace_back((3 + std::cos(b)) * std::cos(a), (3 + std::cos(b)) * std::sin(a),
                       std::sin(b));
    }
  auto id = [&](int i, int j) { return static_cast<Index>((i % nu) * nv + j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

/// UV sphere: poles plus `rings` latitude rings of `sectors` vertices, outward.
Mesh uv_sphere(int sectors, int rings) {
  Mesh m;
  m.p.emplace_back(0, 0, 1);
  for (int r = 1; r <= rings; ++r) {
    const double th = kPi * r / (rings + 1);
    for (int s = 0; s < sectors; ++s) {
      const double a = 2 * kPi * s / sectors;
      m.p.emplace_back(std::sin(th) * std::cos(a), std::sin(th) * std::sin(a), std::cos(th));
    }
  }
  m.p.emplace_back(0, 0, -1);
  const Index south = static_cast<Index>(m.p.size() - 1);
  auto id = [&](int r, int s) { return static_cast<Index>(1 + (r - 1) * sectors + s % sectors); };
  for (int s = 0; s < sectors; ++s) m.t.push_back({0, id(1, s), id(1, s + 1)});
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < sectors; ++s) {
      m.t.push_back({id(r, s), id(r + 1, s), id(r + 1, s + 1)});
      m.t.push_back({id(r, s), id(r + 1, s + 1), id(r, s + 1)});
    }
  for (int s = 0; s < sectors; ++s) m.t.push_back({id(rings, s), south, id(rings, s + 1)});
  return m;
}

/// Removes the listed faces (which must be pairwise vertex-disjoint so that
/// each leaves a separate triangular hole).
Mesh remove_faces(Mesh m, std::vector<int> faces) {
  std::sort(faces.rbegin(), faces.rend());
  for (int f : faces) m.t.erase(m.t.begin() + f);
  return m;
}

/// Asserts the boundary loop conventions: each loop is a cycle of boundary
/// halfedges (surface to the left), starts at its smallest vertex, loops are
/// sorted by first vertex, and together they cover every boundary vertex once.
void expect_loop_conventions(const TriangleMesh& m, const Topology& t) {
  std::set<Index> seen;
  Index previous_first = -1;
  for (const auto& loop : t.boundary_loops) {
    ASSERT_GE(loop.size(), 3u);
    EXPECT_EQ(loop.front(), *std::min_element(loop.begin(), loop.end()));
    EXPECT_GT(loop.front(), previous_first);
    previous_first = loop.front();
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Index a = loop[i], b = loop[(i + 1) % loop.size()];
      EXPECT_TRUE(m.is_boundary_vertex(a));
      EXPECT_TRUE(seen.insert(a).second) << "vertex " << a << " in two loops";
      const Index h = m.find_halfedge(a, b);
      ASSERT_NE(h, kInvalid) << a << "->" << b;
      EXPECT_TRUE(m.is_boundary_halfedge(h)) << a << "->" << b;
    }
  }
  Index n_boundary = 0;
  for (Index v = 0; v < m.n_vertices(); ++v) n_boundary += m.is_boundary_vertex(v);
  EXPECT_EQ(static_cast<Index>(seen.size()), n_boundary);
  ASSERT_EQ(t.boundary_lengths.size(), t.boundary_loops.size());
}

double signed_area_xy(const TriangleMesh& m, const std::vector<Index>& loop) {
  double a = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const auto& p = m.position(loop[i]);
    const auto& q = m.position(loop[(i + 1) % loop.size()]);
    a += 0.5 * (p.x() * q.y() - q.x() * p.y());
  }
  return a;
}

void expect_type(const Topology& t, int genus, int boundaries, int chi) {
  EXPECT_EQ(t.type.genus, genus);
  EXPECT_EQ(t.type.boundaries, boundaries);
  EXPECT_EQ(t.euler_characteristic, chi);
  EXPECT_EQ(t.euler_characteristic, t.vertices - t.edges + t.faces);
  EXPECT_EQ(static_cast<int>(t.boundary_loops.size()), boundaries);
}

TEST(Topology, TetrahedronIsASphere) {
  const TriangleMesh m = tetrahedron().build();
  const Topology t = compute_topology(m);
  EXPECT_EQ(t.vertices, 4);
  EXPECT_EQ(t.edges, 6);
  EXPECT_EQ(t.faces, 4);
  expect_type(t, 0, 0, 2);
  EXPECT_TRUE(t.boundary_lengths.empty());
  EXPECT_EQ(t.components, 1);
  EXPECT_FALSE(t.type.admits_pants_decomposition());
  EXPECT_EQ(t.type.name(), "sphere");
}

TEST(Topology, OctahedronAndUvSphere) {
  const Topology t = compute_topology(octahedron().build());
  EXPECT_EQ(t.vertices, 6);
  EXPECT_EQ(t.edges, 12);
  EXPECT_EQ(t.faces, 8);
  expect_type(t, 0, 0, 2);
  const Topology s = compute_topology(uv_sphere(10, 7).build());
  EXPECT_EQ(s.vertices, 72);
  expect_type(s, 0, 0, 2);
  EXPECT_EQ(s.type.name(), "sphere");
}

TEST(Topology, SquareDisk) {
  const TriangleMesh m = square_disk(4).build();
  const Topology t = compute_topology(m);
  expect_type(t, 0, 1, 1);
  expect_loop_conventions(m, t);
  ASSERT_EQ(t.boundary_loops.size(), 1u);
  EXPECT_EQ(t.boundary_loops[0].size(), 16u);
  EXPECT_NEAR(t.boundary_lengths[0], 16.0, 1e-12);
  // Vertex 0 = (0,0) is the first; the surface on the left means the loop
  // runs counter-clockwise: 0 -> 1 along the x axis.
  EXPECT_EQ(t.boundary_loops[0][0], 0);
  EXPECT_EQ(t.boundary_loops[0][1], 1);
  EXPECT_GT(signed_area_xy(m, t.boundary_loops[0]), 0);
  EXPECT_NEAR(signed_area_xy(m, t.boundary_loops[0]), 16.0, 1e-12);
  EXPECT_EQ(t.type.name(), "disk");
  EXPECT_FALSE(t.type.admits_pants_decomposition());
  EXPECT_EQ(tailor::topology::boundary_loops(m), t.boundary_loops);
}

TEST(Topology, SingleTriangle) {
  const TriangleMesh m({{0, 0, 0}, {3, 0, 0}, {0, 4, 0}}, {Tri{0, 1, 2}});
  const Topology t = compute_topology(m);
  expect_type(t, 0, 1, 1);
  ASSERT_EQ(t.boundary_loops.size(), 1u);
  EXPECT_EQ(t.boundary_loops[0], (std::vector<Index>{0, 1, 2}));
  EXPECT_NEAR(t.boundary_lengths[0], 12.0, 1e-12);
}

TEST(Topology, PlanarAnnulus) {
  const int sectors = 12;
  const TriangleMesh m = planar_annulus(sectors, 3).build();
  const Topology t = compute_topology(m);
  expect_type(t, 0, 2, 0);
  expect_loop_conventions(m, t);
  ASSERT_EQ(t.boundary_loops.size(), 2u);
  // Inner circle (radius 1, vertices 0..11) first, outer (radius 4) second.
  EXPECT_EQ(t.boundary_loops[0].size(), 12u);
  EXPECT_EQ(t.boundary_loops[1].size(), 12u);
  EXPECT_EQ(t.boundary_loops[0][0], 0);
  EXPECT_EQ(t.boundary_loops[1][0], 3 * sectors);
  const double chord = 2 * sectors * std::sin(kPi / sectors);
  EXPECT_NEAR(t.boundary_lengths[0], chord, 1e-9);
  EXPECT_NEAR(t.boundary_lengths[1], 4 * chord, 1e-9);
  // Surface on the left: the inner loop runs clockwise, the outer one counter-clockwise.
  EXPECT_LT(signed_area_xy(m, t.boundary_loops[0]), 0);
  EXPECT_GT(signed_area_xy(m, t.boundary_loops[1]), 0);
  EXPECT_EQ(t.type.name(), "annulus");
  EXPECT_FALSE(t.type.admits_pants_decomposition());
}

TEST(Topology, SphereWithHoles) {
  // A UV sphere with 10 sectors and 7 rings; faces of the ring band between
  // rings r and r+1 start at 10 + 20 (r - 1). Faces 20, 26 (ring band 1) and
  // 60 (band 3) share no vertex.
  const Mesh sphere = uv_sphere(10, 7);
  const std::vector<std::tuple<std::vector<int>, int, std::string>> cases = {
      {{20}, 1, "disk"}, {{20, 26}, 2, "annulus"}, {{20, 26, 60}, 3, "(0, 3) surface"}};
  for (const auto& [holes, b, name] : cases) {
    SCOPED_TRACE(name);
    const TriangleMesh m = remove_faces(sphere, holes).build();
    const Topology t = compute_topology(m);
    expect_type(t, 0, b, 2 - b);
    expect_loop_conventions(m, t);
    for (const auto& loop : t.boundary_loops) EXPECT_EQ(loop.size(), 3u);
    EXPECT_EQ(t.type.name(), name);
  }
}

TEST(Topology, PairOfPants) {
  const TriangleMesh m = remove_faces(uv_sphere(10, 7), {20, 26, 60}).build();
  const Topology t = compute_topology(m);
  expect_type(t, 0, 3, -1);
  EXPECT_TRUE(t.type.admits_pants_decomposition());
  EXPECT_EQ(t.type.n_cycles(), 0);
  EXPECT_EQ(t.type.n_pants(), 1);
  EXPECT_EQ(t.type.why_no_decomposition(), "");
  for (double len : t.boundary_lengths) EXPECT_GT(len, 0);
}

TEST(Topology, TorusGrid) {
  const TriangleMesh m = torus(12, 8).build();
  const Topology t = compute_topology(m);
  EXPECT_EQ(t.vertices, 96);
  EXPECT_EQ(t.edges, 288);
  EXPECT_EQ(t.faces, 192);
  expect_type(t, 1, 0, 0);
  EXPECT_EQ(t.type.name(), "torus");
  EXPECT_FALSE(t.type.admits_pants_decomposition());
  EXPECT_NE(t.type.why_no_decomposition(), "");
}

TEST(Topology, TorusWithOneHole) {
  const TriangleMesh m = remove_faces(torus(12, 8), {37}).build();
  const Topology t = compute_topology(m);
  expect_type(t, 1, 1, -1);
  expect_loop_conventions(m, t);
  ASSERT_EQ(t.boundary_loops.size(), 1u);
  EXPECT_EQ(t.boundary_loops[0].size(), 3u);
  EXPECT_TRUE(t.type.admits_pants_decomposition());
  EXPECT_EQ(t.type.n_cycles(), 1);
  EXPECT_EQ(t.type.n_pants(), 1);
  EXPECT_EQ(t.type.name(), "(1, 1) surface");
}

TEST(Topology, TorusWithTwoHolesAndTheirLengths) {
  // Faces 0 and 2 * 8 * 6 + 8 (quads (0,0) and (6,4)) share no vertex.
  const Mesh base = torus(12, 8);
  const TriangleMesh m = remove_faces(base, {0, 104}).build();
  const Topology t = compute_topology(m);
  expect_type(t, 1, 2, -2);
  expect_loop_conventions(m, t);
  EXPECT_EQ(t.type.n_cycles(), 2);
  EXPECT_EQ(t.type.n_pants(), 2);
  for (std::size_t k = 0; k < 2; ++k) {
    const int f = k == 0 ? 0 : 104;
    const Tri& tri = base.t[f];
    double expected = 0;
    for (int i = 0; i < 3; ++i) expected += (base.p[tri[i]] - base.p[tri[(i + 1) % 3]]).norm();
    EXPECT_NEAR(t.boundary_lengths[k], expected, 1e-12);
    // The hole's loop runs against the removed triangle's orientation.
    const auto& loop = t.boundary_loops[k];
    ASSERT_EQ(loop.size(), 3u);
    EXPECT_EQ(std::set<Index>(loop.begin(), loop.end()), std::set<Index>(tri.begin(), tri.end()));
    const auto at = std::find(tri.begin(), tri.end(), loop[0]) - tri.begin();
    EXPECT_EQ(loop[1], tri[(at + 2) % 3]);
  }
}

TEST(Topology, GeneratedSurfaces) {
  for (int g = 1; g <= 6; ++g) {
    SCOPED_TRACE(::testing::Message() << "genus " << g);
    const auto s = tailor::generate::generate_genus_surface({.genus = g, .target_vertices = 1500});
    const TriangleMesh m(s.positions, s.triangles);
    const Topology t = compute_topology(m);
    expect_type(t, g, 0, 2 - 2 * g);
    EXPECT_EQ(2 * t.edges, 3 * t.faces);
    EXPECT_TRUE(t.boundary_lengths.empty());
    if (g == 1) {
      EXPECT_FALSE(t.type.admits_pants_decomposition());
      EXPECT_EQ(t.type.name(), "torus");
      continue;
    }
    EXPECT_TRUE(t.type.admits_pants_decomposition());
    EXPECT_EQ(t.type.n_cycles(), 3 * g - 3);
    EXPECT_EQ(t.type.n_pants(), 2 * g - 2);
    EXPECT_EQ(t.type.name(), fmt::format("({}, 0) surface", g));
    EXPECT_EQ(t.type.why_no_decomposition(), "");
  }
}

TEST(Topology, SurfaceTypeNamesAndReasons) {
  for (int g = 0; g <= 4; ++g)
    for (int b = 0; b <= 5; ++b) {
      SCOPED_TRACE(::testing::Message() << "g=" << g << " b=" << b);
      const SurfaceType t{.genus = g, .boundaries = b};
      const bool special = (g == 0 && b <= 2) || (g == 1 && b == 0);
      EXPECT_EQ(t.admits_pants_decomposition(), !special);
      EXPECT_EQ(t.why_no_decomposition().empty(), !special);
      EXPECT_EQ(t.n_cycles(), 3 * g + b - 3);
      EXPECT_EQ(t.n_pants(), 2 * g + b - 2);
      EXPECT_FALSE(t.name().empty());
      if (!special) {
        EXPECT_EQ(t.name(), fmt::format("({}, {}) surface", g, b));
        EXPECT_GE(t.n_cycles(), 0);
        EXPECT_GE(t.n_pants(), 1);
      } else {
        const std::string why = t.why_no_decomposition();
        EXPECT_NE(why.find(t.name()), std::string::npos) << why;
        EXPECT_EQ(why.find('\n'), std::string::npos) << why;
      }
    }
  EXPECT_EQ((SurfaceType{0, 0}).name(), "sphere");
  EXPECT_EQ((SurfaceType{0, 1}).name(), "disk");
  EXPECT_EQ((SurfaceType{0, 2}).name(), "annulus");
  EXPECT_EQ((SurfaceType{1, 0}).name(), "torus");
  EXPECT_EQ((SurfaceType{0, 3}).name(), "(0, 3) surface");
  EXPECT_EQ((SurfaceType{2, 0}).name(), "(2, 0) surface");
}

}  // namespace
