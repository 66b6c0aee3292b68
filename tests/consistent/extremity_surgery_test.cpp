// Automatic surgery points at geodesic extremities (extremity_surgery.h):
// on an elongated ellipsoid the first two are its two ends; on a moved,
// rescaled copy of a surface the points correspond vertex for vertex; the
// "auto:N" parses and bad counts are refused (the CLI tests decompose and
// map with it).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "framework/consistent/extremity_surgery.h"
#include "framework/core/error.h"
#include "pd/pd_test_support.h"

namespace tailor::consistent {
namespace {

// A latitude-longitude ellipsoid with semi-axes (6, 1, 1).
mesh::TriangleMesh ellipsoid(int rings, int segments) {
  std::vector<Eigen::Vector3d> p = {{6, 0, 0}};
  for (int i = 1; i < rings; ++i) {
    const double theta = std::numbers::pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * std::numbers::pi * j / segments;
      p.emplace_back(6 * std::cos(theta), std::sin(theta) * std::cos(phi),
                     std::sin(theta) * std::sin(phi));
    }
  }
  p.emplace_back(-6, 0, 0);
  std::vector<std::array<Index, 3>> t;
  auto at = [&](int i, int j) { return static_cast<Index>(1 + (i - 1) * segments + j % segments); };
  for (int j = 0; j < segments; ++j) t.push_back({0, at(1, j), at(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      t.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      t.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  const Index last = static_cast<Index>(p.size() - 1);
  for (int j = 0; j < segments; ++j) t.push_back({at(rings - 1, j), last, at(rings - 1, j + 1)});
  return mesh::TriangleMesh(p, t);
}

TEST(ExtremitySurgery, TheFirstTwoAreTheEndsOfAnEllipsoid) {
  const mesh::TriangleMesh m = ellipsoid(40, 32);
  const std::vector<Index> e = geodesic_extremities(m, 4);
  ASSERT_EQ(e.size(), 4u);
  // Edge-graph distances, so near the poles rather than at them.
  EXPECT_GT(std::abs(m.position(e[0]).x()), 5.5);
  EXPECT_LT(m.position(e[1]).x() * m.position(e[0]).x(), 0) << "the other end";
  EXPECT_GT(std::abs(m.position(e[1]).x()), 5.5);
  for (std::size_t i = 0; i < e.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(e[i], e[j]);
  EXPECT_EQ(geodesic_extremities(m, 0).size(), 0u);
}

TEST(ExtremitySurgery, PointsCorrespondOnAMovedRescaledCopy) {
  const mesh::TriangleMesh a = testing::generated_surface(2, 3000);
  std::vector<Eigen::Vector3d> moved;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  for (const auto& p : a.positions()) moved.push_back(2.5 * (r * p) + Eigen::Vector3d(4, -1, 7));
  const mesh::TriangleMesh b(moved, a.triangles());
  const std::vector<SurgeryPlan> plans = extremity_surgery_plans({&a, &b}, 5);
  ASSERT_EQ(plans.size(), 2u);
  ASSERT_EQ(plans[0].points.size(), 5u);
  ASSERT_EQ(plans[1].points.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(*plans[1].points[i].vertex, *plans[0].points[i].vertex) << "point " << i;
  }
  EXPECT_TRUE(plans[0].pairs.empty());
  EXPECT_THROW(extremity_surgery_plans({&a, &b}, 0), InvalidInput);
}

TEST(ExtremitySurgery, AutoCountsParse) {
  EXPECT_EQ(parse_auto_surgery("auto:6"), 6);
  EXPECT_EQ(parse_auto_surgery("plan.json"), 0);
  EXPECT_EQ(parse_auto_surgery(""), 0);
  for (const char* bad : {"auto:", "auto:0", "auto:x", "auto:6x", "auto:65", "auto:-2"})
    EXPECT_THROW(parse_auto_surgery(bad), InvalidInput) << bad;
}

}  // namespace
}  // namespace tailor::consistent
