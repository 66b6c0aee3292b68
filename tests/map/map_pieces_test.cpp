// The pieces of the cross-surface map (paper §5) where the answer is known:
// a planar convex hexagon flattened onto its own corners is the identity and
// the corner optimizer finds its shape again; points inserted on edges land
// where asked and keep the mesh manifold; the curve offset of a circle whose
// start was moved is that move, and anchored curve maps interpolate their
// anchors; pants, seams and hexagons of a real
// consistent decomposition have the structure the map relies on; and the map
// of a surface onto a moved, rescaled copy of itself is (almost) an isometry.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <omp.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "criteria/builtin.h"
#include "framework/consistent/consistent_decomposition.h"
#include "framework/core/error.h"
#include "framework/map/common_boundary.h"
#include "framework/map/cross_map.h"
#include "framework/map/curve_map.h"
#include "framework/map/edge_insertion.h"
#include "framework/map/half_patch.h"
#include "framework/map/harmonic.h"
#include "framework/map/hexagon.h"
#include "framework/map/hexagon_optimizer.h"
#include "framework/map/interior_refinement.h"
#include "framework/map/map_metrics.h"
#include "framework/map/pants_patch.h"
#include "framework/map/seams.h"
#include "framework/map/surface_normals.h"
#include "framework/mesh/mesh_check.h"
#include "framework/topology/topology.h"
#include "pd/pd_test_support.h"

namespace tailor::map {
namespace {

using Tri = std::array<Index, 3>;

double signed_area_2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, v = c - a;
  return 0.5 * (u.x() * v.y() - u.y() * v.x());
}

// ---------------------------------------------------------------------------
// A planar convex hexagonal disk in z = 0: the corners P_k, and `rings`
// rings of vertices that are scaled copies of the boundary about the corner
// centroid (ring r has 6 r vertices, r per side), each sector between the
// centre and a side a regular triangular grid; interior vertices jittered.

struct PlanarHexagon {
  HexagonPatch hex;
  Corners corners;  // the corners' own (x, y)
};

PlanarHexagon planar_hexagon(const Corners& p, int rings, double jitter, unsigned seed) {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& c : p) centre += c / 6.0;
  auto base = [](int r) { return r == 0 ? 0 : 1 + 3 * r * (r - 1); };
  auto vid = [&](int r, int k, int j) -> Index {
    if (r == 0) return 0;
    const int kk = (k + j / r) % 6, jj = j % r;
    return static_cast<Index>(base(r) + kk * r + jj);
  };
  const int n = 1 + 3 * rings * (rings + 1);
  std::vector<Eigen::Vector2d> xy(n);
  xy[0] = centre;
  double min_side = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 6; ++k) min_side = std::min(min_side, (p[(k + 1) % 6] - p[k]).norm());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int r = 1; r <= rings; ++r)
    for (int k = 0; k < 6; ++k)
      for (int j = 0; j < r; ++j) {
        const Eigen::Vector2d on_side =
            p[k] + (static_cast<double>(j) / r) * (p[(k + 1) % 6] - p[k]);
        Eigen::Vector2d x = centre + (static_cast<double>(r) / rings) * (on_side - centre);
        if (r < rings) x += jitter * (min_side / rings) * Eigen::Vector2d(u(rng), u(rng));
        xy[vid(r, k, j)] = x;
      }
  std::vector<Tri> tris;
  for (int r = 1; r <= rings; ++r)
    for (int k = 0; k < 6; ++k) {
      for (int j = 0; j < r; ++j)
        tris.push_back({vid(r - 1, k, j), vid(r, k, j), vid(r, k, j + 1)});
      for (int j = 0; j + 1 < r; ++j)
        tris.push_back({vid(r - 1, k, j), vid(r, k, j + 1), vid(r - 1, k, j + 1)});
    }
  std::vector<Eigen::Vector3d> pos(n);
  for (int v = 0; v < n; ++v) pos[v] = Eigen::Vector3d(xy[v].x(), xy[v].y(), 0);
  PlanarHexagon out;
  out.corners = p;
  HexagonPatch& hex = out.hex;
  hex.mesh = mesh::TriangleMesh(std::move(pos), std::move(tris));
  hex.to_dec.resize(n);
  std::iota(hex.to_dec.begin(), hex.to_dec.end(), 0);
  hex.pants_vertex = hex.to_dec;
  for (int k = 0; k < 6; ++k) {
    hex.corners[k] = vid(rings, k, 0);
    hex.labels[k] = k;
    for (int j = 0; j <= rings; ++j) hex.sides[k].push_back(vid(rings, k, j));
  }
  return out;
}

// An irregular convex hexagon, counter-clockwise.
Corners irregular_corners() {
  return {Eigen::Vector2d(0, 0),   Eigen::Vector2d(4, -0.6),  Eigen::Vector2d(6.5, 1.2),
          Eigen::Vector2d(5.5, 4), Eigen::Vector2d(1.2, 4.8), Eigen::Vector2d(-1.3, 2.1)};
}

std::vector<Eigen::Vector2d> xy_of(const mesh::TriangleMesh& m) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : m.positions()) out.emplace_back(p.x(), p.y());
  return out;
}

class PlanarHexagonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const Corners p = irregular_corners();
    for (int k = 0; k < 6; ++k)  // convex, counter-clockwise
      ASSERT_GT(signed_area_2d(p[k], p[(k + 1) % 6], p[(k + 2) % 6]), 0) << k;
    disk_ = planar_hexagon(p, 12, 0.2, 5);
    size_ = 0;
    for (int k = 0; k < 6; ++k) size_ = std::max(size_, p[k].norm());
    // The construction itself: a valid disk, every triangle counter-clockwise.
    const mesh::TriangleMesh& m = disk_.hex.mesh;
    ASSERT_EQ(m.n_vertices(), 1 + 3 * 12 * 13);
    ASSERT_EQ(m.n_faces(), 6 * 12 * 12);
    EXPECT_EQ(count_flips(m, xy_of(m)), 0);
    const topology::Topology t = topology::compute_topology(m);
    EXPECT_EQ(t.euler_characteristic, 1);
    ASSERT_EQ(t.boundary_loops.size(), 1u);
    EXPECT_EQ(t.boundary_loops[0].size(), 6u * 12u);
  }
  PlanarHexagon disk_;
  double size_ = 1;
};

