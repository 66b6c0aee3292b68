// The bijective construction's pieces: the fold-free step bound, the
// embedding certificate, and the composed map's refinement, which lowers the
// distortion of A -> B through a common domain while A's flattening stays an
// embedding, on meshes with obtuse and sliver triangles and on a convex and
// a non-convex domain.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "framework/map/composed_refinement.h"
#include "framework/map/embedding_certificate.h"
#include "framework/map/harmonic.h"

namespace tailor::map {
namespace {

using Tri = std::array<Index, 3>;

// An n x n grid on the unit square (triangles counter-clockwise), each
// cell split along a diagonal that alternates at random: many obtuse
// triangles. `sliver` pulls every other column towards its left neighbour,
// leaving slivers of aspect ratio about 1 / sliver.
struct Grid {
  mesh::TriangleMesh mesh;
  std::vector<Eigen::Vector2d> uv;  // the grid's own (x, y)
  std::vector<Index> boundary;      // counter-clockwise
};

Grid grid(int n, double sliver, unsigned seed, double height = 0) {
  std::mt19937 rng(seed);
  std::vector<Eigen::Vector3d> p;
  Grid g;
  auto xs = [&](int i) {
    const double x = i / double(n - 1);
    if (i % 2 == 1 && i + 1 < n) return x - (1 - sliver) / double(n - 1);
    return x;
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = xs(i), y = j / double(n - 1);
      // A bump: the surface is not flat, the flattening by (x, y) distorts.
      const double z = height * std::exp(-((x - 0.4) * (x - 0.4) + (y - 0.6) * (y - 0.6)) / 0.02);
      p.emplace_back(x, y, z);
      g.uv.emplace_back(x, y);
    }
  std::vector<Tri> t;
  std::bernoulli_distribution coin(0.5);
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const Index v = j * n + i;
      if (coin(rng)) {
        t.push_back({v, v + 1, v + n + 1});
        t.push_back({v, v + n + 1, v + n});
      } else {
        t.push_back({v, v + 1, v + n});
        t.push_back({v + 1, v + n + 1, v + n});
      }
    }
  for (int i = 0; i + 1 < n; ++i) g.boundary.push_back(i);
  for (int j = 0; j + 1 < n; ++j) g.boundary.push_back(j * n + n - 1);
  for (int i = n - 1; i > 0; --i) g.boundary.push_back((n - 1) * n + i);
  for (int j = n - 1; j > 0; --j) g.boundary.push_back(j * n);
  g.mesh = mesh::TriangleMesh(p, t);
  return g;
}

// The square bent into a non-convex domain: (x, y) -> an annular sector
// of angle 270 degrees (an L-like, strongly non-convex outline).
std::vector<Eigen::Vector2d> bend(const std::vector<Eigen::Vector2d>& uv) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& q : uv) {
    const double a = 1.5 * std::numbers::pi * q.x(), r = 2 - q.y();  // counter-clockwise
    out.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return out;
}

TEST(FoldFreeStep, StopsAtTheFirstRootOfATrianglesArea) {
  const std::vector<Tri> t = {{0, 1, 2}};
  const std::vector<Eigen::Vector2d> uv = {{0, 0}, {1, 0}, {0, 1}};
  // Vertex 2 moves straight down by 2: the area vanishes at s = 0.5.
  const std::vector<Eigen::Vector2d> d = {{0, 0}, {0, 0}, {0, -2}};
  EXPECT_NEAR(max_fold_free_step(t, uv, d, 10), 0.5, 1e-12);
  // Moving sideways never folds: the bound is the cap.
  const std::vector<Eigen::Vector2d> side = {{0, 0}, {0, 0}, {3, 0}};
  EXPECT_DOUBLE_EQ(max_fold_free_step(t, uv, side, 10), 10);
  // A quadratic area (two vertices moving) with its first root at s = 1.
  const std::vector<Eigen::Vector2d> both = {{0, 0}, {-1, 0}, {0, -1}};
  EXPECT_NEAR(max_fold_free_step(t, uv, both, 10), 1, 1e-9);
  // A folded start allows no step.
  const std::vector<Eigen::Vector2d> folded = {{0, 0}, {0, 1}, {1, 0}};
  EXPECT_EQ(max_fold_free_step(t, folded, d, 10), 0);
}

