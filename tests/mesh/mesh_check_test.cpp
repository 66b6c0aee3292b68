// Tests of mesh::check_mesh: every error and warning kind on small soups built in code.
#include "framework/mesh/mesh_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "framework/core/error.h"
#include "test_support.h"

namespace {

using tailor::mesh::check_mesh;
using tailor::mesh::Index;
using tailor::mesh::kInvalid;
using tailor::mesh::MeshCheckOptions;
using tailor::mesh::MeshCheckResult;
using tailor::mesh::MeshProblem;
using tailor::mesh::PolygonSoup;
using tailor::mesh::TriangleMesh;

using Point = std::array<double, 3>;
using Face = std::vector<std::int64_t>;

PolygonSoup make_soup(const std::vector<Point>& points, const std::vector<Face>& faces,
                      const std::string& source = "test.off") {
  PolygonSoup s;
  s.points = points;
  s.source = source;
  for (const Face& f : faces) s.add_face(f.data(), f.size());
  return s;
}

// Outward-oriented tetrahedron.
const std::vector<Point> kTetraPoints = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const std::vector<Face> kTetraFaces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

// Outward-oriented octahedron (vertices +x -x +y -y +z -z).
const std::vector<Point> kOctaPoints = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                        {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
const std::vector<Face> kOctaFaces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                      {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};

std::vector<Face> shifted(const std::vector<Face>& faces, std::int64_t offset) {
  std::vector<Face> out = faces;
  for (Face& f : out)
    for (auto& v : f) v += offset;
  return out;
}

std::vector<Point> translated(const std::vector<Point>& points, double dx) {
  std::vector<Point> out = points;
  for (Point& p : out) p[0] += dx;
  return out;
}

template <class T>
std::vector<T> concat(std::vector<T> a, const std::vector<T>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

bool has_kind(const std::vector<MeshProblem>& problems, const std::string& kind) {
  return std::any_of(problems.begin(), problems.end(),
                     [&](const MeshProblem& p) { return p.kind == kind; });
}

const MeshProblem* find_kind(const std::vector<MeshProblem>& problems, const std::string& kind) {
  for (const MeshProblem& p : problems)
    if (p.kind == kind) return &p;
  return nullptr;
}

std::string kinds(const std::vector<MeshProblem>& problems) {
  std::string s;
  for (const MeshProblem& p : problems) s += "[" + p.kind + ": " + p.message + "] ";
  return s;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// The result must have exactly one error, of `kind`, whose message names the
/// source and contains every keyword, and no mesh.
void expect_single_error(const MeshCheckResult& r, const std::string& kind,
                         const std::vector<std::string>& keywords) {
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.mesh.has_value());
  ASSERT_EQ(r.errors.size(), 1u) << kinds(r.errors);
  EXPECT_EQ(r.errors[0].kind, kind) << kinds(r.errors);
  const std::string& msg = r.errors[0].message;
  EXPECT_EQ(msg.rfind("test.off: ", 0), 0u) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  for (const std::string& k : keywords)
    EXPECT_TRUE(contains(msg, k)) << "'" << k << "' not in: " << msg;
  EXPECT_EQ(r.first_error(), msg);
}

/// Every halfedge has a twin running the other way (closed, consistently oriented).
void expect_closed_and_consistent(const TriangleMesh& m) {
  for (Index h = 0; h < m.n_halfedges(); ++h) {
    const Index o = m.opposite(h);
    ASSERT_NE(o, kInvalid) << "halfedge " << h << " has no twin";
    EXPECT_EQ(m.tail(o), m.head(h));
    EXPECT_EQ(m.head(o), m.tail(h));
  }
}

double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles())
    v += m.position(t[0]).dot(m.position(t[1]).cross(m.position(t[2]))) / 6.0;
  return v;
}

/// A grid of nu x nv quads (two triangles each), wrapped in u when wrap_u
/// (with the v direction reversed across the seam when twist_u: a Möbius
/// strip, or a Klein bottle when also wrap_v).
struct Grid {
  std::vector<Point> points;
  std::vector<Face> faces;
};
Grid make_grid(int nu, int nv, bool wrap_u, bool twist_u, bool wrap_v) {
  Grid g;
  const int pu = wrap_u ? nu : nu + 1, pv = wrap_v ? nv : nv + 1;
  for (int i = 0; i < pu; ++i)
    for (int j = 0; j < pv; ++j) {
      // Positions only need to be distinct and non-degenerate: part of a torus.
      const double a = (wrap_u ? 2 : 1.5) * std::numbers::pi * i / nu;
      const double b = (wrap_v ? 2 : 1) * std::numbers::pi * j / nv;
      g.points.push_back(
          {(3 + std::cos(b)) * std::cos(a), (3 + std::cos(b)) * std::sin(a), std::sin(b)});
    }
  auto id = [&](int i, int j) -> std::int64_t {
    if (i == nu && wrap_u) {
      i = 0;
      if (twist_u) j = (wrap_v ? (nv - j) % nv : nv - j);
    }
    if (j == nv && wrap_v) j = 0;
    return static_cast<std::int64_t>(i) * pv + j;
  };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const auto v00 = id(i, j), v10 = id(i + 1, j), v11 = id(i + 1, j + 1), v01 = id(i, j + 1);
      g.faces.push_back({v00, v10, v11});
      g.faces.push_back({v00, v11, v01});
    }
  return g;
}