TEST_F(PlanarHexagonTest, CotangentAndMeanValueFlatteningsOntoTheOwnCornersAreTheIdentity) {
  const mesh::TriangleMesh& m = disk_.hex.mesh;
  for (HarmonicWeights w : {HarmonicWeights::Cotangent, HarmonicWeights::MeanValue}) {
    SCOPED_TRACE(to_string(w));
    const HexagonBasis basis = harmonic_basis(disk_.hex, w);
    EXPECT_EQ(basis.weights, w);
    ASSERT_EQ(basis.W.rows(), m.n_vertices());
    ASSERT_EQ(basis.W.cols(), 12) << "six corners and six side control points";
    // A partition of unity; corners are unit rows.
    for (Index v = 0; v < m.n_vertices(); ++v) EXPECT_NEAR(basis.W.row(v).sum(), 1.0, 1e-12) << v;
    for (int k = 0; k < 6; ++k)
      for (int j = 0; j < 12; ++j)
        EXPECT_NEAR(basis.W(disk_.hex.corners[k], j), k == j ? 1.0 : 0.0, 1e-15);
    // The straight-sides basis over the corners gives the same flattening.
    const Eigen::MatrixXd straight = straight_basis(basis);
    ASSERT_EQ(straight.cols(), 6);
    for (Index v = 0; v < m.n_vertices(); ++v) EXPECT_NEAR(straight.row(v).sum(), 1.0, 1e-12);
    const std::vector<Eigen::Vector2d> via_shape = flatten(basis, straight_shape(disk_.corners));
    // Both weights reproduce linear functions in the plane, and the boundary
    // goes onto straight sides by arc length: every vertex stays put.
    const std::vector<Eigen::Vector2d> uv = flatten(basis, disk_.corners);
    ASSERT_EQ(uv.size(), static_cast<std::size_t>(m.n_vertices()));
    ASSERT_EQ(via_shape.size(), uv.size());
    for (Index v = 0; v < m.n_vertices(); ++v)
      EXPECT_LT((via_shape[v] - uv[v]).norm(), 1e-12 * size_);
    double worst = 0;
    for (Index v = 0; v < m.n_vertices(); ++v)
      worst =
          std::max(worst, (uv[v] - Eigen::Vector2d(m.position(v).x(), m.position(v).y())).norm());
    EXPECT_LT(worst, 1e-9 * size_);
    EXPECT_EQ(count_flips(m, uv), 0);
    EXPECT_LT(angle_distortion(m, uv), 1e-18);
  }
  // The distortion of the surface's own positions is exactly zero, of a
  // mirror image too (angles are unsigned), of a stretched copy not.
  std::vector<Eigen::Vector2d> own = xy_of(m), mirrored = own, stretched = own;
  EXPECT_EQ(angle_distortion(m, own), 0.0);
  for (auto& x : mirrored) x.x() = -x.x();
  EXPECT_NEAR(angle_distortion(m, mirrored), 0.0, 1e-24);
  EXPECT_EQ(count_flips(m, mirrored), m.n_faces());
  for (auto& x : stretched) x.x() *= 2;
  EXPECT_GT(angle_distortion(m, stretched), 1e-3);
  EXPECT_EQ(count_flips(m, stretched), 0);
}

TEST_F(PlanarHexagonTest, MeanValueWeightsAreFoldFreeOnTheRegularHexagon) {
  const mesh::TriangleMesh& m = disk_.hex.mesh;
  const Corners regular = regular_corners();
  EXPECT_TRUE(is_simple_ccw(regular));
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(regular[k].norm(), 1.0, 1e-15);
    EXPECT_NEAR((regular[(k + 1) % 6] - regular[k]).norm(), 1.0, 1e-12);
  }
  EXPECT_NEAR(regular[0].x(), 1.0, 1e-15);
  const HexagonBasis mv = harmonic_basis(disk_.hex, HarmonicWeights::MeanValue);
  const std::vector<Eigen::Vector2d> uv = flatten(mv, regular);
  EXPECT_EQ(count_flips(m, uv), 0);
  // Corners on the corners, side vertices on their straight sides.
  for (int k = 0; k < 6; ++k) {
    EXPECT_LT((uv[disk_.hex.corners[k]] - regular[k]).norm(), 1e-12);
    for (Index v : disk_.hex.sides[k])
      EXPECT_NEAR(signed_area_2d(regular[k], regular[(k + 1) % 6], uv[v]), 0.0, 1e-12);
  }
  // Not the identity up to similarity: the irregular shape is distorted.
  EXPECT_GT(angle_distortion(m, uv), 1e-3);
}

TEST_F(PlanarHexagonTest, CornerOptimizerRecoversTheHexagonsShape) {
  const mesh::TriangleMesh& m = disk_.hex.mesh;
  const HexagonBasis basis = harmonic_basis(disk_.hex, HarmonicWeights::Cotangent);
  const std::array<double, 6> lengths = disk_.hex.side_lengths();
  for (int k = 0; k < 6; ++k)
    EXPECT_NEAR(lengths[k], (disk_.corners[(k + 1) % 6] - disk_.corners[k]).norm(), 1e-12);
  const Corners start = arc_length_corners(lengths, lengths);
  ASSERT_TRUE(is_simple_ccw(start));
  ASSERT_EQ(count_flips(m, flatten(basis, start)), 0) << "the optimizer needs a fold-free start";
  const double eps_start = angle_distortion(m, flatten(basis, start));
  EXPECT_GT(eps_start, 1e-4) << "the test needs a start that is not already the answer";

  // With straight sides (corners only) and with curved sides (the control
  // points free too) the optimum is the same: a similar copy of the hexagon,
  // straight, where the flattening is conformal.
  for (bool curved : {false, true}) {
    SCOPED_TRACE(curved ? "curved sides" : "straight sides");
    CornerOptimizerOptions options;
    options.max_iterations = 200;
    options.function_tolerance = 1e-14;
    options.max_triangles = 0;  // every triangle
    options.curved_sides = curved;
    const HexagonShape start_shape = straight_shape(start);
    const CornerOptimization opt =
        optimize_corners(disk_.hex, basis, disk_.hex, basis, start_shape, options);
    EXPECT_GT(opt.iterations, 0);
    EXPECT_LT(opt.final_cost, opt.initial_cost);
    EXPECT_FALSE(opt.termination.empty());
    const Corners& c = opt.shape.corners;
    // Corners 0 and 1 stay where they started.
    EXPECT_EQ(c[0], start[0]);
    EXPECT_EQ(c[1], start[1]);
    ASSERT_TRUE(is_simple_ccw(c));
    ASSERT_TRUE(is_simple_ccw(opt.shape));
    const std::vector<Eigen::Vector2d> uv = flatten(basis, opt.shape);
    EXPECT_EQ(count_flips(m, uv), 0);
    const double eps = angle_distortion(m, uv);
    EXPECT_LT(eps, 1e-6);
    EXPECT_LT(eps, eps_start);
    // The corners are the original hexagon under the similarity fixed by
    // corners 0 and 1 (complex z -> a z + b), the sides straight.
    auto complex_of = [](const Eigen::Vector2d& x) { return std::complex<double>(x.x(), x.y()); };
    const std::complex<double> a = (complex_of(c[1]) - complex_of(c[0])) /
                                   (complex_of(disk_.corners[1]) - complex_of(disk_.corners[0]));
    const std::complex<double> b = complex_of(c[0]) - a * complex_of(disk_.corners[0]);
    for (int k = 2; k < 6; ++k)
      EXPECT_LT(std::abs(a * complex_of(disk_.corners[k]) + b - complex_of(c[k])),
                1e-3 * std::abs(a) * size_)
          << "corner " << k;
    for (int k = 0; k < 6; ++k)
      EXPECT_LT((opt.shape.controls[k] - 0.5 * (c[k] + c[(k + 1) % 6])).norm(),
                1e-3 * std::abs(a) * size_)
          << "control " << k;
  }
}

