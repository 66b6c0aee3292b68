// Implementation of the across-a-cut kernel (see across_cut.h).
#include "framework/pd/across_cut.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <mutex>

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "framework/core/error.h"
#include "framework/pd/dijkstra.h"

namespace tailor::pd {

KernelKind parse_kernel(const std::string& name) {
  if (name == "reference") return KernelKind::Reference;
  if (name == "fast") return KernelKind::Fast;
  throw InvalidInput(fmt::format("unknown kernel '{}' (known: reference, fast)", name));
}

std::string kernel_name(KernelKind kind) { return kind == KernelKind::Fast ? "fast" : "reference"; }

SlicedGraph build_sliced_graph(const mesh::TriangleMesh& m, const std::vector<Index>& gamma,
                               const std::function<bool(Index)>& is_free,
                               const std::function<double(Index, Index)>& weight, bool closed) {
  SlicedGraph g;
  const int n_gamma = static_cast<int>(gamma.size());
  // Positions of gamma that are cut points: all of a closed loop, the
  // interior of an open path.
  const int first = closed ? 0 : 1, last = closed ? n_gamma - 1 : n_gamma - 2;
  if (last < first || (closed && n_gamma < 3))
    throw AlgorithmError("build_sliced_graph: gamma has no cut point");
  auto prev_of = [&](int i) { return closed ? gamma[(i + n_gamma - 1) % n_gamma] : gamma[i - 1]; };
  auto next_of = [&](int i) { return closed ? gamma[(i + 1) % n_gamma] : gamma[i + 1]; };
  // Collect the free component containing the first cut point.
  std::vector<Index> node_of(m.n_vertices(), mesh::kInvalid);
  std::vector<Index> stack{gamma[first]};
  node_of[gamma[first]] = 0;
  g.node_vertex.push_back(gamma[first]);
  while (!stack.empty()) {
    const Index v = stack.back();
    stack.pop_back();
    m.for_each_neighbor(v, [&](Index u) {
      if (node_of[u] == mesh::kInvalid && is_free(u)) {
        node_of[u] = static_cast<Index>(g.node_vertex.size());
        g.node_vertex.push_back(u);
        stack.push_back(u);
      }
    });
  }
  std::vector<int> pos_of_node(g.node_vertex.size(), -1);
  for (int i = first; i <= last; ++i) {
    const Index v = gamma[i];
    if (node_of[v] == mesh::kInvalid)
      throw AlgorithmError("build_sliced_graph: gamma is not inside one free region");
    pos_of_node[node_of[v]] = i;
  }
  // side[i] lists (neighbour, +1 left / -1 right / 0 along gamma) at gamma[i].
  std::vector<std::vector<std::pair<Index, int>>> side(n_gamma);
  for (int i = first; i <= last; ++i) {
    const Index t = gamma[i], prev = prev_of(i), next = next_of(i);
    Index h = m.find_halfedge(t, next);
    if (h == mesh::kInvalid) throw AlgorithmError("build_sliced_graph: gamma is not a path");
    int sd = +1;  // counter-clockwise from next: left side until prev
    const Index start = h;
    do {
      const Index u = m.head(h);
      if (u == next || u == prev) {
        side[i].push_back({u, 0});
        if (u == prev) sd = -1;
      } else {
        side[i].push_back({u, sd});
      }
      h = m.rotate_ccw(h);
    } while (h != mesh::kInvalid && h != start);
    if (h == mesh::kInvalid) throw AlgorithmError("build_sliced_graph: gamma vertex on a boundary");
  }
  auto side_at = [&](int i, Index u) {
    for (const auto& [w, sd] : side[i])
      if (w == u) return sd;
    return 0;
  };
  const Index n_base = static_cast<Index>(g.node_vertex.size());
  // Right copies get new node ids.
  std::vector<Index> right_node(n_gamma, mesh::kInvalid);
  for (int i = first; i <= last; ++i) {
    right_node[i] = static_cast<Index>(g.node_vertex.size());
    g.node_vertex.push_back(gamma[i]);
    g.terminals.push_back({node_of[gamma[i]], right_node[i]});
  }
  // Node of the copy of gamma[j] seen from the given side of gamma[j].
  auto copy = [&](int j, int sd) { return sd < 0 ? right_node[j] : node_of[gamma[j]]; };

  g.offsets.assign(g.node_vertex.size() + 1, 0);
  std::vector<std::vector<std::pair<Index, double>>> right_arcs(n_gamma);
  // Arcs of base nodes (non-gamma vertices and the left copies).
  for (Index node = 0; node < n_base; ++node) {
    const Index v = g.node_vertex[node];
    const int pv = pos_of_node[node];
    m.for_each_neighbor(v, [&](Index u) {
      const Index un = node_of[u];
      if (un == mesh::kInvalid) return;
      const int pu = pos_of_node[un];
      const double w = weight(v, u);
      if (pv < 0) {
        g.arc_target.push_back(pu < 0 ? un : copy(pu, side_at(pu, v)));
        g.arc_weight.push_back(w);
        return;
      }
      // v is gamma[pv]: which of its copies does the edge (v, u) attach to?
      const int sd = side_at(pv, u);
      Index target_left, target_right;
      if (pu < 0) {
        target_left = target_right = un;
      } else if (sd == 0) {  // along gamma: left copies meet left copies
        target_left = copy(pu, +1);
        target_right = copy(pu, -1);
      } else {  // a chord between two cut points
        target_left = target_right = copy(pu, side_at(pu, v));
      }
      if (sd >= 0) {
        g.arc_target.push_back(target_left);
        g.arc_weight.push_back(w);
      }
      if (sd <= 0) right_arcs[pv].push_back({target_right, w});
    });
    g.offsets[node + 1] = static_cast<Index>(g.arc_target.size());
  }
  Index next_node = n_base;
  for (int i = first; i <= last; ++i) {
    for (const auto& [t, w] : right_arcs[i]) {
      g.arc_target.push_back(t);
      g.arc_weight.push_back(w);
    }
    g.offsets[++next_node] = static_cast<Index>(g.arc_target.size());
  }
  return g;
}

namespace {

std::vector<Index> trace_back(const DijkstraBuffers& d, Index target) {
  std::vector<Index> path;
  for (Index v = target; v != mesh::kInvalid; v = d.pred(v)) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

AcrossCutResult make_result(const SlicedGraph& g, int terminal, double length,
                            const std::vector<Index>& node_path) {
  AcrossCutResult r;
  r.found = true;
  r.length = length;
  r.terminal = terminal;
  // node_path runs from the left copy to the right copy; drop the last (same vertex).
  for (std::size_t i = 0; i + 1 < node_path.size(); ++i)
    r.cycle.push_back(g.node_vertex[node_path[i]]);
  return r;
}

}  // namespace

AcrossCutResult shortest_across_cut_reference(const SlicedGraph& g) {
  AcrossCutResult best;
  DijkstraBuffers d;
  std::int64_t settled = 0;
  for (std::size_t i = 0; i < g.terminals.size(); ++i) {
    const auto [s, t] = g.terminals[i];
    d.reset(g.n_nodes());
    d.relax(s, 0.0, mesh::kInvalid);
    for (Index v; (v = d.pop()) != mesh::kInvalid;) {
      d.settle(v);
      if (v == t) break;
      for (Index a = g.offsets[v]; a < g.offsets[v + 1]; ++a)
        d.relax(g.arc_target[a], d.dist(v) + g.arc_weight[a], v);
    }
    settled += d.n_settled;
    if (d.settled(t) && (!best.found || d.dist(t) < best.length))
      best = make_result(g, static_cast<int>(i), d.dist(t), trace_back(d, t));
  }
  best.searches = static_cast<std::int64_t>(g.terminals.size());
  best.settled = settled;
  return best;
}

namespace {

// Distances from a set of nodes (multi-source Dijkstra over the whole graph).
std::vector<double> distances_from(const SlicedGraph& g, const std::vector<Index>& sources,
                                   std::int64_t* settled) {
  DijkstraBuffers d;
  d.reset(g.n_nodes());
  for (Index s : sources) d.relax(s, 0.0, mesh::kInvalid);
  for (Index v; (v = d.pop()) != mesh::kInvalid;) {
    d.settle(v);
    for (Index a = g.offsets[v]; a < g.offsets[v + 1]; ++a)
      d.relax(g.arc_target[a], d.dist(v) + g.arc_weight[a], v);
  }
  *settled += d.n_settled;
  std::vector<double> dist(g.n_nodes());
  for (Index v = 0; v < g.n_nodes(); ++v) dist[v] = d.dist(v);
  return dist;
}

}  // namespace

// Fast exact kernel. Two multi-source searches give, for every node, its
// distance to the nearest left copy (D) and to the nearest right copy (E).
// Any path from t_L to t_R is at least max(D(t_R), E(t_L)) long, so
// terminals are visited in increasing order of that bound and the loop
// stops as soon as the bound exceeds the best cycle found. Each remaining
// search is an A* towards t_R with the consistent potential E (the distance
// to the right side is a lower bound of the distance to t_R), which keeps it
// inside the narrow band of near-shortest loops. Searches run in parallel;
// ties go to the lower terminal index, so the result does not depend on the
// thread count or on scheduling.
AcrossCutResult shortest_across_cut_fast(const SlicedGraph& g) {
  const int k = static_cast<int>(g.terminals.size());
  std::int64_t settled_bounds = 0;
  std::vector<Index> lefts, rights;
  for (const auto& [l, r] : g.terminals) {
    lefts.push_back(l);
    rights.push_back(r);
  }
  std::vector<double> D, E;
  std::int64_t settled_d = 0, settled_e = 0;
  tbb::parallel_invoke([&] { D = distances_from(g, lefts, &settled_d); },
                       [&] { E = distances_from(g, rights, &settled_e); });
  settled_bounds = settled_d + settled_e;
  std::vector<double> bound(k);
  std::vector<int> order(k);
  for (int i = 0; i < k; ++i) {
    bound[i] = std::max(D[g.terminals[i].second], E[g.terminals[i].first]);
    order[i] = i;
  }
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return bound[a] < bound[b] || (bound[a] == bound[b] && a < b); });