TEST(MeshCheck, ValidTetrahedronHasNoProblems) {
  const MeshCheckResult r = check_mesh(make_soup(kTetraPoints, kTetraFaces));
  ASSERT_TRUE(r.ok()) << kinds(r.errors);
  EXPECT_TRUE(r.errors.empty());
  EXPECT_TRUE(r.warnings.empty()) << kinds(r.warnings);
  EXPECT_EQ(r.first_error(), "");
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.input_vertices, 4);
  EXPECT_EQ(r.input_faces, 4);
  EXPECT_EQ(r.mesh->n_vertices(), 4);
  EXPECT_EQ(r.mesh->n_faces(), 4);
  EXPECT_EQ(r.mesh->n_edges(), 6);
  EXPECT_EQ(r.input_vertex_of, (std::vector<Index>{0, 1, 2, 3}));
  expect_closed_and_consistent(*r.mesh);
  EXPECT_GT(signed_volume(*r.mesh), 0);
}

TEST(MeshCheck, DefaultSourceNameIsMesh) {
  PolygonSoup s = make_soup(kTetraPoints, {{0, 1, 9}}, "");
  const MeshCheckResult r = check_mesh(s);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].message.rfind("mesh: ", 0), 0u) << r.errors[0].message;
}

TEST(MeshCheck, IndexOutOfRange) {
  std::vector<Face> faces = kTetraFaces;
  faces[2] = {0, 3, 4};
  const MeshCheckResult r = check_mesh(make_soup(kTetraPoints, faces));
  expect_single_error(r, "index_out_of_range", {"face 2", "index 4", "4 vertices", "0..3"});
  EXPECT_EQ(r.input_vertices, 4);
  EXPECT_EQ(r.input_faces, 4);
}

TEST(MeshCheck, NegativeIndex) {
  std::vector<Face> faces = kTetraFaces;
  faces[1] = {0, -1, 3};
  expect_single_error(check_mesh(make_soup(kTetraPoints, faces)), "index_out_of_range",
                      {"face 1", "index -1"});
}

TEST(MeshCheck, HugeIndexIsOutOfRangeNotTruncated) {
  std::vector<Face> faces = kTetraFaces;
  faces[0] = {0, 2, (std::int64_t{1} << 32) + 1};  // would alias vertex 1 if truncated to 32 bits
  expect_single_error(check_mesh(make_soup(kTetraPoints, faces)), "index_out_of_range",
                      {"face 0", "4294967297"});
}

TEST(MeshCheck, FaceWithFewerThanThreeVertices) {
  std::vector<Face> faces = kTetraFaces;
  faces.push_back({1, 2});
  expect_single_error(check_mesh(make_soup(kTetraPoints, faces)), "degenerate_face",
                      {"face 4", "2 vertices"});
}

TEST(MeshCheck, CoordinatesWhoseSquaresOverflowOrUnderflowAreErrors) {
  // +-1e308 passed the checks and then made every length infinite (issue 11).
  std::vector<Point> huge = kTetraPoints;
  for (auto& p : huge)
    for (double& x : p) x *= 1e308;
  const MeshCheckResult h = check_mesh(make_soup(huge, kTetraFaces));
  EXPECT_FALSE(h.ok());
  ASSERT_TRUE(has_kind(h.errors, "huge_coordinates")) << kinds(h.errors);
  EXPECT_TRUE(contains(find_kind(h.errors, "huge_coordinates")->message, "rescale"));
  std::vector<Point> tiny = kTetraPoints;
  for (auto& p : tiny)
    for (double& x : p) x *= 1e-200;
  const MeshCheckResult t = check_mesh(make_soup(tiny, kTetraFaces));
  EXPECT_FALSE(t.ok());
  EXPECT_TRUE(has_kind(t.errors, "tiny_extent")) << kinds(t.errors);
  // Large but safe coordinates are fine.
  std::vector<Point> big = kTetraPoints;
  for (auto& p : big)
    for (double& x : p) x *= 1e100;
  EXPECT_FALSE(has_kind(check_mesh(make_soup(big, kTetraFaces)).errors, "huge_coordinates"));
}

