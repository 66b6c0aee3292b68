// Tests of vertex normals and principal curvatures against analytic surfaces
// (sphere, open cylinder, torus) built here, plus degenerate inputs.
#include "criteria/curvature.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "framework/core/error.h"
#include "pd/pd_test_support.h"

namespace tailor::criteria {
namespace {

using mesh::Index;
using mesh::TriangleMesh;
constexpr double kPi = std::numbers::pi;

// A grid surface over (i, j) in [0, nu] x [0, nv] (periodic_u: i in [0, nu)
// wrapping around; periodic_v likewise); point(u, v) with u, v in [0, 1]
// must have d/du x d/dv outward.
template <class Point>
TriangleMesh grid_surface(int nu, int nv, bool periodic_u, bool periodic_v, Point point) {
  const int cols = periodic_u ? nu : nu + 1, rows = periodic_v ? nv : nv + 1;
  std::vector<Eigen::Vector3d> p;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) p.push_back(point(double(i) / nu, double(j) / nv));
  auto id = [&](int i, int j) { return Index((j % rows) * cols + (i % cols)); };
  std::vector<std::array<Index, 3>> t;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return TriangleMesh(std::move(p), std::move(t));
}

TriangleMesh torus(double R, double r, int nu, int nv) {
  return grid_surface(nu, nv, true, true, [&](double u, double v) {
    const double a = 2 * kPi * u, b = 2 * kPi * v, rho = R + r * std::cos(b);
    return Eigen::Vector3d(rho * std::cos(a), rho * std::sin(a), r * std::sin(b));
  });
}

// Open tube of radius R along z, z in [0, height].
TriangleMesh cylinder(double R, double height, int nu, int nz) {
  return grid_surface(nu, nz, true, false, [&](double u, double v) {
    return Eigen::Vector3d(R * std::cos(2 * kPi * u), R * std::sin(2 * kPi * u), height * v);
  });
}

double rel_error(double value, double expected) {
  return std::abs(value - expected) / std::abs(expected);
}

void expect_all_finite(const PrincipalCurvatures& k) {
  for (std::size_t v = 0; v < k.k_min.size(); ++v) {
    ASSERT_TRUE(std::isfinite(k.k_min[v]) && std::isfinite(k.k_max[v])) << "vertex " << v;
    ASSERT_LE(k.k_min[v], k.k_max[v]) << "vertex " << v;
  }
}

TEST(Curvature, DefaultOptionsAreValid) {
  EXPECT_TRUE(CurvatureOptions{}.is_valid(nullptr));
  std::string why;
  EXPECT_FALSE(CurvatureOptions{.rings = 0}.is_valid(&why));
  EXPECT_FALSE(why.empty());
  EXPECT_THROW(principal_curvatures(testing::sphere(1), {.rings = 9}), InvalidInput);
}

TEST(Curvature, NormalsPointOutwardOnSphere) {
  const TriangleMesh m = testing::sphere(3);
  const auto n = vertex_normals(m);
  for (Index v = 0; v < m.n_vertices(); ++v) EXPECT_GT(n[v].dot(m.position(v).normalized()), 0.99);
}

TEST(Curvature, SphereBothCurvaturesAreOneOverRadius) {
  const double R = 2.5;
  const TriangleMesh unit = testing::sphere(4);  // 1026 vertices
  std::vector<Eigen::Vector3d> p = unit.positions();
  for (auto& q : p) q = R * q + Eigen::Vector3d(1, -2, 3);
  const TriangleMesh m(p, unit.triangles());
  const PrincipalCurvatures k = principal_curvatures(m);
  expect_all_finite(k);
  EXPECT_EQ(k.n_degenerate, 0);
  double worst = 0;
  for (Index v = 0; v < m.n_vertices(); ++v)
    worst = std::max({worst, rel_error(k.k_min[v], 1 / R), rel_error(k.k_max[v], 1 / R)});
  EXPECT_LT(worst, 0.005);
}

TEST(Curvature, JitteredSphere) {
  // Irregular sampling: vertices moved by up to 0.3 edge lengths, then put
  // back on the unit sphere.
  const TriangleMesh unit = testing::sphere(3);
  const double h = unit.edge_length(unit.triangle(0)[0], unit.triangle(0)[1]);
  std::mt19937 rng(7);
  auto jitter = [&] { return 0.3 * h * (2.0 * rng() / double(rng.max()) - 1.0); };
  std::vector<Eigen::Vector3d> p = unit.positions();
  for (auto& q : p) q = (q + Eigen::Vector3d(jitter(), jitter(), jitter())).normalized();
  const PrincipalCurvatures k = principal_curvatures(TriangleMesh(p, unit.triangles()));
  expect_all_finite(k);
  for (Index v = 0; v < unit.n_vertices(); ++v) {
    EXPECT_NEAR(k.k_min[v], 1.0, 0.05);
    EXPECT_NEAR(k.k_max[v], 1.0, 0.05);
  }
}

TEST(Curvature, InsideOutSphereIsConcave) {
  TriangleMesh unit = testing::sphere(3);
  std::vector<std::array<Index, 3>> t = unit.triangles();
  for (auto& f : t) std::swap(f[1], f[2]);
  const PrincipalCurvatures k = principal_curvatures(TriangleMesh(unit.positions(), t));
  for (Index v = 0; v < unit.n_vertices(); ++v) {
    EXPECT_NEAR(k.k_min[v], -1.0, 0.05);
    EXPECT_NEAR(k.k_max[v], -1.0, 0.05);
  }
}

TEST(Curvature, CylinderAwayFromEnds) {
  const double R = 2.0, height = 6.0;
  const int nu = 80, nz = 40;  // edges ~0.157 around, 0.15 along
  const TriangleMesh m = cylinder(R, height, nu, nz);
  const PrincipalCurvatures k = principal_curvatures(m);
  expect_all_finite(k);
  EXPECT_EQ(k.n_degenerate, 0);
  double worst_max = 0, worst_min = 0, worst_boundary = 0;
  for (Index v = 0; v < m.n_vertices(); ++v) {
    const double z = m.position(v).z();
    if (m.is_boundary_vertex(v)) {
      worst_boundary = std::max(worst_boundary, rel_error(k.k_max[v], 1 / R));
      continue;
    }
    if (z < 3 * height / nz || z > height - 3 * height / nz) continue;  // 2-ring touches an end
    worst_max = std::max(worst_max, rel_error(k.k_max[v], 1 / R));
    worst_min = std::max(worst_min, std::abs(k.k_min[v]) * R);  // relative to 1/R
  }
  EXPECT_LT(worst_max, 0.01);
  EXPECT_LT(worst_min, 0.01);
  // Boundary vertices fit a one-sided neighbourhood.
  EXPECT_LT(worst_boundary, 0.05);
}

TEST(Curvature, TorusEquators) {
  const double R = 3.0, r = 1.0;
  const int nu = 120, nv = 40;  // edges 0.10..0.21 around the axis, 0.157 around the tube
  const TriangleMesh m = torus(R, r, nu, nv);
  const PrincipalCurvatures k = principal_curvatures(m);
  expect_all_finite(k);
  EXPECT_EQ(k.n_degenerate, 0);
  EXPECT_EQ(k.n_reduced, 0);
  double outer = 0, inner = 0;
  for (int i = 0; i < nu; ++i) {
    const Index o = i;                   // v = 0: outer equator
    const Index in = (nv / 2) * nu + i;  // v = pi: inner equator
    outer = std::max({outer, rel_error(k.k_max[o], 1 / r), rel_error(k.k_min[o], 1 / (R + r))});
    inner = std::max({inner, rel_error(k.k_max[in], 1 / r), rel_error(k.k_min[in], -1 / (R - r))});
    EXPECT_LT(k.k_min[in], 0);
  }
  EXPECT_LT(outer, 0.02);
  EXPECT_LT(inner, 0.02);
  // Everywhere: Gaussian curvature cos v / (r (R + r cos v)).
  double worst_gauss = 0;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double c = std::cos(2 * kPi * j / nv);
      const Index v = j * nu + i;
      worst_gauss =
          std::max(worst_gauss, std::abs(k.k_min[v] * k.k_max[v] - c / (r * (R + r * c))));
    }
  EXPECT_LT(worst_gauss, 0.02 / (r * (R - r)));  // 2% of the largest |K|
}