  struct Best {
    double length = DijkstraBuffers::kInf;
    int terminal = std::numeric_limits<int>::max();
    std::vector<Index> path;
  };
  std::mutex mutex;
  Best best;
  std::atomic<std::int64_t> settled{settled_bounds}, searches{0};
  // Is (len, i) still able to win against the best so far (lexicographic)?
  auto can_win = [&](double len, int i) {
    std::lock_guard<std::mutex> lock(mutex);
    return len < best.length || (len == best.length && i < best.terminal);
  };
  tbb::enumerable_thread_specific<DijkstraBuffers> buffers;
  tbb::parallel_for(tbb::blocked_range<int>(0, k, 1), [&](const tbb::blocked_range<int>& range) {
    DijkstraBuffers& d = buffers.local();
    for (int idx = range.begin(); idx != range.end(); ++idx) {
      const int i = order[idx];
      if (!can_win(bound[i], i)) continue;
      const auto [s, t] = g.terminals[i];
      searches.fetch_add(1, std::memory_order_relaxed);
      // A* on reduced keys: key(v) = dist(v) + E(v).
      d.reset(g.n_nodes());
      d.relax(s, E[s], mesh::kInvalid);  // stores keys, not distances
      bool reached = false;
      std::int64_t popped = 0;
      for (Index v; (v = d.pop()) != mesh::kInvalid;) {
        d.settle(v);
        ++popped;
        const double key = d.dist(v);
        if ((popped & 63) == 0 && !can_win(key, i)) break;
        if (v == t) {
          reached = true;
          break;
        }
        const double gv = key - E[v];
        for (Index a = g.offsets[v]; a < g.offsets[v + 1]; ++a) {
          const Index u = g.arc_target[a];
          if (E[u] == DijkstraBuffers::kInf) continue;
          d.relax(u, gv + g.arc_weight[a] + E[u], v);
        }
      }
      settled.fetch_add(d.n_settled, std::memory_order_relaxed);
      if (!reached) continue;
      std::vector<Index> path = trace_back(d, t);
      double len = 0;  // summed along the path, as the reference does
      for (std::size_t j = 0; j + 1 < path.size(); ++j) {
        double w = DijkstraBuffers::kInf;
        for (Index a = g.offsets[path[j]]; a < g.offsets[path[j] + 1]; ++a)
          if (g.arc_target[a] == path[j + 1]) w = std::min(w, g.arc_weight[a]);
        len += w;
      }
      std::lock_guard<std::mutex> lock(mutex);
      if (len < best.length || (len == best.length && i < best.terminal)) {
        best.length = len;
        best.terminal = i;
        best.path = std::move(path);
      }
    }
  });
  AcrossCutResult r;
  if (best.terminal < k) r = make_result(g, best.terminal, best.length, best.path);
  r.searches = searches.load();
  r.settled = settled.load();
  return r;
}

AcrossCutResult shortest_across_cut(const SlicedGraph& g, KernelKind kind) {
  return kind == KernelKind::Fast ? shortest_across_cut_fast(g) : shortest_across_cut_reference(g);
}

}  // namespace tailor::pd
