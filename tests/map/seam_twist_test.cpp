// Seam twists over a pants' flows (framework/map/seam_twist.h) on a flat
// pants: a rectangle with two square holes. The straight seam between the
// holes has a twist near 0 over its own flow; a seam that first turns once
// around a hole has a twist one larger or smaller; asking for a winding gives
// the shortest seam of it, and a seam of the other winding is told apart.
#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "framework/map/flow_offsets.h"
#include "framework/map/pants_patch.h"
#include "framework/map/seam_twist.h"
#include "framework/map/seams.h"
#include "framework/topology/topology.h"

namespace tailor::map {
namespace {

// A flat 2 x 1 rectangle cut into an n x n/2 grid with two square holes;
// slots: 0 the left hole, 1 the right hole, 2 the outer boundary.
PantsPatch flat_pants(int n) {
  const int w = n, h = n / 2;
  auto in_hole = [&](int i, int j) {  // cell (i, j) removed
    const int lo = h / 3, hi = h - h / 3;
    const bool rows = j >= lo && j < hi;
    const bool left = i >= w / 6 && i < w / 6 + (hi - lo);
    const bool right = i >= w - w / 6 - (hi - lo) && i < w - w / 6;
    return rows && (left || right);
  };
  std::vector<Eigen::Vector3d> p;
  std::vector<int> id((w + 1) * (h + 1), -1);
  auto vertex = [&](int i, int j) {
    int& v = id[j * (w + 1) + i];
    if (v < 0) {
      v = static_cast<int>(p.size());
      p.push_back({2.0 * i / w, 1.0 * j / h, 0.0});
    }
    return v;
  };
  std::vector<std::array<mesh::Index, 3>> t;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      if (in_hole(i, j)) continue;
      const int a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1),
                d = vertex(i, j + 1);
      t.push_back({a, b, c});
      t.push_back({a, c, d});
    }
  PantsPatch pants;
  pants.mesh = mesh::TriangleMesh(p, t);
  std::vector<std::vector<mesh::Index>> loops = topology::boundary_loops(pants.mesh);
  EXPECT_EQ(loops.size(), 3u);
  // Order: left hole, right hole, outer (the longest).
  auto centre_x = [&](const std::vector<mesh::Index>& l) {
    double x = 0;
    for (mesh::Index v : l) x += pants.mesh.position(v).x();
    return x / l.size();
  };
  std::sort(loops.begin(), loops.end(), [&](const auto& a, const auto& b) {
    if (a.size() != b.size()) return a.size() < b.size();
    return centre_x(a) < centre_x(b);
  });
  if (centre_x(loops[0]) > centre_x(loops[1])) std::swap(loops[0], loops[1]);
  for (int s = 0; s < 3; ++s) pants.curve_vertices[s] = loops[s];
  return pants;
}

// The vertex of a loop nearest a point.
mesh::Index nearest(const PantsPatch& pants, int slot, Eigen::Vector3d x) {
  mesh::Index best = pants.curve_vertices[slot][0];
  for (mesh::Index v : pants.curve_vertices[slot])
    if ((pants.mesh.position(v) - x).norm() < (pants.mesh.position(best) - x).norm()) best = v;
  return best;
}

TEST(SeamTwist, AWindingIsFoundAndToldApartFromTheOther) {
  const PantsPatch pants = flat_pants(48);
  const mesh::TriangleMesh& m = pants.mesh;
  const mesh::Index n = m.n_vertices();
  // Seam 0 runs from the left hole's right side to the right hole's left side.
  const mesh::Index from = nearest(pants, 0, {0.62, 0.5, 0}),
                    to = nearest(pants, 1, {1.38, 0.5, 0});
  std::vector<char> target(n, 0), blocked(n, 0);
  target[to] = 1;
  const std::vector<mesh::Index> straight = shortest_interior_path(m, {from}, target, blocked);
  ASSERT_FALSE(straight.empty());
  // The flows, cut along first paths between the holes and to the outside.
  std::array<std::vector<mesh::Index>, 3> cuts;
  cuts[0] = straight;
  std::vector<char> to_outer(n, 0), to_left(n, 0);
  for (mesh::Index v : pants.curve_vertices[2]) to_outer[v] = 1;
  for (mesh::Index v : pants.curve_vertices[0]) to_left[v] = 1;
  cuts[1] = shortest_interior_path(m, {to}, to_outer, blocked);
  cuts[2] = shortest_interior_path(m, pants.curve_vertices[2], to_left, blocked);
  const PantsFlows flows = pants_flows(pants, cuts);
  for (int s = 0; s < 3; ++s) ASSERT_EQ(flows[s].size(), static_cast<std::size_t>(n)) << s;
  const SeamTwist t0 = seam_twist(flows, 0, straight);
  EXPECT_LT(std::abs(t0.own), 0.25) << "the straight seam crosses the flow's streamlines little";

  // Asked for the straight seam's winding: the straight seam's length.
  const std::vector<mesh::Index> same =
      shortest_path_with_twist(m, flows, 0, t0, from, to, blocked, 1.0, nullptr, nullptr);
  ASSERT_FALSE(same.empty());
  auto length = [&](const std::vector<mesh::Index>& path) {
    double l = 0;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) l += m.edge_length(path[i], path[i + 1]);
    return l;
  };
  EXPECT_NEAR(length(same), length(straight), 1e-9);
  EXPECT_NEAR(seam_twist(flows, 0, same).own, t0.own, 1e-9);

  // One more turn around the left hole: a longer, simple seam whose twist
  // over its own flow is one more, and which the straight one is not.
  for (const double turn : {1.0, -1.0}) {
    SCOPED_TRACE(turn);
    const SeamTwist wanted{t0.own + turn, t0.previous};
    const std::vector<mesh::Index> wound =
        shortest_path_with_twist(m, flows, 0, wanted, from, to, blocked, 1.0, nullptr, nullptr);
    ASSERT_FALSE(wound.empty());
    const SeamTwist got = seam_twist(flows, 0, wound);
    EXPECT_NEAR(got.own, t0.own + turn, 1e-3);
    EXPECT_NEAR(got.previous, t0.previous, 1e-3);
    EXPECT_GT(length(wound), length(straight));
    EXPECT_EQ(std::set<mesh::Index>(wound.begin(), wound.end()).size(), wound.size())
        << "a simple path";
  }
}