TEST(CommonBoundary, SharedSidePointsGiveBothFlatteningsOneDomainOnCurvedSides) {
  // Two triangulations of one hexagon, 8 and 11 points per side: their side
  // points differ, so on curved sides their boundary polygons differ.
  const Corners p = irregular_corners();
  PlanarHexagon a = planar_hexagon(p, 8, 0.2, 1), b = planar_hexagon(p, 11, 0.2, 2);
  HexagonShape curved = straight_shape(p);
  for (int k = 0; k < 6; ++k) {  // every side bowed outwards by 10 % of its length
    const Eigen::Vector2d d = p[(k + 1) % 6] - p[k];
    curved.controls[k] += 0.1 * Eigen::Vector2d(d.y(), -d.x());
  }
  ASSERT_TRUE(is_simple_ccw(curved));
  auto certificates = [&](const HexagonPatch& ha, const HexagonPatch& hb) {
    const auto uv_a = flatten(harmonic_basis(ha, HarmonicWeights::MeanValue), curved);
    const auto uv_b = flatten(harmonic_basis(hb, HarmonicWeights::MeanValue), curved);
    EXPECT_EQ(count_flips(ha.mesh, uv_a), 0);
    EXPECT_EQ(count_flips(hb.mesh, uv_b), 0);
    return domain_overlap(certify_embedding(ha.mesh, uv_a, boundary_loop(ha)),
                          certify_embedding(hb.mesh, uv_b, boundary_loop(hb)));
  };
  const double before = certificates(a.hex, b.hex);
  EXPECT_GT(before, 1e-4);  // the chord gap
  const Index na = a.hex.mesh.n_vertices(), nb = b.hex.mesh.n_vertices();
  // 6 sides: b's 10 inner points into a, a's 7 into b (j / 8 = j' / 11 only at the ends).
  EXPECT_EQ(share_boundary_points(a.hex, b.hex), 6 * (10 + 7));
  EXPECT_EQ(a.hex.mesh.n_vertices(), na + 60);
  EXPECT_EQ(b.hex.mesh.n_vertices(), nb + 42);
  const auto fa = side_fractions(a.hex), fb = side_fractions(b.hex);
  for (int k = 0; k < 6; ++k) {
    ASSERT_EQ(fa[k].size(), fb[k].size()) << k;
    ASSERT_EQ(fa[k].size(), 19u);  // 8 + 11 segments share their ends: 17 inner + 2
    for (std::size_t i = 0; i < fa[k].size(); ++i) EXPECT_NEAR(fa[k][i], fb[k][i], 1e-12);
  }
  for (const HexagonPatch* h : {&a.hex, &b.hex}) {
    const topology::Topology t = topology::compute_topology(h->mesh);
    EXPECT_EQ(t.euler_characteristic, 1);
    EXPECT_EQ(t.boundary_loops.size(), 1u);
    EXPECT_EQ(h->to_dec.size(), static_cast<std::size_t>(h->mesh.n_vertices()));
    EXPECT_EQ(h->to_dec.back(), mesh::kInvalid);  // inserted vertices are unmapped
  }
  // One polygon: the two embeddings cover one domain.
  EXPECT_LT(certificates(a.hex, b.hex), 1e-12);
}

TEST(HexagonLayouts, ArcLengthCornersFollowTheSideFractionsAndNamesParse) {
  const std::array<double, 6> la = {1, 2, 3, 1, 2, 3}, lb = {2, 2, 2, 2, 2, 2};
  const Corners c = arc_length_corners(la, lb);
  double total = 0;
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(c[k].norm(), 1.0, 1e-14);
    const double fraction = 0.5 * (la[k] / 12.0 + lb[k] / 12.0);
    double turn = std::arg(std::complex<double>(c[(k + 1) % 6].x(), c[(k + 1) % 6].y()) /
                           std::complex<double>(c[k].x(), c[k].y()));
    if (turn < 0) turn += 2 * std::numbers::pi;
    EXPECT_NEAR(turn, 2 * std::numbers::pi * fraction, 1e-12) << k;
    total += turn;
  }
  EXPECT_NEAR(total, 2 * std::numbers::pi, 1e-12);
  EXPECT_TRUE(is_simple_ccw(c));
  Corners cw = regular_corners();
  std::reverse(cw.begin(), cw.end());
  EXPECT_FALSE(is_simple_ccw(cw));
  Corners crossed = regular_corners();
  std::swap(crossed[1], crossed[2]);
  EXPECT_FALSE(is_simple_ccw(crossed));
  for (HexagonLayout l : kAllHexagonLayouts) EXPECT_EQ(parse_hexagon_layout(to_string(l)), l);
  EXPECT_EQ(to_string(HexagonLayout::ArcLength), "arc-length");
  EXPECT_THROW(parse_hexagon_layout("bogus"), InvalidInput);
}

// ---------------------------------------------------------------------------
// Edge insertion on a 3 x 3 grid of vertices (8 triangles, counter-clockwise
// in the plane): vertex (i, j) is 3 j + i; vertex 4 is the only interior one.

struct Grid {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Tri> triangles;
};

Grid small_grid() {
  Grid g;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) g.positions.emplace_back(i, j + 0.1 * i * i, 0);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const Index a = 3 * j + i, b = a + 1, c = a + 4, d = a + 3;
      g.triangles.push_back({a, b, c});
      g.triangles.push_back({a, c, d});
    }
  return g;
}

mesh::MeshCheckResult checked(const std::vector<Eigen::Vector3d>& positions,
                              const std::vector<Tri>& triangles) {
  mesh::PolygonSoup soup;
  for (const auto& p : positions) soup.points.push_back({p.x(), p.y(), p.z()});
  for (const auto& t : triangles) {
    const std::int64_t f[3] = {t[0], t[1], t[2]};
    soup.add_face(f, 3);
  }
  return mesh::check_mesh(soup);
}

double area_z(const std::vector<Eigen::Vector3d>& p, const Tri& t) {
  return 0.5 * (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).z();
}

