// The fast exact across-a-cut kernel (see across_cut.h; docs/kernel.md has
// the argument for its exactness and the measurements).
//
// Open gamma (the homotopic-cycle step, A-moves): slicing the annulus along
// gamma leaves a disk whose boundary runs L_0 .. L_k-1, the B wall,
// R_k-1 .. R_0, the A wall. One cut point is one bidirectional search.
//  1. Meet stage (2 to 24 cut points, regions of 10K+ nodes): two threads grow searches from all
//  left copies and from
//     all right copies until they meet, which gives M, the shortest path
//     from any left copy to any right copy, at about the cost of one
//     bidirectional search. Every cycle is at least M long, so when a path of
//     length M joins a cut point's own two copies it is the answer.
//  2. Otherwise, the strip: the cycles P_0 and P_k-1 of the outermost cut
//     points are found in parallel by A* under the meet stage's labels. A
//     shortest L_i -> R_i path that strays across P_0 (or P_k-1) can be bent
//     back along it at no cost (sub-paths of shortest paths are shortest),
//     so every inner cut point has an optimal path in the strip between them;
//     the strip is fenced (ArcFilter) and the inner cut points are solved in
//     it by the landmark stage.
//
// Closed gamma (S-moves) has no strip: two bidirectional searches give the
// first bound, then the landmark stage runs on the whole region.
//
// Results do not depend on the thread count: every search whose outcome is
// used is sequential, and the meet stage only uses labels up to a threshold
// that every run settles alike. Ties between cut points are broken
// deterministically.
#include <tbb/parallel_invoke.h>

#include "framework/pd/across_cut.h"
#include "framework/pd/kernel_stages.h"

namespace tailor::pd {
namespace {

using namespace detail;

// Open gamma: the meet stage, and when it does not settle the question, the
// strip between the cycles of the outermost cut points.
// The meet stage costs about one bidirectional search, the strip at least
// two, the reference one search per cut point: with many cut points the
// strip alone is far ahead, and a meet stage that does not settle the
// question only adds to it (FastKernelOptions says when to try it).
FastRoute solve_open(const SlicedGraph& g, const FastKernelOptions& options, SharedBest& best,
                     std::atomic<std::int64_t>& settled, std::atomic<std::int64_t>& searches) {
  const int k = static_cast<int>(g.terminals.size());
  if (k == 1) {
    std::int64_t count = 0;
    best.offer(bidirectional(g, g.terminals[0].first, g.terminals[0].second, ArcFilter(g), &count),
               0);
    settled += count;
    searches += 1;
    return FastRoute::Single;
  }
  MeetStage meet;
  const bool use_meet = k <= options.meet_max_cut_points && g.n_nodes() >= options.meet_min_nodes;
  if (use_meet) {
    std::int64_t count = 0;
    meet_stage(g, meet, &count);
    settled += count;
    searches += 1;
    if (meet.cycle.found) {
      best.offer(meet.cycle, meet.terminal);
      return FastRoute::Meet;
    }
    if (meet.M == kInf) return FastRoute::Meet;  // no left copy reaches a right copy
  }
  // The outermost cycles P_0 and P_k-1: by A* under the meet stage's labels
  // when there are some (P_0 from R_0 back to L_0 under D, P_k-1 forwards
  // under E), else by bidirectional searches.
  ArcFilter filter(g);
  const int last = k - 1;
  auto solve_first = [&](std::int64_t* n) {
    const auto [l, r] = g.terminals[0];
    if (!use_meet) return bidirectional(g, l, r, filter, n);
    PathResult p = astar(
        g, r, l, [&](Index v) { return meet.floor_d(v); }, filter, n);
    std::reverse(p.nodes.begin(), p.nodes.end());
    if (p.found) p.length = path_length(g, p.nodes);
    return p;
  };
  auto solve_last = [&](std::int64_t* n) {
    const auto [l, r] = g.terminals[last];
    if (!use_meet) return bidirectional(g, l, r, filter, n);
    return astar(
        g, l, r, [&](Index v) { return meet.floor_e(v); }, filter, n);
  };
  PathResult first, second;
  std::int64_t count_a = 0, count_b = 0;
  tbb::parallel_invoke([&] { first = solve_first(&count_a); },
                       [&] { second = solve_last(&count_b); });
  searches += 2;
  if (k > 2 && first.found && second.found) {
    // Fence the strip between P_0 (keep its right: L_1.. lie there) and
    // P_k-1 (keep its left). P_k-1 must not cross P_0; if this one does,
    // an equally short one inside P_0's right side exists: search there.
    filter.fence(first.nodes, /*keep_right=*/true);
    if (!filter.allows(second.nodes)) {
      second = solve_last(&count_b);
      searches += 1;
    }
    if (second.found) filter.fence(second.nodes, /*keep_right=*/false);
  }
  settled += count_a + count_b;
  best.offer(first, 0);
  best.offer(second, last);
  std::vector<int> rest;
  for (int i = 1; i < last; ++i) rest.push_back(i);
  landmark_stage(g, filter, rest, best, settled, searches);
  return use_meet ? FastRoute::MeetThenStrip : FastRoute::Strip;
}

// Closed gamma: two bidirectional searches far apart, then the landmark stage.
void solve_closed(const SlicedGraph& g, SharedBest& best, std::atomic<std::int64_t>& settled,
                  std::atomic<std::int64_t>& searches) {
  const int k = static_cast<int>(g.terminals.size());
  const ArcFilter none(g);
  const int a = 0, b = k / 2;
  PathResult pa, pb;
  std::int64_t count_a = 0, count_b = 0;
  auto solve = [&](int i, std::int64_t* n) {
    return bidirectional(g, g.terminals[i].first, g.terminals[i].second, none, n);
  };
  if (b == a)
    pa = solve(a, &count_a);
  else
    tbb::parallel_invoke([&] { pa = solve(a, &count_a); }, [&] { pb = solve(b, &count_b); });
  searches += b == a ? 1 : 2;
  settled += count_a + count_b;
  best.offer(pa, a);
  if (b != a) best.offer(pb, b);
  std::vector<int> rest;
  for (int i = 0; i < k; ++i)
    if (i != a && i != b) rest.push_back(i);
  landmark_stage(g, none, rest, best, settled, searches);
}

}  // namespace

AcrossCutResult shortest_across_cut_fast(const SlicedGraph& g, const FastKernelOptions& options) {
  SharedBest best;
  std::atomic<std::int64_t> settled{0}, searches{0};
  FastRoute route = FastRoute::None;
  if (!g.terminals.empty()) {
    if (g.closed) {
      solve_closed(g, best, settled, searches);
      route = FastRoute::Closed;
    } else {
      route = solve_open(g, options, best, settled, searches);
    }
  }
  AcrossCutResult r = best.result(g);
  r.route = route;
  r.searches = searches.load();
  r.settled = settled.load();
  return r;
}

}  // namespace tailor::pd