TEST(MeshCheck, NanCoordinate) {
  std::vector<Point> pts = kTetraPoints;
  pts[2][1] = std::numeric_limits<double>::quiet_NaN();
  const MeshCheckResult r = check_mesh(make_soup(pts, kTetraFaces));
  EXPECT_FALSE(r.ok());
  ASSERT_TRUE(has_kind(r.errors, "nan_coordinate")) << kinds(r.errors);
  EXPECT_EQ(r.errors.size(), 1u) << kinds(r.errors);
  const std::string msg = find_kind(r.errors, "nan_coordinate")->message;
  EXPECT_TRUE(contains(msg, "vertex 2")) << msg;
  EXPECT_TRUE(contains(msg, "NaN")) << msg;
  EXPECT_TRUE(contains(msg, "1 such")) << msg;
}

TEST(MeshCheck, InfiniteCoordinates) {
  std::vector<Point> pts = kTetraPoints;
  pts[1][0] = std::numeric_limits<double>::infinity();
  pts[3][2] = -std::numeric_limits<double>::infinity();
  const MeshCheckResult r = check_mesh(make_soup(pts, kTetraFaces));
  EXPECT_FALSE(r.ok());
  const MeshProblem* p = find_kind(r.errors, "nan_coordinate");
  ASSERT_NE(p, nullptr) << kinds(r.errors);
  EXPECT_EQ(r.errors.size(), 1u) << kinds(r.errors);
  EXPECT_TRUE(contains(p->message, "vertex 1")) << p->message;
  EXPECT_TRUE(contains(p->message, "infinite")) << p->message;
  EXPECT_TRUE(contains(p->message, "2 such")) << p->message;
}

TEST(MeshCheck, ManyNanCoordinatesInALargerMesh) {
  // Enough vertices that sorting positions (for duplicates) is not a trivial
  // insertion sort; NaNs must neither crash it nor hide the error.
  Grid g = make_grid(30, 30, true, false, true);
  int bad = 0;
  for (std::size_t v = 5; v < g.points.size(); v += 7, ++bad)
    g.points[v][v % 3] = std::numeric_limits<double>::quiet_NaN();
  const MeshCheckResult r = check_mesh(make_soup(g.points, g.faces));
  EXPECT_FALSE(r.ok());
  const MeshProblem* p = find_kind(r.errors, "nan_coordinate");
  ASSERT_NE(p, nullptr) << kinds(r.errors);
  EXPECT_TRUE(contains(p->message, "vertex 5 ")) << p->message;
  EXPECT_TRUE(contains(p->message, "(" + std::to_string(bad) + " such")) << p->message;
}

TEST(MeshCheck, NanVertexIsNamedByItsInputIndex) {
  // Input vertex 0 is unused, so mesh vertex 2 is input vertex 3.
  std::vector<Point> pts = concat(std::vector<Point>{{9, 9, 9}}, kTetraPoints);
  pts[3][0] = std::numeric_limits<double>::quiet_NaN();
  const MeshCheckResult r = check_mesh(make_soup(pts, shifted(kTetraFaces, 1)));
  const MeshProblem* p = find_kind(r.errors, "nan_coordinate");
  ASSERT_NE(p, nullptr) << kinds(r.errors);
  EXPECT_TRUE(contains(p->message, "vertex 3 ")) << p->message;
}

TEST(MeshCheck, NanInUnreferencedVertexIsDroppedNotAnError) {
  std::vector<Point> pts = concat(kTetraPoints, {{std::numeric_limits<double>::quiet_NaN(), 0, 0}});
  const MeshCheckResult r = check_mesh(make_soup(pts, kTetraFaces));
  EXPECT_TRUE(r.ok()) << kinds(r.errors);
  EXPECT_TRUE(has_kind(r.warnings, "unreferenced_vertices")) << kinds(r.warnings);
}

TEST(MeshCheck, RepeatedVertexInFace) {
  std::vector<Face> faces = kTetraFaces;
  faces.push_back({1, 3, 1});
  expect_single_error(check_mesh(make_soup(kTetraPoints, faces)), "repeated_vertex",
                      {"face 4", "vertex 1 twice"});
}

TEST(MeshCheck, RepeatedVertexInPolygonAndCount) {
  std::vector<Face> faces = kTetraFaces;
  faces.push_back({0, 1, 2, 1});
  faces.push_back({3, 3, 2});
  const MeshCheckResult r = check_mesh(make_soup(kTetraPoints, faces));
  expect_single_error(r, "repeated_vertex", {"face 4", "vertex 1 twice", "2 faces"});
}

