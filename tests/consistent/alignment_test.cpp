// Tests of framework/consistent: similarity alignment recovers a known
// rotation/scale/translation exactly for a transformed copy and closely for a
// re-meshed one (and aligns the two fertility models when present); the
// assignment solver equals brute force, breaks ties towards the lowest index
// and rejects non-finite costs; loop matching recovers a shuffled permutation
// with reversals and warns where the orientation cannot be decided.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include <Eigen/Geometry>

#include "framework/consistent/alignment.h"
#include "framework/consistent/assignment.h"
#include "framework/consistent/loop_matching.h"
#include "framework/core/error.h"
#include "framework/generate/genus_surface.h"
#include "framework/mesh/mesh_check.h"
#include "pd/pd_test_support.h"
#include "test_support.h"

namespace tailor::consistent {
namespace {

using Vec3 = Eigen::Vector3d;
using Loop = std::vector<Vec3>;
constexpr double kPi = std::numbers::pi;

mesh::TriangleMesh generated(int genus, std::int64_t vertices) {
  auto s = generate::generate_genus_surface({.genus = genus, .target_vertices = vertices});
  return mesh::TriangleMesh(std::move(s.positions), std::move(s.triangles));
}

mesh::TriangleMesh transformed(const mesh::TriangleMesh& m, const Similarity& t) {
  std::vector<Vec3> p;
  p.reserve(m.n_vertices());
  for (const Vec3& x : m.positions()) p.push_back(t.apply(x));
  return mesh::TriangleMesh(std::move(p), m.triangles());
}

Eigen::Matrix3d random_rotation(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q.normalized().toRotationMatrix();
}

Similarity known_map(std::uint32_t seed) {
  Similarity t;
  t.rotation = random_rotation(seed);
  t.scale = 2.7;
  t.translation = Vec3(3.5, -7.25, 11.0);
  return t;
}

double nearest_distance(const Vec3& q, const std::vector<Vec3>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& p : points) best = std::min(best, (p - q).squaredNorm());
  return std::sqrt(best);
}

void expect_proper_rotation(const Eigen::Matrix3d& r) {
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// ------------------------------------------------------------------ alignment

TEST(Alignment, SimilarityInverseAndComposition) {
  const Similarity t = known_map(7);
  const Similarity inv = t.inverse();
  const Vec3 p(0.3, -1.2, 4.0);
  EXPECT_LT((inv.apply(t.apply(p)) - p).norm(), 1e-12);
  EXPECT_LT((t.apply(inv.apply(p)) - p).norm(), 1e-12);
  const Similarity u = known_map(8);
  EXPECT_LT((u.after(t).apply(p) - u.apply(t.apply(p))).norm(), 1e-12);
  EXPECT_NEAR(inv.scale, 1 / 2.7, 1e-15);
  expect_proper_rotation(inv.rotation);
}

TEST(Alignment, AxisRotationsAreTheProperSignedPermutations) {
  const auto rs = axis_rotations();
  EXPECT_EQ(rs[0], Eigen::Matrix3d::Identity());
  for (std::size_t i = 0; i < rs.size(); ++i) {
    expect_proper_rotation(rs[i]);
    EXPECT_EQ(rs[i].cwiseAbs().sum(), 3.0);  // one +-1 per row and column
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(rs[i], rs[j]);
  }
}

TEST(Alignment, SurfaceFrameOfAScaledCopy) {
  const mesh::TriangleMesh a = generated(3, 3000);
  const Similarity t = known_map(3);
  const SurfaceFrame fa = surface_frame(a), fb = surface_frame(transformed(a, t));
  EXPECT_NEAR(fb.rms_radius, 2.7 * fa.rms_radius, 1e-9 * fb.rms_radius);
  EXPECT_NEAR(fb.area, 2.7 * 2.7 * fa.area, 1e-9 * fb.area);
  EXPECT_LT((fb.centroid - t.apply(fa.centroid)).norm(), 1e-9 * fb.rms_radius);
  EXPECT_LT((fb.variances - 2.7 * 2.7 * fa.variances).norm(), 1e-9 * fb.variances.norm());
  // The chain of tori lies along x, the tori in the xy plane: distinct axes.
  EXPECT_NEAR(std::abs(fa.axes.col(2).x()), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(fa.axes.col(0).z()), 1.0, 1e-9);
}

TEST(Alignment, RecoversTransformOfACopy) {
  const mesh::TriangleMesh a = generated(3, 5000);
  for (std::uint32_t seed : {11u, 12u, 13u}) {
    const Similarity t = known_map(seed);
    const mesh::TriangleMesh b = transformed(a, t);
    const auto start = std::chrono::steady_clock::now();
    const AlignmentResult r = align_surfaces(a, b);
    std::printf("[ timing   ] align_surfaces %d vs %d vertices (copy): %.3f s; %s\n",
                a.n_vertices(), b.n_vertices(), seconds_since(start), r.brief_report().c_str());
    EXPECT_EQ(r.candidates, 24);
    expect_proper_rotation(r.b_to_a.rotation);
    EXPECT_NEAR(r.b_to_a.scale, 1 / 2.7, 1e-9);
    EXPECT_LT(r.chamfer, 1e-9);
    double worst = 0;
    for (mesh::Index v = 0; v < a.n_vertices(); ++v)
      worst = std::max(worst, (r.b_to_a.apply(b.position(v)) - a.position(v)).norm());
    EXPECT_LT(worst, 1e-6 * r.radius_a) << "seed " << seed;
    // The chain is exactly symmetric under the rotations by pi about its axes:
    // three other candidates fit the surface as well (and the result says so);
    // the tie-break by the samples found the vertex-to-vertex map.
    EXPECT_LT(r.runner_up_chamfer, 1e-9);
  }
}

TEST(Alignment, ExactlySymmetricCopyIsRecoveredVertexByVertex) {
  // An ellipsoid meshed from a subdivided octahedron is exactly symmetric
  // under the rotations by pi about its axes: four candidates fit the surface
  // equally well, and the tie-break by the samples picks the true map.
  mesh::TriangleMesh s = tailor::testing::sphere(4);
  std::vector<Vec3> p = s.positions();
  for (Vec3& x : p) x = x.cwiseProduct(Vec3(1.0, 2.0, 3.5));
  const mesh::TriangleMesh a(std::move(p), s.triangles());
  const mesh::TriangleMesh b = transformed(a, known_map(17));
  const AlignmentResult r = align_surfaces(a, b);
  EXPECT_LT(r.chamfer, 1e-9);
  EXPECT_LT(r.runner_up_chamfer, 1e-9);  // ambiguous, as it should report
  double worst = 0;
  for (mesh::Index v = 0; v < a.n_vertices(); ++v)
    worst = std::max(worst, (r.b_to_a.apply(b.position(v)) - a.position(v)).norm());
  EXPECT_LT(worst, 1e-6 * r.radius_a);
}

TEST(Alignment, RecoversTransformOfARemeshedCopy) {
  // A dense A, so that the nearest-vertex distance measures the alignment
  // rather than A's vertex spacing (~1.5% of the radius here).
  const mesh::TriangleMesh a = generated(3, 20000);
  const mesh::TriangleMesh b0 = generated(3, 3000);
  ASSERT_NE(a.n_vertices(), b0.n_vertices());
  const Similarity t = known_map(21);
  const mesh::TriangleMesh b = transformed(b0, t);
  const auto start = std::chrono::steady_clock::now();
  const AlignmentResult r = align_surfaces(a, b);
  std::printf("[ timing   ] align_surfaces %d vs %d vertices (re-meshed): %.3f s; %s\n",
              a.n_vertices(), b.n_vertices(), seconds_since(start), r.brief_report().c_str());
  expect_proper_rotation(r.b_to_a.rotation);
  EXPECT_NEAR(r.b_to_a.scale, 1 / 2.7, 1e-3);
  EXPECT_LT(r.chamfer, 0.005);
  // Every vertex of the copy lands close to A's surface ...
  double worst_a = 0, worst_b0 = 0;
  for (mesh::Index v = 0; v < b.n_vertices(); ++v) {
    const Vec3 q = r.b_to_a.apply(b.position(v));
    worst_a = std::max(worst_a, nearest_distance(q, a.positions()));
    // ... and onto a vertex of the un-transformed mesh b0 (its own vertex or,
    // the surface being symmetric, the mirror-image one): the recovered map
    // is the true one up to a symmetry of the shape.
    worst_b0 = std::max(worst_b0, nearest_distance(q, b0.positions()));
  }
  EXPECT_LT(worst_a, 0.02 * r.radius_a);
  EXPECT_LT(worst_b0, 0.005 * r.radius_a);
  std::printf(
      "[ info     ] worst nearest-vertex distance: %.4f (to A), %.5f (to B's own "
      "vertices), radius %.3f\n",
      worst_a / r.radius_a, worst_b0 / r.radius_a, r.radius_a);
}

TEST(Alignment, CorrespondingPointsChooseTheCopyOfASymmetricSurface) {
  // The chain of tori is symmetric under a half turn about its axes, so the
  // Chamfer distance cannot tell the true alignment of a remeshed, moved copy
  // from the turned one; corresponding points (e.g. surgery points, which
  // correspond by their order) can.
  const mesh::TriangleMesh a = generated(2, 6000);
  const mesh::TriangleMesh b0 = generated(2, 3000);
  const Similarity t = known_map(5);
  const mesh::TriangleMesh b = transformed(b0, t);
  // Two points of A at the ends of the chain (x extremes), and where they are on B.
  mesh::Index lo = 0, hi = 0;
  for (mesh::Index v = 0; v < a.n_vertices(); ++v) {
    if (a.position(v).x() < a.position(lo).x()) lo = v;
    if (a.position(v).x() > a.position(hi).x()) hi = v;
  }
  for (const bool swap : {false, true}) {
    SCOPED_TRACE(swap ? "points swapped" : "points in order");
    PointHints hints = {{a.position(lo), t.apply(a.position(swap ? hi : lo))},
                        {a.position(hi), t.apply(a.position(swap ? lo : hi))}};
    const AlignmentResult r = align_surfaces(a, b, {}, hints);
    EXPECT_LT(r.chamfer, 0.01);
    // The points land on their counterparts (within a few edges), whichever
    // copy the Chamfer distance alone would have taken.
    EXPECT_LT((r.b_to_a.apply(hints[0].second) - hints[0].first).norm(), 0.05 * r.radius_a);
    EXPECT_LT((r.b_to_a.apply(hints[1].second) - hints[1].first).norm(), 0.05 * r.radius_a);
    EXPECT_LT(r.hint_rms, 0.05);
  }
}

TEST(Alignment, RigidMotionOnlyAndSameShapeAnotherGenus) {
  // A different shape (genus 2 vs 3) aligns worse than a re-meshed copy.
  const mesh::TriangleMesh a = generated(3, 3000);
  const AlignmentResult same = align_surfaces(a, transformed(generated(3, 4000), known_map(5)));
  const AlignmentResult other = align_surfaces(a, transformed(generated(2, 3000), known_map(5)));
  EXPECT_LT(same.chamfer, 0.01);
  EXPECT_GT(other.chamfer, 5 * same.chamfer);
}

TEST(Alignment, ResultDoesNotDependOnThreadCount) {
  const mesh::TriangleMesh a = generated(2, 3000);
  const mesh::TriangleMesh b = transformed(generated(2, 4000), known_map(9));
  AlignmentResult one, many;
  tbb::task_arena(1).execute([&] { one = align_surfaces(a, b); });
  tbb::task_arena(2).execute([&] { many = align_surfaces(a, b); });
  EXPECT_EQ(one.chamfer, many.chamfer);
  EXPECT_EQ(one.b_to_a.rotation, many.b_to_a.rotation);
  EXPECT_EQ(one.b_to_a.translation, many.b_to_a.translation);
  EXPECT_EQ(one.refine_steps, many.refine_steps);
}

TEST(Alignment, RefinementImprovesOnPrincipalAxes) {
  const mesh::TriangleMesh a = generated(3, 3000);
  const mesh::TriangleMesh b = transformed(generated(3, 5000), known_map(4));
  const AlignmentResult pca = align_surfaces(a, b, {.refine_iterations = 0});
  const AlignmentResult icp = align_surfaces(a, b);
  EXPECT_EQ(pca.refine_steps, 0);
  EXPECT_EQ(pca.chamfer, pca.unrefined_chamfer);
  EXPECT_LE(icp.chamfer, pca.chamfer);
  EXPECT_EQ(icp.unrefined_chamfer, pca.chamfer);
}

TEST(Alignment, RejectsBadOptionsAndSurfaces) {
  std::string why;
  EXPECT_TRUE(AlignmentOptions{}.is_valid(&why));
  EXPECT_FALSE((AlignmentOptions{.chamfer_samples = 8}).is_valid(&why));
  EXPECT_NE(why.find("chamfer_samples"), std::string::npos) << why;
  EXPECT_FALSE((AlignmentOptions{.refine_iterations = -1}).is_valid(nullptr));
  const mesh::TriangleMesh a = generated(1, 1000);
  EXPECT_THROW(align_surfaces(a, a, {.chamfer_samples = 15}), InvalidInput);
  EXPECT_THROW(align_surfaces(a, mesh::TriangleMesh()), InvalidInput);
  // Zero area: one face with collinear corners.
  const mesh::TriangleMesh flat({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, {{0, 1, 2}});
  EXPECT_THROW(align_surfaces(flat, a), InvalidInput);
  // Minimal sample count works.
  EXPECT_LT(align_surfaces(a, a, {.chamfer_samples = 16}).chamfer, 1e-9);
}

TEST(Alignment, FertilityModels) {
  const auto dir = tailor::testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  if (!std::filesystem::exists(*dir / "fertility.off") ||
      !std::filesystem::exists(*dir / "fertility_10k.off"))
    GTEST_SKIP() << "fertility models not in " << dir->string();
  const mesh::TriangleMesh a = mesh::load_mesh((*dir / "fertility.off").string());
  const mesh::TriangleMesh b = mesh::load_mesh((*dir / "fertility_10k.off").string());
  const auto start = std::chrono::steady_clock::now();
  const AlignmentResult r = align_surfaces(a, b);
  std::printf("[ timing   ] align_surfaces fertility %d vs %d vertices: %.3f s; %s\n",
              a.n_vertices(), b.n_vertices(), seconds_since(start), r.brief_report().c_str());
  EXPECT_LT(r.chamfer, 0.05);
  EXPECT_GT(r.runner_up_chamfer, 2 * r.chamfer);  // not ambiguous
  // Aligning the other way gives the inverse map.
  const AlignmentResult back = align_surfaces(b, a);
  EXPECT_LT(back.chamfer, 0.05);
  const Similarity round_trip = back.b_to_a.after(r.b_to_a);
  EXPECT_LT((round_trip.rotation - Eigen::Matrix3d::Identity()).norm(), 0.05);
  EXPECT_NEAR(round_trip.scale, 1.0, 1e-9);
}

// ----------------------------------------------------------------- assignment

// The lexicographically smallest optimal assignment of rows to columns (n <= m)
// by enumerating permutations of the columns in lexicographic order.
std::vector<int> brute_force(const Eigen::MatrixXd& c) {
  const int n = static_cast<int>(c.rows()), m = static_cast<int>(c.cols());
  std::vector<int> cols(m);
  std::iota(cols.begin(), cols.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> best_cols;
  do {
    double total = 0;
    for (int i = 0; i < n; ++i) total += c(i, cols[i]);
    if (total < best) {
      best = total;
      best_cols.assign(cols.begin(), cols.begin() + n);
    }
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best_cols;
}

void expect_valid_assignment(const std::vector<int>& a, int rows, int cols) {
  ASSERT_EQ(static_cast<int>(a.size()), rows);
  std::vector<char> used(cols, 0);
  int assigned = 0;
  for (int c : a) {
    if (c < 0) continue;
    ASSERT_LT(c, cols);
    EXPECT_FALSE(used[c]) << "column " << c << " used twice";
    used[c] = 1;
    ++assigned;
  }
  EXPECT_EQ(assigned, std::min(rows, cols));
}

TEST(Assignment, EqualsBruteForceOnRandomMatrices) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> uniform(-5.0, 10.0);
  for (auto [rows, cols] : {std::pair{5, 5}, {4, 6}, {6, 4}}) {
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::MatrixXd c(rows, cols);
      for (int i = 0; i < rows; ++i)
        for (int j = 0; j < cols; ++j) c(i, j) = uniform(rng);
      const std::vector<int> got = optimal_assignment(c);
      expect_valid_assignment(got, rows, cols);
      const double want = rows <= cols ? assignment_cost(c, brute_force(c))
                                       : assignment_cost(c.transpose(), brute_force(c.transpose()));
      EXPECT_NEAR(assignment_cost(c, got), want, 1e-12) << rows << "x" << cols << " #" << trial;
    }
  }
}

TEST(Assignment, TiesGoToTheLowestIndexAsBruteForce) {
  // Small integer costs: many optimal assignments; the lexicographically
  // smallest one must be returned (rows first when rows <= cols, else columns).
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> small(0, 2);
  for (auto [rows, cols] : {std::pair{5, 5}, {4, 6}, {6, 4}, {3, 7}}) {
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::MatrixXd c(rows, cols);
      for (int i = 0; i < rows; ++i)
        for (int j = 0; j < cols; ++j) c(i, j) = small(rng);
      const std::vector<int> got = optimal_assignment(c);
      if (rows <= cols) {
        EXPECT_EQ(got, brute_force(c)) << c;
      } else {
        const std::vector<int> row_of_col = brute_force(c.transpose());
        for (int j = 0; j < cols; ++j) EXPECT_EQ(got[row_of_col[j]], j) << c;
      }
    }
  }
}

TEST(Assignment, SimpleTies) {
  EXPECT_EQ(optimal_assignment(Eigen::MatrixXd::Zero(4, 4)), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(optimal_assignment(Eigen::MatrixXd::Constant(3, 5, 2.5)), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(optimal_assignment(Eigen::MatrixXd::Ones(5, 3)), (std::vector<int>{0, 1, 2, -1, -1}));
  Eigen::MatrixXd c(2, 2);
  c << 1, 2,  //
      3, 4;   // both assignments cost 5
  EXPECT_EQ(optimal_assignment(c), (std::vector<int>{0, 1}));
  c << 2, 1,  //
      4, 3;
  EXPECT_EQ(optimal_assignment(c), (std::vector<int>{0, 1}));
  // A large all-ties matrix stays fast and gives the identity.
  const std::vector<int> big = optimal_assignment(Eigen::MatrixXd::Zero(150, 200));
  for (int i = 0; i < 150; ++i) ASSERT_EQ(big[i], i);
}

TEST(Assignment, RectangularAndEmpty) {
  Eigen::MatrixXd c(3, 2);
  c << 5, 9,  //
      1, 8,   //
      7, 2;
  EXPECT_EQ(optimal_assignment(c), (std::vector<int>{-1, 0, 1}));
  EXPECT_EQ(optimal_assignment(Eigen::MatrixXd(0, 3)), std::vector<int>{});
  EXPECT_EQ(optimal_assignment(Eigen::MatrixXd(2, 0)), (std::vector<int>{-1, -1}));
}

TEST(Assignment, RejectsNonFiniteCosts) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Ones(3, 3);
  c(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(optimal_assignment(c), InvalidInput);
  c(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(optimal_assignment(c), InvalidInput);
  c(1, 2) = -std::numeric_limits<double>::infinity();
  EXPECT_THROW(optimal_assignment(c), InvalidInput);
}

TEST(Assignment, LargeRandomIsOptimalByDuality) {
  // No brute force at 200 x 300: check against a random search of 2-swaps
  // (an optimal assignment has no improving swap) and the cost of random ones.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Eigen::MatrixXd c(200, 300);
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 300; ++j) c(i, j) = uniform(rng);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<int> a = optimal_assignment(c);
  std::printf("[ timing   ] optimal_assignment 200 x 300: %.3f s\n", seconds_since(start));
  expect_valid_assignment(a, 200, 300);
  const double best = assignment_cost(c, a);
  std::vector<char> used(300, 0);
  for (int j : a) used[j] = 1;
  for (int i = 0; i < 200; ++i) {
    for (int k = 0; k < 200; ++k)  // swap the columns of rows i and k
      EXPECT_GE(c(i, a[k]) + c(k, a[i]) + 1e-12, c(i, a[i]) + c(k, a[k]));
    for (int j = 0; j < 300; ++j) {  // move row i to a free column
      if (!used[j]) {
        EXPECT_GE(c(i, j) + 1e-12, c(i, a[i]));
      }
    }
  }
  EXPECT_LT(best, 200 * 0.05);  // far below a random assignment (~100)
}

// -------------------------------------------------------------- loop matching

Loop circle(const Vec3& center, const Vec3& normal, double radius, int points, double phase) {
  const Vec3 n = normal.normalized();
  const Vec3 u = n.unitOrthogonal(), v = n.cross(u);
  Loop loop;
  for (int k = 0; k < points; ++k) {
    const double t = phase + 2 * kPi * k / points;
    loop.push_back(center + radius * (std::cos(t) * u + std::sin(t) * v));
  }
  return loop;
}

TEST(LoopMatch, RecoversPermutationAndReversals) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const int n = 7;
  std::vector<Loop> a, b(n);
  std::vector<Vec3> centers, normals;
  for (int k = 0; k < n; ++k) {
    centers.emplace_back(3.0 * k, 2.0 * std::sin(k), uniform(rng));
    normals.emplace_back(uniform(rng), uniform(rng), uniform(rng) + 2.0);
    a.push_back(circle(centers[k], normals[k], 0.5 + 0.1 * k, 30 + 5 * k, 0.0));
  }
  const std::vector<int> perm = {3, 6, 0, 5, 1, 4, 2};  // loop k of A is loop perm[k] of B
  const std::vector<bool> flip = {true, false, false, true, true, false, true};
  for (int k = 0; k < n; ++k) {
    // Another sampling, a different start, slightly perturbed.
    Loop l = circle(centers[k], normals[k], 0.5 + 0.1 * k, 50 - 3 * k, 0.7 * k);
    for (Vec3& p : l) p += 0.01 * Vec3(uniform(rng), uniform(rng), uniform(rng));
    if (flip[k]) std::reverse(l.begin(), l.end());
    b[perm[k]] = std::move(l);
  }
  const LoopMatch m = match_loops(a, b, 10.0);
  EXPECT_EQ(m.b_of_a, perm);
  EXPECT_EQ(m.reversed, flip);
  for (int k = 0; k < n; ++k) {
    EXPECT_GT(m.direction_agreement[k], 0.99);
    EXPECT_LT(m.centroid_distance[k], 0.01 / 10.0 * 3);
    EXPECT_FALSE(m.used_tangents[k]);
  }
  EXPECT_TRUE(m.warnings.empty()) << m.warnings.front();
}

TEST(LoopMatch, MeridianVersusLongitudeIsUndecided) {
  // On a torus (major radius 3, minor 1, axis z): a meridian around the tube
  // and a longitude around the hole. Their area vectors are perpendicular.
  const Loop meridian = circle(Vec3(3, 0, 0), Vec3(0, 1, 0), 1.0, 40, 0.0);
  const Loop longitude = circle(Vec3(0, 0, 0), Vec3(0, 0, 1), 3.0, 120, 0.0);
  const LoopMatch m = match_loops({meridian}, {longitude}, 5.0);
  ASSERT_EQ(m.b_of_a, std::vector<int>{0});
  EXPECT_LT(m.direction_agreement[0], 0.5);
  EXPECT_NEAR(m.centroid_distance[0], 3.0 / 5.0, 1e-9);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("direction agreement"), std::string::npos) << m.warnings[0];
  EXPECT_NE(m.warnings[0].find("A0 and B0"), std::string::npos) << m.warnings[0];
}

TEST(LoopMatch, FarApartCentroidsWarn) {
  const Loop a = circle(Vec3(0, 0, 0), Vec3(0, 0, 1), 0.5, 20, 0.0);
  const Loop b = circle(Vec3(10, 0, 0), Vec3(0, 0, 1), 0.5, 20, 0.0);
  const LoopMatch m = match_loops({a}, {b}, 1.0);
  EXPECT_FALSE(m.reversed[0]);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("apart"), std::string::npos) << m.warnings[0];
  EXPECT_NEAR(m.centroid_distance[0], 10.0, 1e-9);
}

TEST(LoopMatch, FigureEightFallsBackToTangents) {
  // A planar figure-eight: its two lobes cancel, so the area vector is ~0.
  auto eight = [](int points, double phase) {
    Loop l;
    for (int k = 0; k < points; ++k) {
      const double t = phase + 2 * kPi * k / points;
      l.emplace_back(std::sin(t), std::sin(t) * std::cos(t), 0.0);
    }
    return l;
  };
  const Loop a = eight(64, 0.0);
  Loop b = eight(80, 0.3);
  EXPECT_LT(loop_vector_area(a).norm(), 1e-9);
  LoopMatch m = match_loops({a}, {b}, 1.0);
  EXPECT_TRUE(m.used_tangents[0]);
  EXPECT_FALSE(m.reversed[0]);
  EXPECT_GT(m.direction_agreement[0], 0.9);
  std::reverse(b.begin(), b.end());
  m = match_loops({a}, {b}, 1.0);
  EXPECT_TRUE(m.used_tangents[0]);
  EXPECT_TRUE(m.reversed[0]);
}

TEST(LoopMatch, LoopGeometry) {
  const Loop c = circle(Vec3(1, 2, 3), Vec3(0, 0, 1), 2.0, 400, 0.1);
  EXPECT_LT((loop_centroid(c) - Vec3(1, 2, 3)).norm(), 1e-12);
  // Counter-clockwise about +z: area vector +z, norm ~ pi r^2.
  const Vec3 area = loop_vector_area(c);
  EXPECT_NEAR(area.z(), kPi * 4.0, 0.01 * kPi * 4.0);
  EXPECT_LT(area.head<2>().norm(), 1e-9);
}

TEST(LoopMatch, AfterAlignmentOfATransformedSurface) {
  // Loops around the three tubes of a genus-3 chain, carried along with the
  // surface, are matched back after alignment.
  const mesh::TriangleMesh a = generated(3, 4000);
  const Similarity t = known_map(31);
  const mesh::TriangleMesh b = transformed(a, t);
  const AlignmentResult r = align_surfaces(a, b);
  std::vector<Loop> la, lb;
  for (int k = 0; k < 3; ++k) {
    // Meridians of torus k at angle u = pi/2 (centre (9.5 (k-1), 3, 0)).
    la.push_back(circle(Vec3(9.5 * (k - 1), 3.0, 0.0), Vec3(1, 0, 0), 1.0, 24, 0.0));
  }
  const std::vector<int> order = {2, 0, 1};
  for (int k : order) {
    Loop l;
    for (const Vec3& p : la[k]) l.push_back(r.b_to_a.apply(t.apply(p)));
    if (k == 1) std::reverse(l.begin(), l.end());
    lb.push_back(std::move(l));
  }
  const LoopMatch m = match_loops(la, lb, r.radius_a);
  EXPECT_EQ(m.b_of_a, (std::vector<int>{1, 2, 0}));
  EXPECT_EQ(m.reversed, (std::vector<bool>{false, true, false}));
  for (double d : m.centroid_distance) EXPECT_LT(d, 1e-6);
  EXPECT_TRUE(m.warnings.empty());
}

TEST(LoopMatch, RejectsBadInput) {
  const Loop ok = circle(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, 8, 0.0);
  EXPECT_THROW(match_loops({ok, ok}, {ok}, 1.0), InvalidInput);
  EXPECT_THROW(match_loops({ok}, {Loop{Vec3(0, 0, 0), Vec3(1, 0, 0)}}, 1.0), InvalidInput);
  EXPECT_THROW(match_loops({ok}, {ok}, 0.0), InvalidInput);
  EXPECT_THROW(match_loops({ok}, {ok}, std::numeric_limits<double>::quiet_NaN()), InvalidInput);
  EXPECT_THROW(match_loops({Loop(3, Vec3(1, 1, 1))}, {ok}, 1.0), InvalidInput);  // zero length
  try {
    match_loops({ok}, {Loop{Vec3(0, 0, 0), Vec3(1, 0, 0)}}, 1.0);
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("loop 0 of surface B"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(match_loops({}, {}, 1.0).b_of_a.empty());
}

}  // namespace
}  // namespace tailor::consistent