TEST(Curvature, GeneratedTorusEquators) {
  // The genus-1 generator: R = 3, r = 1, axis z, conformal grid with
  // checkerboard diagonals.
  const TriangleMesh m = testing::generated_surface(1, 4000);
  const PrincipalCurvatures k = principal_curvatures(m);
  expect_all_finite(k);
  int n_inner = 0, n_outer = 0;
  for (Index v = 0; v < m.n_vertices(); ++v) {
    const Eigen::Vector3d& p = m.position(v);
    if (std::abs(p.z()) > 0.05) continue;
    const double rho = std::hypot(p.x(), p.y());
    if (rho < 2.02) {
      EXPECT_NEAR(k.k_max[v], 1.0, 0.05);
      EXPECT_NEAR(k.k_min[v], -0.5, 0.025);
      ++n_inner;
    } else if (rho > 3.98) {
      EXPECT_NEAR(k.k_max[v], 1.0, 0.05);
      EXPECT_NEAR(k.k_min[v], 0.25, 0.0125);
      ++n_outer;
    }
  }
  EXPECT_GT(n_inner, 20);
  EXPECT_GT(n_outer, 20);
}

TEST(Curvature, TiltedPlaneIsFlatEverywhere) {
  // Including boundary and corner vertices (one-sided neighbourhoods).
  const Eigen::Vector3d e1 = Eigen::Vector3d(1, 2, 0.5).normalized();
  const Eigen::Vector3d e2 = e1.unitOrthogonal();
  const TriangleMesh m = grid_surface(12, 10, false, false, [&](double u, double v) {
    return Eigen::Vector3d(Eigen::Vector3d(4, 5, 6) + 3 * u * e1 + 2 * v * e2);
  });
  const PrincipalCurvatures k = principal_curvatures(m);
  expect_all_finite(k);
  EXPECT_EQ(k.n_degenerate, 0);
  for (Index v = 0; v < m.n_vertices(); ++v) {
    EXPECT_NEAR(k.k_min[v], 0, 1e-8);
    EXPECT_NEAR(k.k_max[v], 0, 1e-8);
  }
}