TEST(EdgeInsertion, PointsOnAnInteriorAndABoundaryEdgeKeepTheMeshManifold) {
  Grid g = small_grid();
  const Grid before = g;
  const std::vector<EdgePoint> requests = {
      {1, 4, 0.75},          // interior edge {1, 4}: three points, out of order ...
      {1, 4, 0.25},          //
      {4, 1, 0.5},           // ... one requested from the other end
      {1, 4, 0.5},           // the same point again: shares the vertex
      {0, 1, 0.4},           // boundary edge {0, 1}
      {2, 5, 1e-12},         // snaps to vertex 2
      {5, 8, 1.0 - 1e-12}};  // snaps to vertex 8
  const EdgeInsertion ins = insert_edge_points(g.positions, g.triangles, requests);
  ASSERT_EQ(ins.vertex.size(), requests.size());
  // Three distinct points on the interior edge (2 faces each), one on the
  // boundary edge (1 face): the faces grow by 1 per point per adjacent face.
  EXPECT_EQ(g.positions.size(), before.positions.size() + 4);
  EXPECT_EQ(g.triangles.size(), before.triangles.size() + 3 * 2 + 1);
  EXPECT_EQ(ins.vertex[5], 2);
  EXPECT_EQ(ins.vertex[6], 8);
  EXPECT_EQ(ins.vertex[2], ins.vertex[3]);
  std::set<Index> fresh;
  for (int r = 0; r < 5; ++r) {
    EXPECT_GE(ins.vertex[r], 9) << r;
    fresh.insert(ins.vertex[r]);
  }
  EXPECT_EQ(fresh.size(), 4u);
  // Every vertex is where it was asked for.
  for (std::size_t r = 0; r < requests.size(); ++r) {
    const EdgePoint& q = requests[r];
    const Eigen::Vector3d want =
        (1 - q.lambda) * before.positions[q.a] + q.lambda * before.positions[q.b];
    EXPECT_LT((g.positions[ins.vertex[r]] - want).norm(), 1e-11) << r;
  }
  for (Index v = 0; v < 9; ++v) EXPECT_EQ(g.positions[v], before.positions[v]);
  // Still a valid manifold disk of the same area, every face counter-clockwise.
  const mesh::MeshCheckResult check = checked(g.positions, g.triangles);
  ASSERT_TRUE(check.ok()) << check.first_error();
  EXPECT_TRUE(check.warnings.empty()) << check.warnings.front().message;
  const topology::Topology t = topology::compute_topology(*check.mesh);
  EXPECT_EQ(t.euler_characteristic, 1);
  ASSERT_EQ(t.boundary_loops.size(), 1u);
  EXPECT_EQ(t.boundary_loops[0].size(), 9u);  // the 8 grid boundary vertices and one new
  ASSERT_EQ(ins.parent_face.size(), g.triangles.size());
  std::vector<double> child_area(before.triangles.size(), 0);
  for (std::size_t f = 0; f < g.triangles.size(); ++f) {
    const double a = area_z(g.positions, g.triangles[f]);
    EXPECT_GT(a, 0) << "face " << f;
    ASSERT_GE(ins.parent_face[f], 0);
    ASSERT_LT(ins.parent_face[f], static_cast<Index>(before.triangles.size()));
    child_area[ins.parent_face[f]] += a;
  }
  for (std::size_t f = 0; f < before.triangles.size(); ++f)
    EXPECT_NEAR(child_area[f], area_z(before.positions, before.triangles[f]), 1e-12) << f;
  // The new vertices along each edge, in order.
  const Index m25 = ins.vertex[1], m50 = ins.vertex[2], m75 = ins.vertex[0], mb = ins.vertex[4];
  EXPECT_EQ(ins.inserted_between(1, 4), (std::vector<Index>{m25, m50, m75}));
  EXPECT_EQ(ins.inserted_between(4, 1), (std::vector<Index>{m75, m50, m25}));
  EXPECT_EQ(ins.inserted_between(1, 0), (std::vector<Index>{mb}));
  EXPECT_TRUE(ins.inserted_between(2, 5).empty());
  EXPECT_TRUE(ins.inserted_between(0, 8).empty());
  // Curves through the split edges get the new vertices spliced in, in order.
  EXPECT_EQ(splice_curve({1, 4, 3, 0}, ins), (std::vector<Index>{1, m25, m50, m75, 4, 3, 0, mb}));
  EXPECT_EQ(splice_curve({0, 3, 4, 1}, ins), (std::vector<Index>{0, 3, 4, m75, m50, m25, 1, mb}));
  EXPECT_EQ(splice_curve({0, 1, 2, 5, 8, 7, 6, 3}, ins),
            (std::vector<Index>{0, mb, 1, 2, 5, 8, 7, 6, 3}));
  EXPECT_EQ(splice_curve({4, 5, 8, 7}, ins), (std::vector<Index>{4, 5, 8, 7}));
}

TEST(EdgeInsertion, RejectsAPointOffTheEdgesAndIgnoresSnappedOnes) {
  Grid g = small_grid();
  EXPECT_THROW(insert_edge_points(g.positions, g.triangles, {{0, 8, 0.5}}), AlgorithmError);
  Grid h = small_grid();
  const EdgeInsertion none = insert_edge_points(h.positions, h.triangles, {{3, 4, 0}, {3, 4, 1}});
  EXPECT_EQ(none.vertex, (std::vector<Index>{3, 4}));
  EXPECT_EQ(h.positions.size(), 9u);
  EXPECT_EQ(h.triangles.size(), 8u);
  EXPECT_EQ(splice_curve({3, 4, 5, 8, 7, 6}, none), (std::vector<Index>{3, 4, 5, 8, 7, 6}));
}

// ---------------------------------------------------------------------------
// Curve maps.

std::vector<Eigen::Vector3d> uneven_circle(int n, double radius) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) {
    // Uneven spacing: arc length and vertex count disagree.
    const double s = static_cast<double>(i) / n;
    const double angle = 2 * std::numbers::pi * (s + 0.06 * std::sin(2 * std::numbers::pi * s));
    p.emplace_back(radius * std::cos(angle), radius * std::sin(angle), 0.3);
  }
  return p;
}

double circular_distance(double s, double t) {
  const double d = wrap01(s - t);
  return std::min(d, 1 - d);
}

TEST(CurveMap, ArcLengthParameterization) {
  EXPECT_DOUBLE_EQ(wrap01(-0.25), 0.75);
  EXPECT_DOUBLE_EQ(wrap01(3.5), 0.5);
  EXPECT_EQ(wrap01(1.0), 0.0);
  EXPECT_EQ(wrap01(0.0), 0.0);
  const std::vector<Eigen::Vector3d> pts = uneven_circle(120, 2.0);
  const CurveParameterization c(pts);
  EXPECT_EQ(c.size(), 120);
  double length = 0;
  for (int i = 0; i < 120; ++i) length += (pts[(i + 1) % 120] - pts[i]).norm();
  EXPECT_NEAR(c.length(), length, 1e-12);
  EXPECT_NEAR(c.length(), 4 * std::numbers::pi, 0.01);
  EXPECT_EQ(c.param(0), 0.0);
  for (int i = 1; i < 120; ++i) EXPECT_GT(c.param(i), c.param(i - 1));
  EXPECT_NEAR(c.param(1), (pts[1] - pts[0]).norm() / length, 1e-14);
  for (int i = 0; i < 120; ++i) {
    EXPECT_LT((c.point(c.param(i)) - pts[i]).norm(), 1e-12) << i;
    EXPECT_LT((c.point(c.param(i) + 3) - pts[i]).norm(), 1e-12) << "taken mod 1";
    const double mid = i + 1 < 120 ? 0.5 * (c.param(i) + c.param(i + 1)) : 0.5 * (c.param(i) + 1);
    const auto [seg, lambda] = c.locate(mid);
    EXPECT_EQ(seg, i);
    EXPECT_NEAR(lambda, 0.5, 1e-9);
    EXPECT_LT((c.point(mid) - 0.5 * (pts[i] + pts[(i + 1) % 120])).norm(), 1e-9);
  }
}

TEST(CurveMap, BestOffsetFindsAMovedStart) {
  const int n = 150;
  const std::vector<Eigen::Vector3d> pts = uneven_circle(n, 1.5);
  const CurveParameterization a(pts);
  consistent::Similarity s;  // B lives in another frame: B = s(A)
  s.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  s.scale = 2.5;
  s.translation = Eigen::Vector3d(1, -2, 4);
  const consistent::Similarity back = s.inverse();
  for (int samples : {128, 512}) {
    for (int k : {0, 1, 37, 101, 149}) {
      SCOPED_TRACE(::testing::Message() << "start moved by " << k << ", " << samples << " samples");
      std::vector<Eigen::Vector3d> moved(n);
      for (int i = 0; i < n; ++i) moved[i] = s.apply(pts[(i + k) % n]);
      const CurveParameterization b(moved);
      EXPECT_NEAR(b.length(), s.scale * a.length(), 1e-9);
      // B's vertex i is A's vertex i + k: B at t is A at t + a.param(k), so
      // A at t is B at t - a.param(k).
      const double offset = best_curve_offset(
          a, b, [&](const Eigen::Vector3d& x) { return back.apply(x); }, samples);
      EXPECT_GE(offset, 0.0);
      EXPECT_LT(offset, 1.0);
      EXPECT_LT(circular_distance(offset, -a.param(k)), 1.0 / samples) << offset;
      // B's point at A's parameter plus the offset is A's point.
      for (int i = 0; i < n; i += 10)
        EXPECT_LT((back.apply(b.point(a.param(i) + offset)) - pts[i]).norm(), a.length() / samples)
            << i;
    }
  }
}