TEST(MeshCheck, NonManifoldEdge) {
  // Three triangles share the edge (0, 1).
  const std::vector<Point> pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  const MeshCheckResult r = check_mesh(make_soup(pts, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}));
  expect_single_error(r, "non_manifold_edge", {"non-manifold edge", "shared by 3 faces"});
  const std::string& msg = r.errors[0].message;
  EXPECT_TRUE(contains(msg, "(0, 1)") || contains(msg, "(1, 0)")) << msg;
  EXPECT_EQ(r.components, 1);
}

TEST(MeshCheck, NonManifoldEdgeOnClosedSurfaceWithFin) {
  // A tetrahedron with an extra fin triangle on its edge (1, 2); the edge is
  // named by input indices (vertex 0 is unused, so everything is shifted).
  std::vector<Point> pts = concat(std::vector<Point>{{5, 5, 5}}, kTetraPoints);
  pts.push_back({1, 1, -1});
  std::vector<Face> faces = shifted(kTetraFaces, 1);
  faces.push_back({2, 3, 5});
  const MeshCheckResult r = check_mesh(make_soup(pts, faces));
  ASSERT_FALSE(r.ok());
  const MeshProblem* p = find_kind(r.errors, "non_manifold_edge");
  ASSERT_NE(p, nullptr) << kinds(r.errors);
  EXPECT_TRUE(contains(p->message, "(2, 3)") || contains(p->message, "(3, 2)")) << p->message;
  EXPECT_EQ(r.errors.size(), 1u) << kinds(r.errors);
}

TEST(MeshCheck, SeveralNonManifoldEdgesAreCounted) {
  // Two separate edges each shared by three triangles (a fan of fins).
  const std::vector<Point> pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0},  {0, -1, 0},
                                  {0, 0, 1}, {2, 1, 0}, {2, -1, 0}, {2, 0, 1}};
  const MeshCheckResult r = check_mesh(make_soup(
      pts, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {1, 2, 5}, {1, 5, 6}, {1, 5, 7}, {5, 1, 3}}));
  ASSERT_FALSE(r.ok());
  const MeshProblem* p = find_kind(r.errors, "non_manifold_edge");
  ASSERT_NE(p, nullptr) << kinds(r.errors);
  EXPECT_TRUE(contains(p->message, "2 non-manifold edges in all")) << p->message;
}

TEST(MeshCheck, NonManifoldVertexTwoDisksJoinedAtAPoint) {
  // Two closed fans around vertex 0 (rims 1..4 and 5..8, the second a cone)
  // share only vertex 0, which is interior to both.
  std::vector<Point> pts = {{0, 0, 0}};
  for (int k = 0; k < 4; ++k) {
    const double a = k * std::numbers::pi / 2;
    pts.push_back({std::cos(a), std::sin(a), 0});
  }
  for (int k = 0; k < 4; ++k) {
    const double a = k * std::numbers::pi / 2;
    pts.push_back({0, std::cos(a), 3 + std::sin(a)});
  }
  const std::vector<Face> faces = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1},
                                   {0, 5, 6}, {0, 6, 7}, {0, 7, 8}, {0, 8, 5}};
  const MeshCheckResult r = check_mesh(make_soup(pts, faces));
  expect_single_error(r, "non_manifold_vertex", {"non-manifold vertex 0", "1 such"});
  EXPECT_EQ(r.components, 1);
}

TEST(MeshCheck, NonManifoldVertexTwoTetrahedraSharingAVertex) {
  // Second tetrahedron: vertices 3 (shared), 4, 5, 6.
  std::vector<Point> pts = kTetraPoints;
  for (const Point& p : kTetraPoints) pts.push_back({p[0], p[1], p[2] + 1});
  pts.erase(pts.begin() + 4);  // (0,0,1) is already vertex 3
  // Map second copy: 0 -> 3, 1 -> 4, 2 -> 5, 3 -> 6.
  std::vector<Face> faces = kTetraFaces;
  for (const Face& f : kTetraFaces) {
    Face g;
    for (auto v : f) g.push_back(v == 0 ? 3 : v + 3);
    faces.push_back(g);
  }
  const MeshCheckResult r = check_mesh(make_soup(pts, faces));
  expect_single_error(r, "non_manifold_vertex", {"non-manifold vertex 3"});
  EXPECT_EQ(r.components, 1);
}

TEST(MeshCheck, NonManifoldBowtie) {
  const std::vector<Point> pts = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  const MeshCheckResult r = check_mesh(make_soup(pts, {{0, 1, 2}, {0, 3, 4}}));
  expect_single_error(r, "non_manifold_vertex", {"non-manifold vertex 0"});
}

