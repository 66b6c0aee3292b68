// The fast exact across-a-cut kernel (see across_cut.h; the argument for its
// exactness is in docs/kernel.md).
//
// Open gamma (the homotopic-cycle step, A-moves): slicing the annulus along
// gamma leaves a disk whose boundary runs L_0 .. L_k-1, the B wall,
// R_k-1 .. R_0, the A wall. The cycles P_0 and P_k-1 of the two outermost
// cut points are found first, by bidirectional searches in parallel. A
// shortest path from L_i to R_i that strays across P_0 (or P_k-1) can be
// bent back along it at no cost (sub-paths of shortest paths are shortest),
// so every inner cut point has an optimal path inside the strip between
// P_0 and P_k-1. The strip is fenced by forbidding the arcs that leave the
// two paths on their far side (read off the counter-clockwise arc order),
// and the inner cut points are solved inside it: two multi-source searches
// bounded by the best cycle so far give lower bounds D (from the left
// copies) and E (to the right copies); cut points are visited in order of
// their bound, stopping once it exceeds the best; each remaining search is
// an A* with the potential E. On a thin strip all of this touches few nodes.
//
// Closed gamma (S-moves) has no strip: two bidirectional searches give the
// first bound, then the landmark stage runs on the whole region.
//
// Results are independent of the thread count: each search is sequential,
// and ties go to the lower cut-point index.
#include <algorithm>
#include <atomic>
#include <climits>
#include <cstdint>
#include <mutex>

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "framework/core/error.h"
#include "framework/pd/across_cut.h"
#include "framework/pd/across_cut_path.h"
#include "framework/pd/bidirectional_buffers.h"
#include "framework/pd/dijkstra_pool.h"

namespace tailor::pd {
namespace {

constexpr double kInf = DijkstraBuffers::kInf;

// Arcs the searches of a strip may not take.
class ArcFilter {
 public:
  explicit ArcFilter(const SlicedGraph& g) : g_(g) {}
  bool active() const { return !forbidden_.empty(); }
  bool blocks(Index a) const { return !forbidden_.empty() && forbidden_[a] != 0; }

  /// Forbids the arcs leaving `path`'s nodes on its far side: the left of the
  /// walk from its first node to its last when `keep_right`, else the right.
  /// The path must run from a left copy to a right copy.
  void fence(const std::vector<Index>& path, bool keep_right) {
    if (forbidden_.empty()) forbidden_.assign(g_.arc_target.size(), 0);
    const std::size_t n = path.size();
    for (std::size_t j = 0; j < n; ++j) {
      const Index x = path[j], begin = g_.offsets[x], degree = g_.offsets[x + 1] - begin;
      // Rotation positions of the path's previous and next node at x. The ends
      // of the path are copies of cut points; the cut's direction there lies
      // between the copy's last arc and its first, written -0.5.
      const double p = j > 0 ? position(x, path[j - 1]) : -0.5;
      const double s = j + 1 < n ? position(x, path[j + 1]) : -0.5;
      // Facing s, counter-clockwise from s round to p is the left side.
      const double from = keep_right ? s : p, to = keep_right ? p : s;
      for (Index q = 0; q < degree; ++q)
        if (strictly_between(from, to, static_cast<double>(q))) forbidden_[begin + q] = 1;
    }
  }

  /// Whether a path uses only allowed arcs, in both directions.
  bool allows(const std::vector<Index>& path) const {
    if (forbidden_.empty()) return true;
    for (std::size_t j = 0; j + 1 < path.size(); ++j) {
      const Index a = path[j], b = path[j + 1];
      if (forbidden_[g_.offsets[a] + static_cast<Index>(position(a, b))] ||
          forbidden_[g_.offsets[b] + static_cast<Index>(position(b, a))])
        return false;
    }
    return true;
  }

 private:
  double position(Index x, Index u) const {
    for (Index a = g_.offsets[x]; a < g_.offsets[x + 1]; ++a)
      if (g_.arc_target[a] == u) return static_cast<double>(a - g_.offsets[x]);
    throw AlgorithmError("across-cut kernel: a path step is not an arc");
  }
  // q in the open cyclic interval (from, to) of rotation positions.
  static bool strictly_between(double from, double to, double q) {
    return from < to ? (from < q && q < to) : (q > from || q < to);
  }

