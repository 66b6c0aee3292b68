// The PD-graph (paper §2.1): a node per pants with three ordered boundary
// slots; each cycle is an edge joining the two slots on its two sides
// (a self-loop when both lie on the same pants, allowing an S-move; an edge
// between different pants allows an A-move); original boundaries are
// dangling slots.
#pragma once

#include <string>
#include <vector>

#include "framework/pd/decomposition.h"

namespace tailor::pd {

struct SlotRef {
  int pants = -1;
  int slot = -1;  // 0, 1, 2
};

struct PdGraphEdge {
  SlotRef left;   // the slot on the cycle's +1 side
  SlotRef right;  // the slot on the cycle's -1 side
  bool is_self_loop() const { return left.pants == right.pants; }
};

struct PdGraph {
  std::vector<Pants> nodes;
  std::vector<PdGraphEdge> edges;  // one per cycle
  std::vector<SlotRef> dangling;   // one per original boundary
  int n_self_loops() const;
  /// A compact text form, e.g. "P0[c0+ c0- c1+] P1[c1- b0 b1]".
  std::string to_string() const;
};

/// Builds the graph and checks it: every cycle side in exactly one slot,
/// every original boundary in exactly one slot.
/// \throw AlgorithmError otherwise.
PdGraph build_pd_graph(const std::vector<Pants>& pants, int n_cycles, int n_boundaries);

}  // namespace tailor::pd