TEST(EmbeddingCertificate, ZeroForAnEmbeddingPositiveForAFoldOrAWindingBoundary) {
  const Grid g = grid(12, 1.0, 1);
  const EmbeddingCertificate ok = certify_embedding(g.mesh, g.uv, g.boundary);
  EXPECT_TRUE(ok.embedding());
  EXPECT_EQ(ok.folded, 0);
  EXPECT_NEAR(ok.enclosed_area, 1, 1e-12);
  EXPECT_NEAR(ok.unsigned_area, ok.signed_area, 1e-12);
  EXPECT_LT(ok.overlap, 1e-12);
  // One inner vertex pushed across its neighbours: folded triangles, and
  // the unsigned area exceeds the enclosed one.
  std::vector<Eigen::Vector2d> folded = g.uv;
  folded[5 * 12 + 5] += Eigen::Vector2d(0.3, 0.2);
  const EmbeddingCertificate bad = certify_embedding(g.mesh, folded, g.boundary);
  EXPECT_GT(bad.folded, 0);
  EXPECT_GT(bad.overlap, 1e-3);
  EXPECT_FALSE(bad.embedding());
  // A boundary that crosses itself is not simple.
  std::vector<Eigen::Vector2d> crossed = g.uv;
  std::swap(crossed[g.boundary[3]], crossed[g.boundary[20]]);
  EXPECT_FALSE(certify_embedding(g.mesh, crossed, g.boundary).boundary_simple);
  EXPECT_FALSE(is_simple_polygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}));  // a bow tie
  EXPECT_TRUE(is_simple_polygon({{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
}

// A's surface has a bump; B is the flat square. Starting from A's plain
// (x, y) flattening and B's harmonic flattening, the composed map A -> B is
// distorted at the bump; the refinement lowers it and keeps every triangle
// of A counter-clockwise and the boundary in place.
void expect_refinement_keeps_an_embedding(bool non_convex) {
  const Grid a = grid(17, 0.08, 3, 0.5);  // slivers of aspect ~12, obtuse triangles
  Grid b = grid(13, 1.0, 4);
  std::vector<Eigen::Vector2d> uv_a = a.uv, uv_b = b.uv;
  if (non_convex) uv_a = bend(uv_a), uv_b = bend(uv_b);
  ASSERT_EQ(count_flips(a.mesh, uv_a), 0);
  ASSERT_EQ(count_flips(b.mesh, uv_b), 0);
  const std::vector<Eigen::Vector2d> start = uv_a;
  const double before = composed_symmetric_dirichlet(a.mesh, uv_a, b.mesh, uv_b, 1.0);
  const ComposedRefinement r = refine_composed(a.mesh, uv_a, b.mesh, uv_b, 1.0);
  EXPECT_DOUBLE_EQ(r.initial_energy, before);
  EXPECT_LT(r.final_energy, 0.95 * before) << r.termination << " after " << r.iterations;
  // The default stop is near the minimum: within 1 % of a long run's energy.
  {
    std::vector<Eigen::Vector2d> copy = start;
    ComposedOptions o;
    o.max_iterations = 300;
    o.relative_tolerance = 0;
    const ComposedRefinement long_run = refine_composed(a.mesh, copy, b.mesh, uv_b, 1.0, o);
    EXPECT_LT(r.final_energy, 1.01 * long_run.final_energy);
    EXPECT_EQ(count_flips(a.mesh, copy), 0);
  }
  EXPECT_GE(r.final_energy, 4.0 - 1e-9);
  EXPECT_NEAR(composed_symmetric_dirichlet(a.mesh, uv_a, b.mesh, uv_b, 1.0), r.final_energy,
              1e-9 * r.final_energy);
  EXPECT_EQ(count_flips(a.mesh, uv_a), 0);
  const EmbeddingCertificate c = certify_embedding(a.mesh, uv_a, a.boundary);
  EXPECT_TRUE(c.embedding()) << c.folded << " folded, overlap " << c.overlap;
  for (Index v = 0; v < a.mesh.n_vertices(); ++v) {
    if (a.mesh.is_boundary_vertex(v)) {
      EXPECT_EQ(uv_a[v], start[v]) << v;
    }
  }
}

TEST(ComposedRefinement, LowersTheDistortionAndStaysAnEmbeddingOnAConvexDomain) {
  expect_refinement_keeps_an_embedding(false);
}

TEST(ComposedRefinement, LowersTheDistortionAndStaysAnEmbeddingOnANonConvexDomain) {
  expect_refinement_keeps_an_embedding(true);
}

TEST(ComposedRefinement, AnIsometricPairIsLeftAtTheMinimumAndAFoldedStartAlone) {
  // A and B the same flat square, both flattened by (x, y): energy 4 already.
  const Grid a = grid(9, 1.0, 7), b = grid(9, 1.0, 8);
  std::vector<Eigen::Vector2d> uv_a = a.uv;
  const ComposedRefinement r = refine_composed(a.mesh, uv_a, b.mesh, b.uv, 1.0);
  EXPECT_NEAR(r.initial_energy, 4, 1e-9);
  EXPECT_NEAR(r.final_energy, 4, 1e-9);
  EXPECT_NEAR(r.coverage, 1, 1e-9);  // the images tile B's square once
  std::vector<Eigen::Vector2d> folded = a.uv;
  std::swap(folded[4 * 9 + 4], folded[4 * 9 + 5]);
  const std::vector<Eigen::Vector2d> folded_start = folded;
  const ComposedRefinement none = refine_composed(a.mesh, folded, b.mesh, b.uv, 1.0);
  EXPECT_EQ(folded, folded_start);
  EXPECT_EQ(none.iterations, 0);
  EXPECT_FALSE(std::isfinite(none.initial_energy));
}

}  // namespace
}  // namespace tailor::map