TEST(CurveMap, CorrespondenceThroughAnchors) {
  const CurveCorrespondence rot = CurveCorrespondence::rotation(0.25);
  EXPECT_NEAR(rot.a_to_b(0.9), 0.15, 1e-15);
  EXPECT_NEAR(rot.b_to_a(0.15), 0.9, 1e-15);
  EXPECT_NEAR(CurveCorrespondence().a_to_b(0.3), 0.3, 1e-15);
  const std::vector<std::pair<double, double>> anchors = {{0.5, 0.6}, {0.1, 0.3}, {0.8, 0.95}};
  ASSERT_TRUE(CurveCorrespondence::in_same_order(anchors));
  const CurveCorrespondence c(anchors);
  EXPECT_EQ(c.anchors().front().first, 0.1) << "sorted by t_A";
  for (const auto& [ta, tb] : anchors) {
    EXPECT_NEAR(c.a_to_b(ta), tb, 1e-14);
    EXPECT_NEAR(c.b_to_a(tb), ta, 1e-14);
  }
  EXPECT_NEAR(c.a_to_b(0.3), 0.45, 1e-14);  // halfway from (0.1, 0.3) to (0.5, 0.6)
  // Across the wrap: from (0.8, 0.95) to (1.1, 1.3), a third of the way.
  EXPECT_NEAR(c.a_to_b(0.9), wrap01(0.95 + 0.35 / 3), 1e-14);
  for (int i = 0; i < 50; ++i) {
    const double t = i / 50.0;
    EXPECT_LT(circular_distance(c.b_to_a(c.a_to_b(t)), t), 1e-12) << t;
  }
  // Anchors that cross (winding twice) or repeat a parameter are not in order.
  EXPECT_FALSE(CurveCorrespondence::in_same_order({{0.1, 0.1}, {0.4, 0.7}, {0.7, 0.4}}));
  EXPECT_FALSE(CurveCorrespondence::in_same_order({{0.1, 0.2}, {0.4, 0.2}}));
  EXPECT_FALSE(CurveCorrespondence::in_same_order({}));
}

// ---------------------------------------------------------------------------
// A real consistent decomposition: a generated genus-2 surface, bent so that
// it has no symmetry, and a rigidly moved, uniformly rescaled copy of it.

mesh::TriangleMesh bent_surface(int genus, std::int64_t vertices) {
  const mesh::TriangleMesh m = testing::generated_surface(genus, vertices);
  std::vector<Eigen::Vector3d> p = m.positions();
  for (Eigen::Vector3d& x : p)  // a diffeomorphism of space (triangular), so no self-intersections
    x = Eigen::Vector3d(x.x(), 1.2 * x.y() + 0.05 * x.x() * x.x(),
                        x.z() + 0.07 * x.x() * x.y() + 0.02 * x.y() * x.y());
  return mesh::TriangleMesh(std::move(p), m.triangles());
}

consistent::Similarity copy_motion() {
  consistent::Similarity s;
  s.rotation =
      Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, -1, 0.6).normalized()).toRotationMatrix();
  s.scale = 1.7;
  s.translation = Eigen::Vector3d(2.0, -1.0, 0.5);
  return s;
}

class GenusTwoPair : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    a_ = new mesh::TriangleMesh(bent_surface(2, 6000));
    std::vector<Eigen::Vector3d> p = a_->positions();
    for (auto& x : p) x = copy_motion().apply(x);
    b_ = new mesh::TriangleMesh(std::move(p), a_->triangles());
    criteria::LengthCriterion length;
    result_ = new consistent::ConsistentResult(
        consistent::consistent_initial_decomposition({a_, b_}, length));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete b_;
    delete a_;
    result_ = nullptr, a_ = b_ = nullptr;
  }
  static mesh::TriangleMesh* a_;
  static mesh::TriangleMesh* b_;
  static consistent::ConsistentResult* result_;
};
mesh::TriangleMesh* GenusTwoPair::a_ = nullptr;
mesh::TriangleMesh* GenusTwoPair::b_ = nullptr;
consistent::ConsistentResult* GenusTwoPair::result_ = nullptr;

mesh::TriangleMesh mesh_of(const pd::Decomposition& d) {
  return mesh::TriangleMesh(d.positions.to_vector(), d.triangles.to_vector());
}

double loop_arc(const mesh::TriangleMesh& m, const std::vector<Index>& loop, std::size_t from,
                std::size_t to) {
  double s = 0;
  for (std::size_t i = from; i != to; i = (i + 1) % loop.size())
    s += m.edge_length(loop[i], loop[(i + 1) % loop.size()]);
  return s;
}

// Three seams joining slots s and s + 1, vertex-disjoint, along edges,
// touching the boundaries only at their ends.
void expect_valid_seams(const PantsPatch& p, const Seams& seams) {
  std::vector<int> owner(p.mesh.n_vertices(), -1);
  for (int s = 0; s < 3; ++s) {
    const std::vector<Index>& seam = seams[s];
    ASSERT_GE(seam.size(), 2u);
    const std::vector<Index>& from = p.curve_vertices[s];
    const std::vector<Index>& to = p.curve_vertices[(s + 1) % 3];
    EXPECT_NE(std::find(from.begin(), from.end(), seam.front()), from.end());
    EXPECT_NE(std::find(to.begin(), to.end(), seam.back()), to.end());
    for (std::size_t i = 0; i < seam.size(); ++i) {
      EXPECT_EQ(owner[seam[i]], -1) << "the seams are vertex-disjoint";
      owner[seam[i]] = s;
      if (i > 0 && i + 1 < seam.size()) {
        EXPECT_FALSE(p.mesh.is_boundary_vertex(seam[i])) << "touches a boundary inside";
      }
      if (i > 0) {
        EXPECT_NE(p.mesh.find_edge(seam[i - 1], seam[i]), mesh::kInvalid);
      }
    }
  }
}