  const SlicedGraph& g_;
  std::vector<std::uint8_t> forbidden_;
};

struct PathResult {
  bool found = false;
  double length = kInf;
  std::vector<Index> nodes;  // left copy to right copy
};

std::vector<Index> trace_to_source(const DijkstraBuffers& d, Index v) {
  std::vector<Index> path;
  for (; v != mesh::kInvalid; v = d.pred(v)) path.push_back(v);
  return path;  // v first, the source last
}

// Bidirectional Dijkstra from s to t (the graph is symmetric).
PathResult bidirectional(const SlicedGraph& g, Index s, Index t, const ArcFilter& filter,
                         std::int64_t* settled) {
  constexpr int F = BidirectionalBuffers::kForward, B = BidirectionalBuffers::kBackward;
  Pooled<BidirectionalBuffers> lease;
  BidirectionalBuffers& d = *lease;
  d.reset(g.n_nodes());
  d.relax(F, s, 0.0, mesh::kInvalid);
  d.relax(B, t, 0.0, mesh::kInvalid);
  double mu = kInf;  // shortest s-t path seen
  Index meet_f = mesh::kInvalid, meet_b = mesh::kInvalid;
  while (true) {
    const double kf = d.top_key(F), kb = d.top_key(B);
    if (kf + kb >= mu) break;  // also when either side has run dry
    const int side = kf <= kb ? F : B, other = 1 - side;
    const double k_other = side == F ? kb : kf;
    const Index v = d.settle_top(side);
    const double dv = d.dist(side, v);
    for (Index a = g.offsets[v]; a < g.offsets[v + 1]; ++a) {
      if (filter.blocks(a)) continue;
      const Index u = g.arc_target[a];
      const double du = dv + g.arc_weight[a];
      const double through = du + d.dist(other, u);
      if (through < mu) {
        mu = through;
        meet_f = side == F ? v : u;
        meet_b = side == F ? u : v;
      }
      // A path through u on this label is at least du plus u's distance from
      // the other end, which is the other side's label if it settled u and
      // at least its top key otherwise: no use queueing u if that is >= mu.
      if (du + (d.settled(other, u) ? d.dist(other, u) : k_other) >= mu) continue;
      d.relax(side, u, du, v);
    }
  }
  *settled += d.n_settled;
  PathResult r;
  if (mu == kInf) return r;
  for (Index v = meet_f; v != mesh::kInvalid; v = d.pred(F, v)) r.nodes.push_back(v);
  std::reverse(r.nodes.begin(), r.nodes.end());
  for (Index v = meet_b; v != mesh::kInvalid; v = d.pred(B, v)) r.nodes.push_back(v);
  r.length = path_length(g, r.nodes);
  r.found = true;
  return r;
}

// The best (length, cut point) so far, shared by parallel searches.
class SharedBest {
 public:
  bool can_win(double len, int i) {
    std::lock_guard<std::mutex> lock(mutex_);
    return beats(len, i);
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

// Distances from a set of sources, settled only up to `cap`; every node left
// unsettled is at least floor() away.
class BoundedField {
 public:
  void compute(const SlicedGraph& g, const std::vector<Index>& sources, const ArcFilter& filter,
               double cap, std::int64_t* settled) {
    DijkstraBuffers& d = *buffers_;
    d.reset(g.n_nodes());
    for (Index s : sources) d.relax(s, 0.0, mesh::kInvalid);
    floor_ = kInf;  // stays so when the search runs dry: the rest is unreachable
    for (Index v; (v = d.pop()) != mesh::kInvalid;) {
      if (d.dist(v) > cap) {
        floor_ = d.dist(v);
        break;
      }
      d.settle(v);
      for (Index a = g.offsets[v]; a < g.offsets[v + 1]; ++a)
        if (!filter.blocks(a)) d.relax(g.arc_target[a], d.dist(v) + g.arc_weight[a], v);
    }
    *settled += d.n_settled;
  }
  double at(Index v) const { return buffers_->settled(v) ? buffers_->dist(v) : floor_; }

 private:
  DijkstraLease buffers_;
  double floor_ = kInf;
};

// Solves the cut points `which` (each within the filter), improving `best`.
void landmark_stage(const SlicedGraph& g, const ArcFilter& filter, const std::vector<int>& which,
                    SharedBest& best, std::atomic<std::int64_t>& settled,
                    std::atomic<std::int64_t>& searches) {
  if (which.empty()) return;
  std::vector<Index> lefts, rights;
  for (int i : which) {
    lefts.push_back(g.terminals[i].first);
    rights.push_back(g.terminals[i].second);
  }
  const double cap = best.length();
  BoundedField D, E;
  std::int64_t settled_d = 0, settled_e = 0;
  tbb::parallel_invoke([&] { D.compute(g, lefts, filter, cap, &settled_d); },
                       [&] { E.compute(g, rights, filter, cap, &settled_e); });
  settled += settled_d + settled_e;
  // Any path L_i -> R_i is at least max(D(R_i), E(L_i)) long.
  std::vector<double> bound(g.terminals.size(), kInf);
  std::vector<int> order = which;
  for (int i : which) bound[i] = std::max(D.at(g.terminals[i].second), E.at(g.terminals[i].first));
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return bound[a] < bound[b] || (bound[a] == bound[b] && a < b); });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, order.size(), 1), [&](const auto& range) {
    DijkstraLease lease;
    DijkstraBuffers& d = *lease;
    for (std::size_t idx = range.begin(); idx != range.end(); ++idx) {
      const int i = order[idx];
      if (!best.can_win(bound[i], i)) continue;
      const auto [s, t] = g.terminals[i];
      searches.fetch_add(1, std::memory_order_relaxed);
      // A* on reduced keys: key(v) = dist(v) + E(v); E is a consistent lower
      // bound of the distance to t (also where it is only the floor).
      d.reset(g.n_nodes());
      d.relax(s, E.at(s), mesh::kInvalid);  // stores keys, not distances
      bool reached = false;
      std::int64_t popped = 0;
      for (Index v; (v = d.pop()) != mesh::kInvalid;) {
        d.settle(v);
        const double key = d.dist(v);
        if ((++popped & 63) == 0 && !best.can_win(key, i)) break;
        if (v == t) {
          reached = true;
          break;
        }
        const double gv = key - E.at(v);
        for (Index a = g.offsets[v]; a < g.offsets[v + 1]; ++a) {
          if (filter.blocks(a)) continue;
          const Index u = g.arc_target[a];
          const double eu = E.at(u);
          if (eu == kInf) continue;  // cannot reach any right copy
          d.relax(u, gv + g.arc_weight[a] + eu, v);
        }
      }
      settled.fetch_add(d.n_settled, std::memory_order_relaxed);
      if (!reached) continue;
      std::vector<Index> path = trace_to_source(d, t);
      std::reverse(path.begin(), path.end());
      const double len = path_length(g, path);
      best.offer(len, i, std::move(path));
    }
  });
}

}  // namespace

