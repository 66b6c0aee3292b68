// PD-graph construction and checks (see pd_graph.h).
#include "framework/pd/pd_graph.h"

#include <fmt/format.h>

#include "framework/core/error.h"

namespace tailor::pd {

int PdGraph::n_self_loops() const {
  int n = 0;
  for (const auto& e : edges) n += e.is_self_loop();
  return n;
}

std::string PdGraph::to_string() const {
  std::string s;
  for (std::size_t p = 0; p < nodes.size(); ++p) {
    s += fmt::format("{}P{}[", p ? " " : "", p);
    for (int k = 0; k < 3; ++k) {
      const BoundaryRef& r = nodes[p].slots[k];
      s += k ? " " : "";
      s += r.is_cycle() ? fmt::format("c{}{}", r.cycle, r.side > 0 ? '+' : '-')
                        : fmt::format("b{}", r.boundary);
    }
    s += "]";
  }
  return s;
}

PdGraph build_pd_graph(const std::vector<Pants>& pants, int n_cycles, int n_boundaries) {
  PdGraph g;
  g.nodes = pants;
  g.edges.assign(n_cycles, {});
  g.dangling.assign(n_boundaries, {});
  for (std::size_t p = 0; p < pants.size(); ++p)
    for (int k = 0; k < 3; ++k) {
      const BoundaryRef& r = pants[p].slots[k];
      const SlotRef at{static_cast<int>(p), k};
      SlotRef* target = nullptr;
      if (r.is_cycle() && r.cycle < n_cycles && (r.side == 1 || r.side == -1))
        target = r.side > 0 ? &g.edges[r.cycle].left : &g.edges[r.cycle].right;
      else if (!r.is_cycle() && r.boundary >= 0 && r.boundary < n_boundaries)
        target = &g.dangling[r.boundary];
      if (!target) throw AlgorithmError(fmt::format("PD-graph: pants {} slot {} is invalid", p, k));
      if (target->pants >= 0)
        throw AlgorithmError(
            fmt::format("PD-graph: pants {} slot {} repeats a boundary already used", p, k));
      *target = at;
    }
  for (int c = 0; c < n_cycles; ++c)
    if (g.edges[c].left.pants < 0 || g.edges[c].right.pants < 0)
      throw AlgorithmError(fmt::format("PD-graph: a side of cycle {} bounds no pants", c));
  for (int b = 0; b < n_boundaries; ++b)
    if (g.dangling[b].pants < 0)
      throw AlgorithmError(fmt::format("PD-graph: boundary {} bounds no pants", b));
  return g;
}

}  // namespace tailor::pd
