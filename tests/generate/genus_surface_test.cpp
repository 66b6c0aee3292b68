// Tests of the genus-G surface generator: a small self-contained checker
// verifies closedness, manifoldness, orientation, genus, connectivity,
// triangle shape, vertex count and determinism.
#include "framework/generate/genus_surface.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
#include <string>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "framework/core/error.h"

namespace tailor::generate {
namespace {

using mesh::Index;

struct SurfaceStats {
  std::int64_t vertices = 0, edges = 0, faces = 0;
  double min_angle_deg = 180.0;
  double mean_min_angle_deg = 0.0;  // mean over triangles of their minimum angle
  double signed_volume = 0.0;
};

int find_root(std::vector<Index>& parent, Index v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

// Checks every structural property with gtest assertions and returns counts.
SurfaceStats check_surface(const GeneratedSurface& s) {
  SurfaceStats st;
  const auto& P = s.positions;
  const auto& T = s.triangles;
  const Index nv = static_cast<Index>(P.size());
  st.vertices = nv;
  st.faces = static_cast<std::int64_t>(T.size());

  // Edges: count of uses and orientation balance (+1 for low->high, -1 back).
  struct EdgeUse {
    int count = 0, balance = 0;
  };
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(T.size() * 2);
  std::vector<Index> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  int bad_triangles = 0;
  for (const auto& t : T) {
    for (int i = 0; i < 3; ++i) {
      if (t[i] < 0 || t[i] >= nv) {
        ADD_FAILURE() << "vertex index out of range";
        return st;
      }
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) ++bad_triangles;
    for (int i = 0; i < 3; ++i) {
      const Index a = t[i], b = t[(i + 1) % 3];
      const std::uint64_t key =
          (std::uint64_t(std::min(a, b)) << 32) | std::uint32_t(std::max(a, b));
      EdgeUse& e = edges[key];
      ++e.count;
      e.balance += a < b ? 1 : -1;
      parent[find_root(parent, a)] = find_root(parent, b);
    }
  }
  EXPECT_EQ(bad_triangles, 0) << "triangles with a repeated vertex";
  st.edges = static_cast<std::int64_t>(edges.size());
  int bad_edges = 0;
  for (const auto& [key, e] : edges)
    if (e.count != 2 || e.balance != 0) ++bad_edges;
  EXPECT_EQ(bad_edges, 0) << "edges not used exactly twice in opposite directions";

  // Connected, and no isolated vertex.
  int roots = 0;
  for (Index v = 0; v < nv; ++v) roots += find_root(parent, v) == v;
  EXPECT_EQ(roots, 1) << "surface is not connected";

  // Vertex fans: around v, each triangle (v, a, b) maps a -> b; the map must
  // be a single cycle through all triangles of v.
  std::vector<Index> start(nv + 1, 0);
  for (const auto& t : T)
    for (Index v : t) ++start[v + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::pair<Index, Index>> spokes(start[nv]);
  std::vector<Index> fill(start.begin(), start.end() - 1);
  for (const auto& t : T)
    for (int i = 0; i < 3; ++i) spokes[fill[t[i]]++] = {t[(i + 1) % 3], t[(i + 2) % 3]};
  int bad_fans = 0;
  for (Index v = 0; v < nv; ++v) {
    auto first = spokes.begin() + start[v], last = spokes.begin() + start[v + 1];
    std::sort(first, last);
    const Index degree = start[v + 1] - start[v];
    if (degree < 3) {
      ++bad_fans;
      continue;
    }
    bool ok = std::adjacent_find(first, last, [](const auto& x, const auto& y) {
                return x.first == y.first;
              }) == last;
    Index current = first->first, steps = 0;
    while (ok) {
      auto it = std::lower_bound(first, last, std::pair<Index, Index>{current, -1});
      if (it == last || it->first != current) {
        ok = false;
        break;
      }
      current = it->second;
      ++steps;
      if (current == first->first) break;
      if (steps > degree) ok = false;
    }
    if (!ok || steps != degree) ++bad_fans;
  }
  EXPECT_EQ(bad_fans, 0) << "vertices whose triangles are not a single disk fan";

  // No duplicate positions.
  std::vector<Index> order(nv);
  std::iota(order.begin(), order.end(), 0);
  const auto less = [&](Index a, Index b) {
    return std::lexicographical_compare(P[a].data(), P[a].data() + 3, P[b].data(), P[b].data() + 3);
  };
  std::sort(order.begin(), order.end(), less);
  int duplicates = 0;
  for (Index i = 1; i < nv; ++i) duplicates += P[order[i - 1]] == P[order[i]];
  EXPECT_EQ(duplicates, 0) << "duplicate vertex positions";

  // Angles and signed volume.
  double sum_min_angles = 0.0;
  for (const auto& t : T) {
    const Eigen::Vector3d &a = P[t[0]], &b = P[t[1]], &c = P[t[2]];
    st.signed_volume += a.dot(b.cross(c)) / 6.0;
    const Eigen::Vector3d corner[3] = {a, b, c};
    double smallest = 180.0;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e1 = corner[(i + 1) % 3] - corner[i];
      const Eigen::Vector3d e2 = corner[(i + 2) % 3] - corner[i];
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2)) * 180.0 / std::numbers::pi;
      smallest = std::min(smallest, angle);
    }
    st.min_angle_deg = std::min(st.min_angle_deg, smallest);
    sum_min_angles += smallest;
  }
  st.mean_min_angle_deg = T.empty() ? 0.0 : sum_min_angles / T.size();
  return st;
}

GeneratedSurface check_case(int genus, std::int64_t target, double major_radius = 3.0) {
  SCOPED_TRACE(fmt::format("genus {}, target {}, major radius {}", genus, target, major_radius));
  GenusSurfaceOptions options;
  options.genus = genus;
  options.target_vertices = target;
  options.major_radius = major_radius;
  const GeneratedSurface s = generate_genus_surface(options);
  const SurfaceStats st = check_surface(s);
  EXPECT_EQ(st.vertices - st.edges + st.faces, 2 - 2 * genus) << "wrong Euler characteristic";
  EXPECT_GT(st.signed_volume, 0.0) << "not outward oriented";
  EXPECT_GE(st.min_angle_deg, 20.0) << "sliver triangles";
  EXPECT_GE(st.mean_min_angle_deg, 38.0) << "poorly shaped triangles";
  if (target >= 5000) {
    EXPECT_NEAR(static_cast<double>(st.vertices), static_cast<double>(target), 0.1 * target);
  } else {
    // Tiny targets: at most the minimum resolution of ~165 vertices per handle.
    EXPECT_LE(st.vertices, std::max<std::int64_t>(target + target / 10, 180 * genus));
  }
  // Deterministic.
  const GeneratedSurface again = generate_genus_surface(options);
  EXPECT_TRUE(again.positions == s.positions);
  EXPECT_TRUE(again.triangles == s.triangles);
  return s;
}

TEST(GenusSurface, Genus1IsATorus) {
  check_case(1, 2000);
  check_case(1, 20000);
}
TEST(GenusSurface, Genus2) {
  check_case(2, 2000);
  check_case(2, 20000);
}
TEST(GenusSurface, Genus3) {
  check_case(3, 2000);
  check_case(3, 20000);
}
TEST(GenusSurface, Genus5) {
  check_case(5, 2000);
  check_case(5, 20000);
}
TEST(GenusSurface, Genus8) {
  check_case(8, 2000);
  check_case(8, 20000);
}
TEST(GenusSurface, Genus13) {
  check_case(13, 2000);
  check_case(13, 20000);
}
TEST(GenusSurface, Genus24) {
  check_case(24, 2000);
  check_case(24, 20000);
}
TEST(GenusSurface, Genus3At200K) { check_case(3, 200000); }
TEST(GenusSurface, ExtremeOptions) {
  check_case(64, 1000);
  check_case(1, 1000);
}

// Fat tori (small holes) to slender rings: every property holds, and the
// tori have the asked shape: tube radius 1 (z extent 2) and outer radius
// R + 1 (y extent 2 R + 2; the tubes joining the tori lie inside it).
TEST(GenusSurface, MajorRadius) {
  for (double major : {1.5, 1.8, 2.2, 4.0, 5.0, 6.0})
    for (int genus : {1, 3, 8})
      for (std::int64_t target : {2000, 20000}) {
        // Fat tori need ~400 vertices per handle, slender ones more cells around.
        if (genus * 100 * std::max(4.0, major) > target) continue;
        const GeneratedSurface s = check_case(genus, target, major);
        Eigen::AlignedBox3d box;
        for (const auto& p : s.positions) box.extend(p);
        EXPECT_NEAR(box.sizes().z(), 2.0, 0.02) << "major " << major;
        EXPECT_NEAR(box.sizes().y(), 2 * major + 2, 0.02 * major) << "major " << major;
      }
}

TEST(GenusSurface, InvalidOptions) {
  const auto expect_invalid = [](int genus, std::int64_t target) {
    GenusSurfaceOptions options;
    options.genus = genus;
    options.target_vertices = target;
    std::string why;
    EXPECT_FALSE(options.is_valid(&why));
    EXPECT_FALSE(why.empty());
    EXPECT_THROW(generate_genus_surface(options), InvalidInput);
  };
  expect_invalid(0, 10000);
  expect_invalid(-2, 10000);
  expect_invalid(65, 10000);
  expect_invalid(3, 999);
  expect_invalid(3, -5);
  expect_invalid(3, 2'000'001);
  for (double major : {1.4, 6.5, std::numeric_limits<double>::quiet_NaN()}) {
    GenusSurfaceOptions options;
    options.major_radius = major;
    std::string why;
    EXPECT_FALSE(options.is_valid(&why));
    EXPECT_NE(why.find("major radius"), std::string::npos) << why;
    EXPECT_THROW(generate_genus_surface(options), InvalidInput);
  }
  std::string why;
  EXPECT_TRUE(GenusSurfaceOptions{}.is_valid(&why));
  EXPECT_TRUE(GenusSurfaceOptions{}.is_valid(nullptr));
}

}  // namespace
}  // namespace tailor::generate