TEST(MeshCheck, InconsistentOrientationIsAnError) {
  std::vector<Face> faces = kTetraFaces;
  std::reverse(faces[3].begin(), faces[3].end());
  const MeshCheckResult r = check_mesh(make_soup(kTetraPoints, faces));
  expect_single_error(r, "inconsistent_orientation", {"not consistently oriented", "--reorient"});
}

TEST(MeshCheck, ReorientFlipsFacesOfClosedSurface) {
  std::vector<Face> faces = kTetraFaces;
  std::reverse(faces[3].begin(), faces[3].end());
  const MeshCheckResult r = check_mesh(make_soup(kTetraPoints, faces), {.reorient = true});
  ASSERT_TRUE(r.ok()) << kinds(r.errors);
  ASSERT_EQ(r.warnings.size(), 1u) << kinds(r.warnings);
  EXPECT_EQ(r.warnings[0].kind, "reoriented");
  EXPECT_TRUE(contains(r.warnings[0].message, "flipped 1 faces")) << r.warnings[0].message;
  expect_closed_and_consistent(*r.mesh);
  EXPECT_GT(signed_volume(*r.mesh), 0);  // face 0 was outward, so all are
  EXPECT_EQ(r.mesh->n_edges(), 6);
}

TEST(MeshCheck, ReorientManyFlippedFacesOnTorus) {
  Grid g = make_grid(8, 6, true, false, true);
  int flipped = 0;
  for (std::size_t f = 3; f < g.faces.size(); f += 5, ++flipped)
    std::reverse(g.faces[f].begin(), g.faces[f].end());
  {
    const MeshCheckResult r = check_mesh(make_soup(g.points, g.faces));
    expect_single_error(r, "inconsistent_orientation", {});
  }
  const MeshCheckResult r = check_mesh(make_soup(g.points, g.faces), {.reorient = true});
  ASSERT_TRUE(r.ok()) << kinds(r.errors);
  const MeshProblem* w = find_kind(r.warnings, "reoriented");
  ASSERT_NE(w, nullptr) << kinds(r.warnings);
  EXPECT_TRUE(contains(w->message, "flipped " + std::to_string(flipped) + " faces")) << w->message;
  expect_closed_and_consistent(*r.mesh);
  EXPECT_EQ(r.mesh->n_vertices() - r.mesh->n_edges() + r.mesh->n_faces(), 0);
}

TEST(MeshCheck, ReorientOpenSurface) {
  Grid g = make_grid(4, 4, false, false, false);
  std::reverse(g.faces[5].begin(), g.faces[5].end());
  std::reverse(g.faces[6].begin(), g.faces[6].end());
  EXPECT_FALSE(check_mesh(make_soup(g.points, g.faces)).ok());
  const MeshCheckResult r = check_mesh(make_soup(g.points, g.faces), {.reorient = true});
  ASSERT_TRUE(r.ok()) << kinds(r.errors);
  EXPECT_TRUE(has_kind(r.warnings, "reoriented"));
  int boundary = 0;
  for (Index h = 0; h < r.mesh->n_halfedges(); ++h) {
    const Index o = r.mesh->opposite(h);
    if (o == kInvalid) {
      ++boundary;
      continue;
    }
    EXPECT_EQ(r.mesh->tail(o), r.mesh->head(h));
  }
  EXPECT_EQ(boundary, 16);  // the square's perimeter
}

TEST(MeshCheck, ReorientSmallOpenGrid) {
  // 2 x 2 quads (8 triangles) with one triangle flipped: the smallest case
  // where the flipped face's corners are looked up against its old edges.
  Grid g = make_grid(2, 2, false, false, false);
  std::reverse(g.faces[2].begin(), g.faces[2].end());
  const MeshCheckResult r = check_mesh(make_soup(g.points, g.faces), {.reorient = true});
  ASSERT_TRUE(r.ok()) << kinds(r.errors);
  ASSERT_EQ(r.warnings.size(), 1u) << kinds(r.warnings);
  EXPECT_EQ(r.warnings[0].kind, "reoriented");
  EXPECT_TRUE(contains(r.warnings[0].message, "flipped 1 faces")) << r.warnings[0].message;
  EXPECT_EQ(r.mesh->n_edges(), 16);
}

TEST(MeshCheck, ConsistentlyOrientedMeshIsNotReoriented) {
  const MeshCheckResult r = check_mesh(make_soup(kTetraPoints, kTetraFaces), {.reorient = true});
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(has_kind(r.warnings, "reoriented")) << kinds(r.warnings);
}