TEST(Curvature, DegenerateInputsGiveZero) {
  // A single triangle: two neighbours per vertex, no fit possible.
  const TriangleMesh tri({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}});
  PrincipalCurvatures k = principal_curvatures(tri);
  EXPECT_EQ(k.n_degenerate, 3);
  for (Index v = 0; v < 3; ++v) EXPECT_EQ(k.k_min[v], 0.0);

  // A fan whose points all coincide (zero-area faces, zero normals).
  std::vector<Eigen::Vector3d> p(7, Eigen::Vector3d(1, 1, 1));
  std::vector<std::array<Index, 3>> t;
  for (Index i = 0; i < 6; ++i) t.push_back({0, Index(1 + i), Index(1 + (i + 1) % 6)});
  k = principal_curvatures(TriangleMesh(p, t));
  expect_all_finite(k);
  for (Index v = 0; v < 7; ++v) EXPECT_EQ(k.k_max[v], 0.0);

  // Collinear neighbourhood: a flat fan squashed onto a line.
  for (Index i = 0; i < 6; ++i) p[1 + i] = Eigen::Vector3d(std::cos(i * kPi / 3), 0, 0);
  p[0].setZero();
  k = principal_curvatures(TriangleMesh(p, t));
  expect_all_finite(k);
}

}  // namespace
}  // namespace tailor::criteria