AcrossCutResult shortest_across_cut_fast(const SlicedGraph& g) {
  const int k = static_cast<int>(g.terminals.size());
  SharedBest best;
  std::atomic<std::int64_t> settled{0}, searches{0};
  ArcFilter filter(g);
  // Bidirectional search for cut point i; its settled count goes to `count`.
  auto solve = [&](int i, std::int64_t* count) {
    return bidirectional(g, g.terminals[i].first, g.terminals[i].second, filter, count);
  };
  std::vector<int> rest;  // cut points left to the landmark stage
  if (k > 0) {
    // The outermost cut points (for a closed gamma, two far apart) in parallel.
    const int a = 0, b = g.closed ? k / 2 : k - 1;
    PathResult pa, pb;
    std::int64_t count_a = 0, count_b = 0;
    if (b == a)
      pa = solve(a, &count_a);
    else
      tbb::parallel_invoke([&] { pa = solve(a, &count_a); }, [&] { pb = solve(b, &count_b); });
    searches += b == a ? 1 : 2;
    if (!g.closed && k > 2 && pa.found && pb.found) {
      // Fence the strip between P_0 (keep its right: L_1.. lie there) and
      // P_k-1 (keep its left). P_k-1 must not cross P_0; if this one does,
      // an equally short one inside P_0's right side exists: search there.
      filter.fence(pa.nodes, /*keep_right=*/true);
      if (!filter.allows(pb.nodes)) {
        pb = solve(b, &count_b);
        searches += 1;
      }
      if (pb.found) filter.fence(pb.nodes, /*keep_right=*/false);
    }
    settled += count_a + count_b;
    best.offer(pa, a);
    if (b != a) best.offer(pb, b);
    for (int i = 0; i < k; ++i)
      if (i != a && i != b) rest.push_back(i);
  }
  landmark_stage(g, filter, rest, best, settled, searches);
  AcrossCutResult r = best.result(g);
  r.searches = searches.load();
  r.settled = settled.load();
  return r;
}

}  // namespace tailor::pd