TEST(MeshCheck, MoebiusStripIsNonOrientable) {
  const Grid g = make_grid(8, 2, true, true, false);
  for (bool reorient : {false, true}) {
    SCOPED_TRACE(reorient ? "reorient" : "no reorient");
    const MeshCheckResult r = check_mesh(make_soup(g.points, g.faces), {.reorient = reorient});
    expect_single_error(r, "non_orientable", {"non-orientable"});
    EXPECT_EQ(r.components, 1);
  }
}

TEST(MeshCheck, KleinBottleIsNonOrientable) {
  const Grid g = make_grid(8, 6, true, true, true);
  for (bool reorient : {false, true}) {
    SCOPED_TRACE(reorient ? "reorient" : "no reorient");
    const MeshCheckResult r = check_mesh(make_soup(g.points, g.faces), {.reorient = reorient});
    expect_single_error(r, "non_orientable", {"non-orientable"});
  }
}

TEST(MeshCheck, ManifoldGridsAreAccepted) {
  // The grid builder itself gives valid disk / annulus / torus meshes (so
  // the failures above come from the twist alone).
  for (auto [wrap_u, wrap_v, chi] :
       {std::tuple{false, false, 1}, std::tuple{true, false, 0}, std::tuple{true, true, 0}}) {
    const Grid g = make_grid(8, 6, wrap_u, false, wrap_v);
    const MeshCheckResult r = check_mesh(make_soup(g.points, g.faces));
    ASSERT_TRUE(r.ok()) << kinds(r.errors);
    EXPECT_TRUE(r.warnings.empty()) << kinds(r.warnings);
    const TriangleMesh& m = *r.mesh;
    EXPECT_EQ(m.n_vertices() - m.n_edges() + m.n_faces(), chi);
  }
}

TEST(MeshCheck, SeveralComponentsIsAnError) {
  const std::vector<Point> pts = concat(kTetraPoints, translated(kOctaPoints, 5));
  const std::vector<Face> faces = concat(kTetraFaces, shifted(kOctaFaces, 4));
  const MeshCheckResult r = check_mesh(make_soup(pts, faces));
  expect_single_error(r, "several_components", {"2 connected components", "--largest-component"});
  EXPECT_EQ(r.components, 2);
  EXPECT_EQ(r.input_faces, 12);
}

TEST(MeshCheck, KeepLargestComponent) {
  // Tetrahedron (4 faces), octahedron (8 faces), another tetrahedron: the
  // octahedron, in the middle of the input, is kept.
  const std::vector<Point> pts =
      concat(concat(kTetraPoints, translated(kOctaPoints, 5)), translated(kTetraPoints, 10));
  const std::vector<Face> faces =
      concat(concat(kTetraFaces, shifted(kOctaFaces, 4)), shifted(kTetraFaces, 10));
  const MeshCheckResult r = check_mesh(make_soup(pts, faces), {.keep_largest_component = true});
  ASSERT_TRUE(r.ok()) << kinds(r.errors);
  EXPECT_EQ(r.components, 3);
  EXPECT_EQ(r.input_vertices, 14);
  EXPECT_EQ(r.input_faces, 16);
  const TriangleMesh& m = *r.mesh;
  EXPECT_EQ(m.n_faces(), 8);
  EXPECT_EQ(m.n_vertices(), 6);
  EXPECT_EQ(m.n_edges(), 12);
  expect_closed_and_consistent(m);
  const MeshProblem* w = find_kind(r.warnings, "components_dropped");
  ASSERT_NE(w, nullptr) << kinds(r.warnings);
  EXPECT_TRUE(contains(w->message, "largest of 3")) << w->message;
  EXPECT_TRUE(contains(w->message, "8 of 16")) << w->message;
  // Kept vertices map back to the octahedron's input vertices.
  ASSERT_EQ(r.input_vertex_of.size(), 6u);
  for (Index v = 0; v < m.n_vertices(); ++v) {
    const Index in = r.input_vertex_of[v];
    EXPECT_GE(in, 4);
    EXPECT_LT(in, 10);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.position(v)[k], pts[in][k]);
  }
}

TEST(MeshCheck, KeepLargestComponentDropsBrokenSmallComponent) {
  // A non-manifold bowtie next to an octahedron: only the octahedron is kept.
  const std::vector<Point> pts =
      concat(translated(kOctaPoints, 5),
             std::vector<Point>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}});
  const std::vector<Face> faces = concat(kOctaFaces, std::vector<Face>{{6, 7, 8}, {6, 9, 10}});
  EXPECT_FALSE(check_mesh(make_soup(pts, faces)).ok());
  const MeshCheckResult r = check_mesh(make_soup(pts, faces), {.keep_largest_component = true});
  ASSERT_TRUE(r.ok()) << kinds(r.errors);
  EXPECT_EQ(r.mesh->n_faces(), 8);
}

