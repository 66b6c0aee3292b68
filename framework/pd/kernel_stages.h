// The stages the fast across-a-cut kernel is built from (see
// across_cut_fast.cpp for how they fit together, docs/kernel.md for why they
// are exact). Internal to the kernel; exposed for its own files only.
#pragma once

#include <algorithm>
#include <atomic>
#include <climits>
#include <cstdint>
#include <mutex>
#include <vector>

#include "framework/pd/across_cut.h"
#include "framework/pd/across_cut_path.h"
#include "framework/pd/arc_filter.h"
#include "framework/pd/dijkstra_pool.h"
#include "framework/pd/shared_search.h"

namespace tailor::pd::detail {

constexpr double kInf = DijkstraBuffers::kInf;

struct PathResult {
  bool found = false;
  double length = kInf;
  std::vector<Index> nodes;  // left copy to right copy
};

/// The nodes from v back to its search's source (v first).
inline std::vector<Index> trace_to_source(const DijkstraBuffers& d, Index v) {
  std::vector<Index> path;
  for (; v != mesh::kInvalid; v = d.pred(v)) path.push_back(v);
  return path;  // v first, the source last
}

/// Bidirectional Dijkstra from s to t within the filter (the graph is
/// symmetric); its settled count is added to *settled.
PathResult bidirectional(const SlicedGraph& g, Index s, Index t, const ArcFilter& filter,
                         std::int64_t* settled);

// The best (length, cut point) so far, shared by parallel searches.
class SharedBest {
 public:
  /// Whether a cut point whose cycle is at least `bound` may still win. The
  /// bounds come from floating-point sums in another order than the final
  /// lengths and can exceed them in the last bits, so only bounds clearly
  /// above the best are turned down; otherwise which of two cycles equal up
  /// to the last bits wins would depend on which was searched first.
  bool can_win(double bound) {
    std::lock_guard<std::mutex> lock(mutex_);
    return bound <= length_ * (1 + 1e-12);
  }
  void offer(double len, int i, std::vector<Index> nodes) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!beats(len, i)) return;
    length_ = len;
    terminal_ = i;
    nodes_ = std::move(nodes);
  }
  void offer(const PathResult& p, int i) {
    if (p.found) offer(p.length, i, p.nodes);
  }
  double length() {
    std::lock_guard<std::mutex> lock(mutex_);
    return length_;
  }
  AcrossCutResult result(const SlicedGraph& g) const {
    if (terminal_ == INT_MAX) return {};
    return result_from_path(g, terminal_, length_, nodes_);
  }

 private:
  bool beats(double len, int i) const { return len < length_ || (len == length_ && i < terminal_); }
  std::mutex mutex_;
  double length_ = kInf;
  int terminal_ = INT_MAX;
  std::vector<Index> nodes_;
};

/// Solves the cut points `which` within the filter, improving `best`: two
/// multi-source searches bounded by the best so far give lower bounds, cut
/// points are visited in their order, and each is an A* under the bound to
/// the right copies.
void landmark_stage(const SlicedGraph& g, const ArcFilter& filter, const std::vector<int>& which,
                    SharedBest& best, std::atomic<std::int64_t>& settled,
                    std::atomic<std::int64_t>& searches);

// A* from s to t with `potential(v)`, a consistent lower bound of the
// distance from v to t, within the filter.
template <class Potential>
PathResult astar(const SlicedGraph& g, Index s, Index t, const Potential& potential,
                 const ArcFilter& filter, std::int64_t* settled) {
  DijkstraLease lease;
  DijkstraBuffers& d = *lease;
  d.reset(g.n_nodes());
  d.relax(s, potential(s), mesh::kInvalid);  // keys, not distances
  PathResult r;
  for (Index v; (v = d.pop()) != mesh::kInvalid;) {
    d.settle(v);
    if (v == t) {
      r.found = true;
      break;
    }
    const double gv = d.dist(v) - potential(v);
    for (Index a = g.offsets[v]; a < g.offsets[v + 1]; ++a) {
      if (filter.blocks(a)) continue;
      const Index u = g.arc_target[a];
      d.relax(u, gv + g.arc_weight[a] + potential(u), v);
    }
  }
  *settled += d.n_settled;
  if (!r.found) return r;
  r.nodes = trace_to_source(d, t);
  std::reverse(r.nodes.begin(), r.nodes.end());
  r.length = path_length(g, r.nodes);
  return r;
}

// The meet-in-the-middle stage. Two workers grow D (from every left copy)
// and E (from every right copy) at once, each node tagged with its nearest
// source, until both have passed half the shortest left-to-right path seen;
// both are then extended to H (about M/2, see meet_stage), and a pass over
// the arcs between labels <= H gives M, the length of the shortest path from
// any left copy to any right copy. M <= every cycle; if a path of length M
// joins a cut point's own two copies, that cycle is optimal. Everything kept
// depends only on labels <= H, so it does not depend on timing.
struct MeetStage {
  double M = kInf, H = kInf;
  PathResult cycle;  // found when a cut point's own copies are M apart
  int terminal = -1;
  Pooled<SharedSearch> D, E;
  /// min(D, H): a consistent lower bound of the distance from every left copy.
  double floor_d(Index v) const { return capped(*D, v); }
  double floor_e(Index v) const { return capped(*E, v); }

 private:
  double capped(const SharedSearch& s, Index v) const {
    return s.is_settled(v) ? std::min(s.dist(v), H) : H;
  }
};

void meet_stage(const SlicedGraph& g, MeetStage& out, std::int64_t* settled);

}  // namespace tailor::pd::detail
