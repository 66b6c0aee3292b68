// Tests of arc guides (framework/pd/arc_guide.h): the distance to a guide,
// and a trace whose connecting path has two equally short routes, one on
// each side of a third hole, taking the guide's route (and so giving the
// cycle of the guide's class).
#include <gtest/gtest.h>

#include "criteria/builtin.h"
#include "framework/pd/arc_guide.h"
#include "framework/pd/homotopic_cycle.h"
#include "framework/topology/topology.h"

namespace tailor::pd {
namespace {

TEST(ArcGuide, DistanceIsExactNearThePolylineAndCappedFarFromIt) {
  ArcGuide g;
  g.width = 0.5;
  g.points = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}};
  const GuideDistance d(g);
  EXPECT_NEAR(d({5, 0.3, 0}), 0.3, g.width / 4);
  EXPECT_NEAR(d({10.2, 5, 0}), 0.2, g.width / 4);
  EXPECT_NEAR(d({0, 0, 0}), 0.0, g.width / 4);
  EXPECT_DOUBLE_EQ(d({5, 5, 0}), 2 * g.width);  // far: capped
  EXPECT_DOUBLE_EQ(d.factor({5, 5, 0}), 5.0);
  EXPECT_NEAR(d.factor({5, 0, 0}), 1.0, 0.1);
  EXPECT_TRUE(ArcGuide{}.empty());
}

// A 40 x 30 grid with three square holes on the line y = 15: A at x = 8,
// C at x = 20 and B at x = 32; the outer boundary is the fourth.
mesh::TriangleMesh grid_with_holes() {
  const int nx = 40, ny = 30;
  std::vector<Eigen::Vector3d> p;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) p.emplace_back(i, j, 0);
  auto id = [&](int i, int j) { return static_cast<Index>(j * (nx + 1) + i); };
  auto in_hole = [](int i, int j) {
    for (int cx : {7, 19, 31})
      if (i >= cx && i < cx + 2 && j >= 14 && j < 16) return true;
    return false;
  };
  std::vector<std::array<Index, 3>> t;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (in_hole(i, j)) continue;
      t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return mesh::TriangleMesh(std::move(p), std::move(t));
}

// The centroid height of the cycle traced for A o B with the given guide.
double traced_cycle_height(const ArcGuide* guide) {
  const auto criterion = criteria::make_criterion("length");
  const mesh::TriangleMesh m = grid_with_holes();
  LayeredMesh lm(m, criterion.get());
  lm.push_cut({});
  std::vector<std::vector<Index>> loops = topology::boundary_loops(lm.level(1));
  EXPECT_EQ(loops.size(), 4u);
  // Order: A, B, C, outer (by the loops' centroids and sizes).
  auto centroid = [&](const std::vector<Index>& l) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (Index v : l) c += lm.level(1).position(v);
    return Eigen::Vector3d(c / static_cast<double>(l.size()));
  };
  std::vector<std::vector<Index>> ordered(4);
  for (const auto& l : loops) {
    const Eigen::Vector3d c = centroid(l);
    const int slot = l.size() > 20 ? 3 : c.x() < 14 ? 0 : c.x() > 26 ? 1 : 2;
    ordered[slot] = l;
  }
  const TraceResult r = trace_homotopic_cycle(lm, ordered, 0, 1, KernelKind::Fast, {}, guide);
  EXPECT_FALSE(r.arc.empty());
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (Index v : r.cycle) c += lm.level(1).position(v);
  return c.y() / static_cast<double>(r.cycle.size());
}

TEST(ArcGuide, TheTraceFollowsTheGuidesRouteAroundAThirdHole) {
  ArcGuide above, below;
  above.width = below.width = 1.5;
  above.points = {{9, 16, 0}, {12, 21, 0}, {28, 21, 0}, {31, 16, 0}};
  below.points = {{9, 14, 0}, {12, 9, 0}, {28, 9, 0}, {31, 14, 0}};
  // The cycle around A, B and the connecting path lies on the path's side
  // of C: above it for a path above C, below for one below.
  EXPECT_GT(traced_cycle_height(&above), 15.5);
  EXPECT_LT(traced_cycle_height(&below), 14.5);
}

}  // namespace
}  // namespace tailor::pd