TEST_F(GenusTwoPair, PantsSeamsAndHexagonsHaveTheStructureTheMapNeeds) {
  ASSERT_EQ(result_->decompositions.size(), 2u);
  for (int surface = 0; surface < 2; ++surface) {
    SCOPED_TRACE("surface " + std::to_string(surface));
    const pd::Decomposition& dec = result_->decompositions[surface];
    ASSERT_EQ(dec.genus, 2);
    const mesh::TriangleMesh m = mesh_of(dec);
    const CurveSet curves = decomposition_curves(dec, m);
    ASSERT_EQ(curves.n_cycles, 3);
    ASSERT_EQ(curves.curves.size(), 3u);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(curves.curves[k], dec.cycles[k]);
    std::vector<PantsPatch> pants = extract_pants(dec, m, curves);
    ASSERT_EQ(pants.size(), 2u);
    int faces = 0;
    std::vector<int> sides_seen(3, 0);
    for (PantsPatch& p : pants) {
      SCOPED_TRACE("pants " + std::to_string(p.pants));
      faces += p.mesh.n_faces();
      ASSERT_EQ(p.to_dec.size(), static_cast<std::size_t>(p.mesh.n_vertices()));
      for (Index v = 0; v < p.mesh.n_vertices(); ++v)
        EXPECT_EQ(p.mesh.position(v), m.position(p.to_dec[v]));
      const topology::Topology t = topology::compute_topology(p.mesh);
      EXPECT_EQ(t.euler_characteristic, -1);
      ASSERT_EQ(t.boundary_loops.size(), 3u) << "every pants has 3 boundaries";
      for (int s = 0; s < 3; ++s) {
        const pd::BoundaryRef& slot = dec.pants[p.pants].slots[s];
        ASSERT_TRUE(slot.is_cycle());
        EXPECT_EQ(p.curve[s], slot.cycle);
        EXPECT_EQ(p.reversed[s], slot.side < 0);
        sides_seen[slot.cycle] += slot.side;
        const std::vector<Index>& curve = curves.curves[p.curve[s]];
        ASSERT_EQ(p.curve_vertices[s].size(), curve.size());
        for (std::size_t i = 0; i < curve.size(); ++i) {
          const Index v = p.curve_vertices[s][i];
          EXPECT_EQ(p.to_dec[v], curve[i]) << "curve vertices follow the curve";
          EXPECT_TRUE(p.mesh.is_boundary_vertex(v));
          // Consecutive curve vertices are boundary edges of the pants, run
          // with the pants on the left unless the slot is reversed.
          const Index w = p.curve_vertices[s][(i + 1) % curve.size()];
          const Index h = p.reversed[s] ? p.mesh.find_halfedge(w, v) : p.mesh.find_halfedge(v, w);
          ASSERT_NE(h, mesh::kInvalid);
          EXPECT_TRUE(p.mesh.is_boundary_halfedge(h));
        }
      }
    }
    EXPECT_EQ(faces, m.n_faces());
    EXPECT_EQ(sides_seen, (std::vector<int>{0, 0, 0})) << "every cycle once on either side";

    for (PantsPatch& p : pants) {
      SCOPED_TRACE("pants " + std::to_string(p.pants));
      split_boundary_chords(p);
      EXPECT_EQ(p.to_dec.size(), static_cast<std::size_t>(p.mesh.n_vertices()));
      int chords = 0;
      for (Index h = 0; h < p.mesh.n_halfedges(); ++h)
        chords += !p.mesh.is_boundary_halfedge(h) && p.mesh.is_boundary_vertex(p.mesh.tail(h)) &&
                  p.mesh.is_boundary_vertex(p.mesh.head(h));
      EXPECT_EQ(chords, 0) << "no interior edge between boundary vertices is left";
      const Seams seams = free_seams(p);
      expect_valid_seams(p, seams);
      // The paper's seams (shortest in the pants' disk flattening): the
      // longest boundary on the unit circle, everything else inside it.
      {
        SCOPED_TRACE("disk seams");
        const std::vector<Eigen::Vector2d> uv = disk_flattening(p);
        auto length = [&](const std::vector<Index>& loop) {
          return loop_arc(p.mesh, loop, 0, loop.size() - 1) +
                 p.mesh.edge_length(loop.back(), loop.front());
        };
        int outer = 0;
        for (int slot = 1; slot < 3; ++slot)
          if (length(p.curve_vertices[slot]) > length(p.curve_vertices[outer])) outer = slot;
        std::vector<char> on_outer(p.mesh.n_vertices(), 0);
        for (Index v : p.curve_vertices[outer]) on_outer[v] = 1;
        for (Index v = 0; v < p.mesh.n_vertices(); ++v) {
          ASSERT_TRUE(uv[v].allFinite());
          if (on_outer[v])
            EXPECT_NEAR(uv[v].norm(), 1.0, 1e-12);
          else
            EXPECT_LT(uv[v].norm(), 1.0);
        }
        expect_valid_seams(p, free_seams(p, SeamMetric::Disk));
      }
      // Balanced: on every boundary the two seam ends split it in halves
      // (up to an edge or two).
      for (int slot = 0; slot < 3; ++slot) {
        const std::vector<Index>& loop = p.curve_vertices[slot];
        const Index x = seams[slot].front(), y = seams[(slot + 2) % 3].back();
        const auto i = std::find(loop.begin(), loop.end(), x) - loop.begin();
        const auto j = std::find(loop.begin(), loop.end(), y) - loop.begin();
        const double one = loop_arc(p.mesh, loop, i, j), other = loop_arc(p.mesh, loop, j, i);
        double longest = 0;
        for (std::size_t q = 0; q < loop.size(); ++q)
          longest = std::max(longest, p.mesh.edge_length(loop[q], loop[(q + 1) % loop.size()]));
        EXPECT_LE(std::abs(one - other), 2 * longest + 1e-12) << "slot " << slot;
      }

      const std::array<HexagonPatch, 2> hexes = slice_pants(p, seams);
      std::set<std::array<int, 6>> labels;
      int hex_faces = 0;
      for (const HexagonPatch& h : hexes) {
        labels.insert(h.labels);
        hex_faces += h.mesh.n_faces();
        const topology::Topology t = topology::compute_topology(h.mesh);
        EXPECT_EQ(t.euler_characteristic, 1) << "a disk";
        ASSERT_EQ(t.boundary_loops.size(), 1u);
        std::size_t boundary = 0;
        for (int k = 0; k < 6; ++k) {
          const std::vector<Index>& side = h.sides[k];
          ASSERT_GE(side.size(), 2u);
          EXPECT_EQ(side.front(), h.corners[k]);
          EXPECT_EQ(side.back(), h.corners[(k + 1) % 6]);
          boundary += side.size() - 1;
          // Sides alternate: seam s joins labels 2s and 2s+1 ...
          const int la = h.labels[k], lb = h.labels[(k + 1) % 6];
          std::vector<Index> in_pants;
          for (Index v : side) in_pants.push_back(h.pants_vertex[v]);
          if (la / 2 == lb / 2) {
            std::vector<Index> seam = seams[la / 2];
            if (la % 2 == 1) std::reverse(seam.begin(), seam.end());
            EXPECT_EQ(in_pants, seam) << "side " << k << " is seam " << la / 2;
          } else {  // ... the others are boundary arcs of one slot
            const int slot = la % 2 == 1 ? (la / 2 + 1) % 3 : la / 2;
            const std::vector<Index>& loop = p.curve_vertices[slot];
            for (Index v : in_pants)
              EXPECT_NE(std::find(loop.begin(), loop.end(), v), loop.end()) << "side " << k;
          }
          EXPECT_EQ(h.pants_vertex[h.corners[k]],
                    la % 2 == 0 ? seams[la / 2].front() : seams[la / 2].back());
        }
        EXPECT_EQ(boundary, t.boundary_loops[0].size());
        for (Index v = 0; v < h.mesh.n_vertices(); ++v)
          EXPECT_EQ(h.to_dec[v], p.to_dec[h.pants_vertex[v]]);
        // Mean value weights give a fold-free flattening of the real patch.
        HexagonPatch flat = h;
        split_boundary_chords(flat);
        flat.pants_vertex.resize(flat.mesh.n_vertices(), mesh::kInvalid);
        const HexagonBasis mv = harmonic_basis(flat, HarmonicWeights::MeanValue);
        EXPECT_EQ(count_flips(flat.mesh, flatten(mv, regular_corners())), 0);
      }
      EXPECT_EQ(hex_faces, p.mesh.n_faces());
      EXPECT_EQ(labels, (std::set<std::array<int, 6>>{{0, 1, 2, 3, 4, 5}, {0, 5, 4, 3, 2, 1}}));
    }
  }
}

