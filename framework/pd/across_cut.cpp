// The sliced graph, the reference kernel and the shared path helpers of the
// across-a-cut kernel (see across_cut.h; the fast kernel is across_cut_fast.cpp).
#include "framework/pd/across_cut.h"

#include <algorithm>
#include <chrono>

#include <fmt/format.h>

#include "framework/core/error.h"
#include "framework/core/profile.h"
#include "framework/pd/across_cut_path.h"
#include "framework/pd/dijkstra_pool.h"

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

  auto edge_weight = [&](Index a, Index b) { return a < b ? weight(a, b) : weight(b, a); };
  // Target of the arc from a node at vertex v to the neighbour u (a free
  // vertex), seen from side `sd_v` of v (+1 left copy, -1 right copy, 0 when
  // v is not on gamma).
  auto target = [&](Index v, int pv, Index u, int sd_v) -> Index {
    const Index un = node_of[u];
    const int pu = pos_of_node[un];
    if (pu < 0) return un;
    if (pv >= 0 && side_at(pv, u) == 0) return copy(pu, sd_v);  // along gamma: same side
    return copy(pu, side_at(pu, v));  // from off gamma, or a chord between cut points
  };
  g.offsets.assign(g.node_vertex.size() + 1, 0);
  auto push_arc = [&](Index v, int pv, Index u, int sd_v) {
    if (node_of[u] == mesh::kInvalid) return;
    g.arc_target.push_back(target(v, pv, u, sd_v));
    g.arc_weight.push_back(edge_weight(v, u));
  };
  // Base nodes: vertices off gamma (their full ccw rotation) and left copies
  // (the rotation from next round to prev).
  for (Index node = 0; node < n_base; ++node) {
    const Index v = g.node_vertex[node];
    const int pv = pos_of_node[node];
    if (pv < 0) {
      m.for_each_neighbor(v, [&](Index u) { push_arc(v, -1, u, 0); });
    } else {
      for (const auto& [u, sd] : side[pv])  // side[] starts at next
        if (sd >= 0) push_arc(v, pv, u, +1);
    }
    g.offsets[node + 1] = static_cast<Index>(g.arc_target.size());
  }
  // Right copies: the rotation from prev round to next.
  Index next_node = n_base;
  for (int i = first; i <= last; ++i) {
    const auto& around = side[i];
    const Index v = gamma[i], prev = prev_of(i);
    std::size_t from = 0;
    while (around[from].first != prev) ++from;
    for (std::size_t q = 0; q < around.size(); ++q) {
      const auto& [u, sd] = around[(from + q) % around.size()];
      if (sd <= 0) push_arc(v, i, u, -1);
    }
    g.offsets[++next_node] = static_cast<Index>(g.arc_target.size());
  }
  g.closed = closed;
  return g;
}

double path_length(const SlicedGraph& g, const std::vector<Index>& nodes) {
  double len = 0;
  for (std::size_t j = 0; j + 1 < nodes.size(); ++j) {
    double w = DijkstraBuffers::kInf;
    for (Index a = g.offsets[nodes[j]]; a < g.offsets[nodes[j] + 1]; ++a)
      if (g.arc_target[a] == nodes[j + 1]) w = std::min(w, g.arc_weight[a]);
    if (w == DijkstraBuffers::kInf)
      throw AlgorithmError("across-cut kernel: path leaves the graph");
    len += w;
  }
  return len;
}

AcrossCutResult result_from_path(const SlicedGraph& g, int terminal, double length,
                                 const std::vector<Index>& nodes) {
  AcrossCutResult r;
  r.found = true;
  r.length = length;
  r.terminal = terminal;
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i) r.cycle.push_back(g.node_vertex[nodes[i]]);
  return r;
}

// The paper's method: one Dijkstra per cut point, from its left copy until
// its right copy is settled.
AcrossCutResult shortest_across_cut_reference(const SlicedGraph& g) {
  AcrossCutResult best;
  DijkstraLease lease;
  DijkstraBuffers& d = *lease;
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
    if (d.settled(t) && (!best.found || d.dist(t) < best.length)) {
      std::vector<Index> path;
      for (Index v = t; v != mesh::kInvalid; v = d.pred(v)) path.push_back(v);
      std::reverse(path.begin(), path.end());
      best = result_from_path(g, static_cast<int>(i), d.dist(t), path);
    }
  }
  best.searches = static_cast<std::int64_t>(g.terminals.size());
  best.settled = settled;
  return best;
}

AcrossCutResult shortest_across_cut(const SlicedGraph& g, KernelKind kind) {
  core::Profile* profile = core::active_profile();
  const auto t0 =
      profile ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point();
  AcrossCutResult r =
      kind == KernelKind::Fast ? shortest_across_cut_fast(g) : shortest_across_cut_reference(g);
  if (profile)
    profile->add_kernel_call(
        {.nodes = g.n_nodes(),
         .cut_points = static_cast<std::int32_t>(g.terminals.size()),
         .searches = r.searches,
         .settled = r.settled,
         .route = static_cast<std::int32_t>(r.route),
         .seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
  return r;
}

}  // namespace tailor::pd
