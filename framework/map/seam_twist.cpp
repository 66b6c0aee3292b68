// Seam twists over a pants' flows, and Dijkstra over the flows' sheets.
#include "framework/map/seam_twist.h"

#include <cmath>
#include <limits>
#include <queue>

#include "framework/core/error.h"

namespace tailor::map {

namespace {
// Sheets searched on each side of the start: a seam wound more than twice
// the other way than its partner is not one a mesh of a pants offers.
constexpr int kSheetRange = 2;
constexpr int kSheets = 2 * kSheetRange + 1;

double wrapped(double x) { return x - std::round(x); }
}  // namespace

PantsFlows pants_flows(const PantsPatch& pants, const std::array<std::vector<Index>, 3>& cuts) {
  PantsFlows flows;
  for (int s = 0; s < 3; ++s) {
    if (cuts[s].size() < 2) continue;
    try {
      flows[s] = stream_function(pants.mesh, cuts[s], pants.curve_vertices[(s + 2) % 3]);
    } catch (const AlgorithmError&) {
      flows[s].clear();
    }
  }
  return flows;
}

double path_twist(const std::vector<double>& psi, const std::vector<Index>& path) {
  double twist = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    twist += wrapped(psi[path[i + 1]] - psi[path[i]]);
  return twist;
}

SeamTwist seam_twist(const PantsFlows& flows, int s, const std::vector<Index>& seam) {
  return {path_twist(flows[s], seam), path_twist(flows[(s + 2) % 3], seam)};
}

std::vector<Index> shortest_path_with_twist(const mesh::TriangleMesh& m, const PantsFlows& flows,
                                            int s, const SeamTwist& wanted, Index source,
                                            Index target, const std::vector<char>& blocked,
                                            double near_boundary_cost,
                                            const pd::GuideDistance* guide,
                                            const std::vector<double>* vertex_factor) {
  const std::vector<double>& own = flows[s];
  const std::vector<double>& previous = flows[(s + 2) % 3];
  const Index n = m.n_vertices();
  if (own.size() != static_cast<std::size_t>(n) || previous.size() != static_cast<std::size_t>(n))
    return {};
  // A path's twist is psi(end) - psi(start) minus the sum of the rounded raw
  // steps: the sheet. The wanted twists fix the target's sheets.
  const int want_own = static_cast<int>(std::lround(wanted.own - (own[target] - own[source])));
  const int want_prev =
      static_cast<int>(std::lround(wanted.previous - (previous[target] - previous[source])));
  if (std::abs(want_own) > kSheetRange || std::abs(want_prev) > kSheetRange) return {};
  auto state = [&](Index v, int a, int b) {
    return (static_cast<std::size_t>(v) * kSheets + (a + kSheetRange)) * kSheets +
           (b + kSheetRange);
  };
  const SeamStepCost step(m, near_boundary_cost, guide, vertex_factor);
  const std::size_t n_states = static_cast<std::size_t>(n) * kSheets * kSheets;
  std::vector<double> dist(n_states, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> from(n_states, std::numeric_limits<std::size_t>::max());
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[state(source, 0, 0)] = 0;
  queue.push({0, state(source, 0, 0)});
  const std::size_t goal = state(target, want_own, want_prev);
  while (!queue.empty()) {
    const double d = queue.top().first;
    const std::size_t x = queue.top().second;
    queue.pop();
    if (d > dist[x]) continue;
    if (x == goal) {
      std::vector<Index> path;
      std::vector<char> seen(n, 0);
      for (std::size_t y = x; y != std::numeric_limits<std::size_t>::max(); y = from[y]) {
        const Index v = static_cast<Index>(y / (kSheets * kSheets));
        if (seen[v]) return {};  // it crosses itself on the surface: no seam
        seen[v] = 1;
        path.push_back(v);
      }
      return {path.rbegin(), path.rend()};
    }
    const Index v = static_cast<Index>(x / (kSheets * kSheets));
    const int a = static_cast<int>((x / kSheets) % kSheets) - kSheetRange;
    const int b = static_cast<int>(x % kSheets) - kSheetRange;
    // Only the source and interior vertices are expanded.
    if (v != source && m.is_boundary_vertex(v)) continue;
    m.for_each_neighbor(v, [&](Index u) {
      if (blocked[u] || u == source) return;
      if (m.is_boundary_vertex(u) && u != target) return;
      const int a2 = a - static_cast<int>(std::lround(own[u] - own[v]));
      const int b2 = b - static_cast<int>(std::lround(previous[u] - previous[v]));
      if (std::abs(a2) > kSheetRange || std::abs(b2) > kSheetRange) return;
      const double nd = d + step(v, u);
      const std::size_t y = state(u, a2, b2);
      if (nd < dist[y]) {
        dist[y] = nd;
        from[y] = x;
        queue.push({nd, y});
      }
    });
  }
  return {};
}

}  // namespace tailor::map
