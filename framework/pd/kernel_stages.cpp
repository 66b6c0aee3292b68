// Bidirectional search, the landmark stage and the meet stage of the fast
// across-a-cut kernel (see kernel_stages.h).
#include "framework/pd/kernel_stages.h"

#include <cmath>

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "framework/pd/bidirectional_buffers.h"

namespace tailor::pd::detail {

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
    // The side with the smaller queue grows (fewer nodes than equal radii here).
    const int side = d.queued(F) <= d.queued(B) ? F : B, other = 1 - side;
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

namespace {

// Regions smaller than this run the meet stage on one thread (thread
// hand-offs would cost more than the search).
constexpr Index kMeetParallelNodes = 2000;

// x rounded up to 20 significant bits.
double round_up_20_bits(double x) {
  int e = 0;
  std::frexp(x, &e);
  const double q = std::ldexp(1.0, e - 20);
  return std::ceil(x / q) * q;
}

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

}  // namespace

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
      if (!best.can_win(bound[i])) continue;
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
        if ((++popped & 63) == 0 && !best.can_win(key)) break;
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

void meet_stage(const SlicedGraph& g, MeetStage& out, std::int64_t* settled) {
  SharedSearch &D = *out.D, &E = *out.E;
  D.reset(g.n_nodes());
  E.reset(g.n_nodes());
  for (std::size_t i = 0; i < g.terminals.size(); ++i) {
    D.relax(g.terminals[i].first, 0.0, mesh::kInvalid, static_cast<int>(i));
    E.relax(g.terminals[i].second, 0.0, mesh::kInvalid, static_cast<int>(i));
  }
  // Each side is advanced in batches by whichever worker holds its lock,
  // the side with the smaller radius first: two workers usually run one side
  // each; a lone worker (one thread, or the other task not started yet)
  // alternates, which is a plain bidirectional search.
  struct alignas(64) Side {  // one cache line each: the workers write them
    SharedSearch* self;
    const SharedSearch* other;
    std::mutex lock;
    std::atomic<double> radius{0.0};
    std::atomic<bool> done{false};
  };
  Side sides[2];
  sides[0].self = &D;
  sides[0].other = &E;
  sides[1].self = &E;
  sides[1].other = &D;
  alignas(64) std::atomic<double> seen{kInf};  // some left-to-right path's length
  constexpr int kBatch = 64;
  auto advance = [&](Side& side) {
    SharedSearch& self = *side.self;
    const SharedSearch& other = *side.other;
    for (int n = 0; n < kBatch; ++n) {
      const double key = self.top_key();
      if (key == kInf || key > seen.load(std::memory_order_relaxed) / 2) {
        side.radius.store(key, std::memory_order_relaxed);
        side.done.store(true, std::memory_order_relaxed);
        return;
      }
      const Index v = self.settle_top();
      const double dv = self.dist(v);
      const int source = self.source(v);
      for (Index a = g.offsets[v]; a < g.offsets[v + 1]; ++a) {
        const Index u = g.arc_target[a];
        const double du = dv + g.arc_weight[a];
        self.relax(u, du, v, source);
        if (!other.is_settled(u)) continue;
        const double through = du + other.dist(u);
        double cur = seen.load(std::memory_order_relaxed);
        while (through < cur && !seen.compare_exchange_weak(cur, through)) {
        }
      }
    }
    side.radius.store(self.top_key(), std::memory_order_relaxed);
  };
  auto worker = [&] {
    while (!(sides[0].done.load() && sides[1].done.load())) {
      const int first = sides[0].radius.load() <= sides[1].radius.load() ? 0 : 1;
      bool worked = false;
      for (int pick : {first, 1 - first}) {
        Side& side = sides[pick];
        if (side.done.load() || !side.lock.try_lock()) continue;
        if (!side.done.load()) advance(side);
        side.lock.unlock();
        worked = true;
        break;
      }
      if (!worked) return;  // the other worker holds every unfinished side
    }
  };
  if (g.n_nodes() < kMeetParallelNodes)
    worker();
  else
    tbb::parallel_invoke(worker, worker);
  // From here on only labels up to H are used, and every run settles all of
  // them: the workers' stopping points depend on timing (and so can M,
  // computed over whatever they settled, by an ulp), H does not, being M/2
  // rounded up to 20 significant bits and both searches extended to it.
  double M_seen = kInf;
  for (Index x : D.order())
    for (Index a = g.offsets[x]; a < g.offsets[x + 1]; ++a)
      if (E.is_settled(g.arc_target[a]))
        M_seen = std::min(M_seen, D.dist(x) + g.arc_weight[a] + E.dist(g.arc_target[a]));
  if (M_seen == kInf) {
    *settled += static_cast<std::int64_t>(D.order().size() + E.order().size());
    return;
  }
  const double H = round_up_20_bits(M_seen / 2);
  for (SharedSearch* side : {&D, &E})
    for (double key; (key = side->top_key()) <= H;) {
      const Index v = side->settle_top();
      for (Index a = g.offsets[v]; a < g.offsets[v + 1]; ++a)
        side->relax(g.arc_target[a], side->dist(v) + g.arc_weight[a], v, side->source(v));
    }
  *settled += static_cast<std::int64_t>(D.order().size() + E.order().size());
  out.H = H;
  // M over the arcs whose two labels are at most H (every shortest
  // left-to-right path has one), then the canonical cut point whose own
  // copies are that close: the lowest, then the lowest arc.
  auto for_each_meeting = [&](auto&& f) {
    for (Index x : D.order()) {
      if (D.dist(x) > H) continue;
      for (Index a = g.offsets[x]; a < g.offsets[x + 1]; ++a) {
        const Index y = g.arc_target[a];
        if (E.is_settled(y) && E.dist(y) <= H) f(x, y, D.dist(x) + g.arc_weight[a] + E.dist(y));
      }
    }
  };
  double M = kInf;
  for_each_meeting([&](Index, Index, double len) { M = std::min(M, len); });
  out.M = M;
  if (M == kInf) return;
  // Sums along one path differ in the last bits with where the path is split.
  const double M_tolerant = M * (1 + 1e-12);
  Index best_x = mesh::kInvalid, best_y = mesh::kInvalid;
  for_each_meeting([&](Index x, Index y, double len) {
    if (len > M_tolerant || D.source(x) != E.source(y)) return;
    const int i = D.source(x);
    if (out.terminal < 0 || i < out.terminal ||
        (i == out.terminal && std::pair(x, y) < std::pair(best_x, best_y))) {
      out.terminal = i;
      best_x = x;
      best_y = y;
    }
  });
  if (out.terminal < 0) return;
  PathResult& c = out.cycle;
  for (Index v = best_x; v != mesh::kInvalid; v = D.pred(v)) c.nodes.push_back(v);
  std::reverse(c.nodes.begin(), c.nodes.end());
  for (Index v = best_y; v != mesh::kInvalid; v = E.pred(v)) c.nodes.push_back(v);
  c.length = path_length(g, c.nodes);
  c.found = true;
}

}  // namespace tailor::pd::detail