TEST_F(GenusTwoPair, MapOntoAMovedRescaledCopyIsAnIsometry) {
  const mesh::TriangleMesh &a = *a_, &b = *b_;
  const consistent::Similarity& b_to_a = result_->correspondence.surfaces[1].to_first;
  const consistent::Similarity truth = copy_motion();  // A -> B
  // The alignment found the motion.
  double diag_a = 0;
  {
    Eigen::Vector3d lo = a.position(0), hi = lo;
    for (const auto& p : a.positions()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    diag_a = (hi - lo).norm();
  }
  EXPECT_NEAR(b_to_a.scale, 1 / truth.scale, 1e-6);
  for (Index v = 0; v < a.n_vertices(); v += 101)
    EXPECT_LT((b_to_a.apply(b.position(v)) - a.position(v)).norm(), 1e-6 * diag_a);

  MapSurface sa, sb;
  sa.decomposition = &result_->decompositions[0];
  sa.input = &a;
  sb.decomposition = &result_->decompositions[1];
  sb.input = &b;
  // The default (curve maps by the alignment), then curve maps through the
  // seams, which A and B compute alike on a copy, with and without smoothing.
  struct Run {
    CurveAnchor anchor;
    int smoothing;
  };
  for (const Run run :
       {Run{CurveAnchor::Alignment, 20}, Run{CurveAnchor::Seams, 20}, Run{CurveAnchor::Seams, 0}}) {
    const CurveAnchor anchor = run.anchor;
    const std::string name = to_string(anchor) + "_" + std::to_string(run.smoothing);
    SCOPED_TRACE("curve anchor " + to_string(anchor) + ", smoothing " +
                 std::to_string(run.smoothing));
    CrossMapOptions options;  // optimized layout
    options.anchor = anchor;
    options.smoothing.iterations = run.smoothing;
    const auto t0 = std::chrono::steady_clock::now();
    const CrossMap map = compute_cross_map(sa, sb, b_to_a, options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    RecordProperty("cross_map_seconds_" + name, std::to_string(seconds));

    for (const auto* d : {&map.a_to_b, &map.b_to_a}) {
      const bool forward = d == &map.a_to_b;
      SCOPED_TRACE(forward ? "A to B" : "B to A");
      const mesh::TriangleMesh& source = forward ? a : b;
      const mesh::TriangleMesh& target = forward ? b : a;
      const double diag_target = forward ? truth.scale * diag_a : diag_a;
      EXPECT_EQ(d->metrics.flipped, 0);
      EXPECT_EQ(d->metrics.degenerate, 0);
      EXPECT_EQ(d->metrics.unmapped, 0);
      EXPECT_NEAR(d->metrics.symmetric_dirichlet, 4.0, 0.08) << "within 2% of an isometry";
      EXPECT_NEAR(d->metrics.coverage, 1.0, 0.01);
      EXPECT_LT(d->round_trip_mean, 1e-3);
      EXPECT_EQ(d->onto_boundary, 0);
      ASSERT_EQ(d->position.size(), static_cast<std::size_t>(source.n_vertices()));
      ASSERT_EQ(d->on_target.size(), static_cast<std::size_t>(source.n_vertices()));
      // Each image is on the target: its face and barycentric coordinates
      // give its position.
      double worst = 0, mean = 0;
      for (Index v = 0; v < source.n_vertices(); ++v) {
        const SurfacePoint& p = d->on_target[v];
        ASSERT_TRUE(p.valid()) << v;
        ASSERT_LT(p.face, target.n_faces());
        EXPECT_NEAR(p.bary.sum(), 1.0, 1e-9);
        EXPECT_GE(p.bary.minCoeff(), -1e-9);
        const auto& t = target.triangle(p.face);
        const Eigen::Vector3d x = p.bary[0] * target.position(t[0]) +
                                  p.bary[1] * target.position(t[1]) +
                                  p.bary[2] * target.position(t[2]);
        worst = std::max(worst, (x - d->position[v]).norm());
        // The copy is the same mesh: the map is close to the motion itself.
        const Eigen::Vector3d moved =
            forward ? truth.apply(source.position(v)) : truth.inverse().apply(source.position(v));
        mean += (d->position[v] - moved).norm();
      }
      EXPECT_LT(worst, 1e-9 * diag_target);
      mean /= source.n_vertices() * diag_target;
      RecordProperty(std::string("mean_error_") + (forward ? "ab_" : "ba_") + name,
                     std::to_string(mean));
      if (anchor == CurveAnchor::Seams) {
        // Both surfaces get the same seams and hexagons, so before smoothing
        // the map is the motion itself.
        EXPECT_NEAR(d->before_smoothing.symmetric_dirichlet, 4.0, 1e-6);
        EXPECT_NEAR(d->before_smoothing.conformal_max, 1.0, 1e-6);
        if (run.smoothing == 0) {
          EXPECT_LT(mean, 1e-9);
        }
      }
      // Within an edge (about 1/75 of the diagonal here); the seams, which
      // are the same on both surfaces, keep it well inside that.
      EXPECT_LT(mean, anchor == CurveAnchor::Seams ? 1e-3 : 1e-2);
    }

    ASSERT_EQ(map.half_patches.size(), 2 * result_->decompositions[0].pants.size());
    for (const HalfPatchReport& r : map.half_patches) {
      SCOPED_TRACE(::testing::Message() << "pants " << r.pants << " half " << r.half);
      EXPECT_GT(r.faces_a, 0);
      EXPECT_GT(r.faces_b, 0);
      ASSERT_EQ(r.triangles_a.size(), static_cast<std::size_t>(r.faces_a));
      ASSERT_EQ(r.triangles_b.size(), static_cast<std::size_t>(r.faces_b));
      // The hexagon with its curved sides is simple (its corners alone need
      // not be: a half of a torus pants is a bent strip).
      EXPECT_TRUE(is_simple_ccw(HexagonShape{r.corners, r.controls}));
      for (int l = 0; l < 2; ++l) {
        EXPECT_TRUE(std::isfinite(r.eps_a[l]));
        EXPECT_TRUE(std::isfinite(r.eps_b[l]));
      }
      // On this easy pair the optimizer runs, and it improves on its start.
      EXPECT_EQ(r.layout, HexagonLayout::Optimized) << r.note;
      if (anchor == CurveAnchor::Seams) {
        EXPECT_EQ(r.faces_a, r.faces_b) << "the same hexagon on both surfaces";
      }
      if (r.layout == HexagonLayout::Optimized) {
        EXPECT_LE(r.eps_a[2], r.eps_a[1]);
        EXPECT_LE(r.eps_b[2], r.eps_b[1]);
      }
      // Both flattenings on the common hexagon are fold-free.
      for (const auto* uv : {&r.uv_a, &r.uv_b}) {
        const auto& tris = uv == &r.uv_a ? r.triangles_a : r.triangles_b;
        int folds = 0;
        for (const Tri& t : tris) {
          ASSERT_LT(static_cast<std::size_t>(std::max({t[0], t[1], t[2]})), uv->size());
          folds += !(signed_area_2d((*uv)[t[0]], (*uv)[t[1]], (*uv)[t[2]]) > 0);
        }
        EXPECT_EQ(folds, 0);
      }
    }
    ASSERT_EQ(map.curve_anchors.size(), 3u);
    ASSERT_EQ(map.curve_anchor_source.size(), 3u);
    for (const auto& anchors : map.curve_anchors) {
      EXPECT_FALSE(anchors.empty());
      EXPECT_TRUE(CurveCorrespondence::in_same_order(anchors));
    }
    if (anchor == CurveAnchor::Alignment) {
      for (const std::string& s : map.curve_anchor_source) EXPECT_EQ(s, "alignment");
    }
  }
}

}  // namespace
}  // namespace tailor::map