TEST(MeshCheck, EmptyMesh) {
  expect_single_error(check_mesh(make_soup(kTetraPoints, {})), "empty", {"no faces"});
  expect_single_error(check_mesh(make_soup({}, {})), "empty", {"empty"});
}

TEST(MeshCheck, ZeroAreaFaceIsOnlyAWarning) {
  // Two triangles; the first has collinear corners.
  const std::vector<Point> pts = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}};
  const MeshCheckResult r = check_mesh(make_soup(pts, {{0, 1, 2}, {0, 2, 3}}));
  ASSERT_TRUE(r.ok()) << kinds(r.errors);
  ASSERT_EQ(r.warnings.size(), 1u) << kinds(r.warnings);
  EXPECT_EQ(r.warnings[0].kind, "zero_area_faces");
  EXPECT_TRUE(contains(r.warnings[0].message, "1 zero-area")) << r.warnings[0].message;
  EXPECT_TRUE(contains(r.warnings[0].message, "triangle 0")) << r.warnings[0].message;
  EXPECT_EQ(r.mesh->n_faces(), 2);
}

TEST(MeshCheck, ZeroAreaFaceWithCoincidentCorners) {
  // A triangle with two distinct vertices at the same place inside a fan.
  const std::vector<Point> pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 0}, {-1, 0, 0}};
  const MeshCheckResult r = check_mesh(make_soup(pts, {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
  ASSERT_TRUE(r.ok()) << kinds(r.errors);
  const MeshProblem* w = find_kind(r.warnings, "zero_area_faces");
  ASSERT_NE(w, nullptr) << kinds(r.warnings);
  EXPECT_TRUE(contains(w->message, "triangle 1")) << w->message;
  EXPECT_TRUE(has_kind(r.warnings, "duplicate_positions")) << kinds(r.warnings);
}

TEST(MeshCheck, DuplicatePositionsAreOnlyAWarning) {
  // A fan of four triangles whose first and last rim vertices coincide in space
  // but are distinct vertices (an open disk).
  const std::vector<Point> pts = {{0, 0, 0},  {1, 0, 0},  {0, 1, 0},
                                  {-1, 0, 0}, {0, -1, 0}, {1, 0, 0}};
  const MeshCheckResult r =
      check_mesh(make_soup(pts, {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}}));
  ASSERT_TRUE(r.ok()) << kinds(r.errors);
  ASSERT_EQ(r.warnings.size(), 1u) << kinds(r.warnings);
  EXPECT_EQ(r.warnings[0].kind, "duplicate_positions");
  EXPECT_TRUE(contains(r.warnings[0].message, "1 vertices")) << r.warnings[0].message;
  EXPECT_EQ(r.mesh->n_vertices(), 6);
}

TEST(MeshCheck, UnreferencedVerticesAreDropped) {
  // Unused vertices at input 0 and 3; the tetrahedron uses 1, 2, 4, 5.
  const std::vector<Point> pts = {{7, 7, 7}, kTetraPoints[0], kTetraPoints[1],
                                  {8, 8, 8}, kTetraPoints[2], kTetraPoints[3]};
  std::vector<Face> faces = kTetraFaces;
  const std::int64_t map[4] = {1, 2, 4, 5};
  for (Face& f : faces)
    for (auto& v : f) v = map[v];
  const MeshCheckResult r = check_mesh(make_soup(pts, faces));
  ASSERT_TRUE(r.ok()) << kinds(r.errors);
  ASSERT_EQ(r.warnings.size(), 1u) << kinds(r.warnings);
  EXPECT_EQ(r.warnings[0].kind, "unreferenced_vertices");
  EXPECT_TRUE(contains(r.warnings[0].message, "2 vertices")) << r.warnings[0].message;
  EXPECT_EQ(r.input_vertices, 6);
  const TriangleMesh& m = *r.mesh;
  EXPECT_EQ(m.n_vertices(), 4);
  EXPECT_EQ(r.input_vertex_of, (std::vector<Index>{1, 2, 4, 5}));
  for (Index v = 0; v < 4; ++v)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.position(v)[k], kTetraPoints[v][k]);
  // Same triangles as the tetrahedron, renumbered.
  for (std::size_t f = 0; f < kTetraFaces.size(); ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.triangle(static_cast<Index>(f))[k], kTetraFaces[f][k]);
  expect_closed_and_consistent(m);
}