TEST(SeamTwist, SeamsBetweenReportsTwistsAndMatchesAWantedWinding) {
  const PantsPatch pants = flat_pants(48);
  const mesh::TriangleMesh& m = pants.mesh;
  std::array<std::array<mesh::Index, 2>, 3> ends;
  ends[0] = {nearest(pants, 0, {0.62, 0.5, 0}), nearest(pants, 1, {1.38, 0.5, 0})};
  ends[1] = {nearest(pants, 1, {1.6, 0.62, 0}), nearest(pants, 2, {1.6, 1.0, 0})};
  ends[2] = {nearest(pants, 2, {0.4, 1.0, 0}), nearest(pants, 0, {0.4, 0.62, 0})};
  // Free seams, then the same asked to wind as they do: the same seams.
  SeamWinding free_w;
  const std::array<SeamTwist, 3> none{};
  const Seams free_s = seams_between(pants, ends, nullptr, false, &none, &free_w, false);
  EXPECT_TRUE(free_w.used);
  std::array<SeamTwist, 3> theirs;
  for (int s = 0; s < 3; ++s) theirs[s] = {free_w.own[s], free_w.previous[s]};
  SeamWinding matched_w;
  const Seams matched = seams_between(pants, ends, nullptr, false, &theirs, &matched_w, true);
  for (int s = 0; s < 3; ++s) {
    SCOPED_TRACE(s);
    EXPECT_TRUE(matched_w.matched[s]);
    EXPECT_NEAR(matched_w.own[s], free_w.own[s], 1e-9);
    EXPECT_EQ(matched[s], free_s[s]);
  }
  (void)m;
}

}  // namespace
}  // namespace tailor::map

namespace tailor::map {
namespace {

TEST(FlowOffsets, ACurveIsTurnedToWhereTheFlowPutsTheSeamEnd) {
  // One pants whose flow 0 runs once round slot 0 (psi = t along it) and is
  // 0 elsewhere: seam 0's twist is -(its start's psi), so its end at t = 0.1
  // has twist -0.1, and a wanted twist of -0.4 needs curve 0 turned by 0.3.
  FlowTerms p;
  p.curve = {0, 1, 2};
  p.solved = {true, false, false};
  for (int i = 0; i < 64; ++i) {
    p.flow[0][0].t.push_back((i * 37 % 64) / 64.0);  // any order
    p.flow[0][0].psi.push_back((i * 37 % 64) / 64.0);
  }
  p.flow[0][0].sort_by_t();
  EXPECT_NEAR(p.flow[0][0].at(0.5 + 1.0 / 128), 0.5 + 1.0 / 128, 1e-12);
  EXPECT_NEAR(p.flow[0][0].at(1.0 - 1.0 / 128), 1.0 - 1.0 / 128, 1e-12) << "across the wrap";
  p.end_t[0] = {0.1, 0.6};
  p.wanted[0] = {-0.4, 0.0};
  const std::vector<FlowTerms> pants = {p};
  const double before = flow_twist_energy(pants, {0.0, 0.0, 0.0});
  EXPECT_NEAR(before, 0.3 * 0.3, 1e-9);
  const std::vector<double> delta = flow_offsets(pants, 3);
  EXPECT_NEAR(delta[0], 0.3, 1.0 / 512);
  EXPECT_LT(flow_twist_energy(pants, delta), 1e-5);
  EXPECT_EQ(delta[1], 0.0) << "no term depends on curve 1's turn";
}

}  // namespace
}  // namespace tailor::map