namespace tailor::map {
namespace {

TEST(MapMetrics, KnownDistortionAndTheSameForAnyThreadCount) {
  // A surface mapped onto a copy of itself stretched by 2 along x: every
  // triangle's conformal distortion s1 / s2 lies in [1, 2].
  const mesh::TriangleMesh m = testing::generated_surface(2, 3000);
  std::vector<Eigen::Vector3d> stretched;
  for (const auto& p : m.positions()) stretched.emplace_back(2 * p.x(), p.y(), p.z());
  std::vector<Index> image_face(m.n_vertices());
  for (Index v = 0; v < m.n_vertices(); ++v)
    image_face[v] = mesh::TriangleMesh::face(m.vertex_halfedge(v));
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const MapMetrics one =
      map_metrics(m.positions(), m.triangles(), stretched, image_face, stretched, m.triangles());
  omp_set_num_threads(2);
  const MapMetrics two =
      map_metrics(m.positions(), m.triangles(), stretched, image_face, stretched, m.triangles());
  omp_set_num_threads(before);
  EXPECT_EQ(one.to_json(), two.to_json()) << "bitwise the same at 1 and 2 threads";
  EXPECT_EQ(one.flipped, 0);
  EXPECT_EQ(one.unmapped, 0);
  EXPECT_NEAR(one.coverage, 1.0, 1e-12);
  EXPECT_GT(one.conformal_max, 1.2);
  EXPECT_LE(one.conformal_max, 2.0 + 1e-9);  // at most the stretch
  EXPECT_LE(one.conformal_p95, one.conformal_max);
  EXPECT_GE(one.conformal_mean, 1.0);
  EXPECT_GT(one.symmetric_dirichlet, 4.0);  // 4 is the isometry's value
  // Onto the same surface oriented the other way: every image faces against
  // the target's normals.
  std::vector<std::array<Index, 3>> reversed = m.triangles();
  for (auto& t : reversed) std::swap(t[1], t[2]);
  const MapMetrics flipped =
      map_metrics(m.positions(), m.triangles(), m.positions(), image_face, m.positions(), reversed);
  EXPECT_EQ(flipped.flipped, m.n_faces());
}

// An n x n grid over the unit square, lifted to the height h(x, y).
template <class Height>
mesh::TriangleMesh height_grid(int n, Height&& h) {
  std::vector<Eigen::Vector3d> p;
  std::vector<std::array<Index, 3>> t;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = i / double(n - 1), y = j / double(n - 1);
      p.emplace_back(x, y, h(x, y));
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const Index v = j * n + i;
      t.push_back({v, v + 1, v + n + 1});
      t.push_back({v, v + n + 1, v + n});
    }
  return mesh::TriangleMesh(p, t);
}

TEST(InteriorRefinement, LowersTheEnergyOfASqueezedBumpAndKeepsTheBoundaryAndNoFold) {
  // A 21 x 21 grid over the unit square with a tall bump (a protrusion):
  // flattened by its (x, y), the bump's triangles are squeezed.
  const int n = 21;
  const mesh::TriangleMesh m = height_grid(n, [](double x, double y) {
    return 0.6 * std::exp(-((x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5)) / 0.01);
  });
  std::vector<Eigen::Vector2d> uv;
  for (const auto& q : m.positions()) uv.emplace_back(q.x(), q.y());
  const std::vector<Eigen::Vector2d> start = uv;
  const double before = flattening_symmetric_dirichlet(m, uv);
  const InteriorRefinement r = refine_interior(m, uv);
  EXPECT_DOUBLE_EQ(r.initial_energy, before);
  EXPECT_LT(r.final_energy, 0.8 * before) << r.termination;
  EXPECT_GE(r.final_energy, 4.0);
  EXPECT_DOUBLE_EQ(flattening_symmetric_dirichlet(m, uv), r.final_energy);
  EXPECT_EQ(count_flips(m, uv), 0);
  for (Index v = 0; v < m.n_vertices(); ++v) {
    if (m.is_boundary_vertex(v)) {
      EXPECT_EQ(uv[v], start[v]) << "boundary vertex " << v;
    }
  }
  // A folded start is left alone.
  std::vector<Eigen::Vector2d> folded = start;
  std::swap(folded[5 * n + 5], folded[5 * n + 6]);
  const std::vector<Eigen::Vector2d> folded_start = folded;
  const InteriorRefinement none = refine_interior(m, folded);
  EXPECT_EQ(folded, folded_start);
  EXPECT_FALSE(std::isfinite(none.initial_energy));
}

TEST(InteriorRefinement, AreaSqueezeMeasuresTheSmallestAreaShare) {
  // A planar 5 x 5 grid: its own coordinates, scaled, keep every area share
  // (1); pulling one interior vertex onto its neighbour squeezes the
  // triangles between them; a fold gives 0.
  const int n = 5;
  const mesh::TriangleMesh m = height_grid(n, [](double, double) { return 0.0; });
  std::vector<Eigen::Vector2d> uv;
  for (const auto& q : m.positions()) uv.emplace_back(3 * q.x(), 3 * q.y());
  EXPECT_NEAR(area_squeeze(m, uv), 1.0, 1e-12);
  const Index v = 2 * n + 2;  // the centre; it moves 99.9 % of the way to v + 1
  uv[v] += 0.999 * (uv[v + 1] - uv[v]);
  const double squeezed = area_squeeze(m, uv);
  EXPECT_GT(squeezed, 0);
  EXPECT_LT(squeezed, 0.01);
  uv[v] += 2.0 * (uv[v + 1] - uv[v]);  // past its neighbour: folds
  EXPECT_EQ(area_squeeze(m, uv), 0);
}

TEST(MapMetrics, ImagesOnACreaseFaceTheWayTheSurfaceTurns) {
  // A thin box (2 x 2 x 0.1) mapped onto itself, each corner's image given
  // with a top or bottom face (it lies on both those and the rim's faces). A
  // rim triangle faces +-x or +-y, its corners' faces +-z: by those faces'
  // normals alone the rims' 8 triangles would all count as flipped (they sum
  // to +-z, orthogonal to the rim). The normal at a corner turns toward the
  // rim too (surface_normals.h), so an identity map has no flip.
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 8; ++i)
    p.emplace_back(i & 1 ? 1.0 : -1.0, i & 2 ? 1.0 : -1.0, i & 4 ? 0.05 : -0.05);
  const std::vector<std::array<Index, 3>> t = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6},
                                               {0, 1, 5}, {0, 5, 4}, {2, 6, 7}, {2, 7, 3},
                                               {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  const std::vector<Index> image_face = {0, 1, 0, 0, 2, 2, 3, 2};
  const MapMetrics m = map_metrics(p, t, p, image_face, p, t);
  EXPECT_EQ(m.flipped, 0);
  EXPECT_NEAR(m.symmetric_dirichlet, 4.0, 1e-9);
  // A real fold is still one: corner 7's image pulled across to (-0.5, -0.5)
  // on the top face turns the triangles around it over.
  std::vector<Eigen::Vector3d> folded = p;
  folded[7] = Eigen::Vector3d(-0.5, -0.5, 0.05);
  EXPECT_GT(map_metrics(p, t, folded, image_face, p, t).flipped, 0);
  const SurfaceNormals normals(p, t);
  EXPECT_GT(normals.at(2, Eigen::Vector3d(0, -0.5, 0.05)).z(), 0.95)
      << "inside a face: close to the face's own normal";
  EXPECT_GT(normals.at(2, p[5]).dot(Eigen::Vector3d(0, -1, 0)), 0.3)
      << "at a box corner: turned toward the rim";
}

}  // namespace
}  // namespace tailor::map