TEST(MeshCheck, QuadsAreFanTriangulated) {
  // Unit cube, six outward quads; vertex id = x + 2y + 4z.
  std::vector<Point> pts;
  for (int i = 0; i < 8; ++i)
    pts.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  const std::vector<Face> quads = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                   {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  const MeshCheckResult r = check_mesh(make_soup(pts, quads));
  ASSERT_TRUE(r.ok()) << kinds(r.errors);
  EXPECT_TRUE(r.warnings.empty()) << kinds(r.warnings);
  EXPECT_EQ(r.input_faces, 6);
  const TriangleMesh& m = *r.mesh;
  EXPECT_EQ(m.n_faces(), 12);
  EXPECT_EQ(m.n_vertices(), 8);
  EXPECT_EQ(m.n_edges(), 18);
  expect_closed_and_consistent(m);
  EXPECT_NEAR(signed_volume(m), 1.0, 1e-12);
  // Quad (a, b, c, d) becomes (a, b, c), (a, c, d).
  EXPECT_EQ(m.triangle(0), (std::array<Index, 3>{0, 2, 3}));
  EXPECT_EQ(m.triangle(1), (std::array<Index, 3>{0, 3, 1}));
}

TEST(MeshCheck, PentagonIsFanTriangulated) {
  std::vector<Point> pts;
  for (int k = 0; k < 5; ++k) {
    const double a = 2 * std::numbers::pi * k / 5;
    pts.push_back({std::cos(a), std::sin(a), 0});
  }
  const MeshCheckResult r = check_mesh(make_soup(pts, {{0, 1, 2, 3, 4}}));
  ASSERT_TRUE(r.ok()) << kinds(r.errors);
  const TriangleMesh& m = *r.mesh;
  ASSERT_EQ(m.n_faces(), 3);
  EXPECT_EQ(m.triangle(0), (std::array<Index, 3>{0, 1, 2}));
  EXPECT_EQ(m.triangle(1), (std::array<Index, 3>{0, 2, 3}));
  EXPECT_EQ(m.triangle(2), (std::array<Index, 3>{0, 3, 4}));
  EXPECT_EQ(m.n_edges(), 7);
  for (Index v = 0; v < 5; ++v) EXPECT_TRUE(m.is_boundary_vertex(v));
}

TEST(MeshCheck, ResultMeshMatchesDirectConstruction) {
  const MeshCheckResult r = check_mesh(make_soup(kOctaPoints, kOctaFaces));
  ASSERT_TRUE(r.ok());
  std::vector<Eigen::Vector3d> pos;
  for (const Point& p : kOctaPoints) pos.emplace_back(p[0], p[1], p[2]);
  std::vector<std::array<Index, 3>> tris;
  for (const Face& f : kOctaFaces)
    tris.push_back({static_cast<Index>(f[0]), static_cast<Index>(f[1]), static_cast<Index>(f[2])});
  const TriangleMesh direct(pos, tris);
  EXPECT_EQ(r.mesh->triangles(), direct.triangles());
  EXPECT_EQ(r.mesh->positions(), direct.positions());
  for (Index h = 0; h < direct.n_halfedges(); ++h)
    EXPECT_EQ(r.mesh->opposite(h), direct.opposite(h));
}

TEST(MeshCheck, LoadMesh) {
  const std::filesystem::path dir = tailor::testing::scratch_dir("load");
  // Valid with a warning (an unused vertex).
  tailor::testing::write_text(dir / "ok.off",
                              "OFF\n5 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n9 9 9\n"
                              "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  std::vector<MeshProblem> warnings;
  const TriangleMesh m = tailor::mesh::load_mesh((dir / "ok.off").string(), {}, &warnings);
  EXPECT_EQ(m.n_vertices(), 4);
  EXPECT_EQ(m.n_faces(), 4);
  ASSERT_EQ(warnings.size(), 1u) << kinds(warnings);
  EXPECT_EQ(warnings[0].kind, "unreferenced_vertices");
  // Unusable: InvalidInput with the first problem, naming the file.
  const std::string bad = (dir / "bowtie.off").string();
  tailor::testing::write_text(bad,
                              "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n-1 0 0\n-1 -1 0\n"
                              "3 0 1 2\n3 0 3 4\n");
  try {
    tailor::mesh::load_mesh(bad);
    ADD_FAILURE() << "no InvalidInput";
  } catch (const tailor::InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(bad + ": ", 0), 0u) << msg;
    EXPECT_TRUE(contains(msg, "non-manifold vertex 0")) << msg;
  }
  // Unreadable: ReadError.
  EXPECT_THROW(tailor::mesh::load_mesh((dir / "missing.off").string()), tailor::ReadError);
}

}  // namespace
