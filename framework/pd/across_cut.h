// The shortest-path-across-a-cut kernel behind the homotopic-cycle step
// (paper §2.3), A-moves and S-moves: a region is sliced along a path gamma;
// every interior vertex t of gamma gets a left and a right copy; the answer
// is the shortest path from a left copy to its own right copy, which closes
// into the shortest simple cycle of the region crossing gamma once.
//
// Two exact implementations share one interface: the paper's reference (one
// Dijkstra per cut point, each stopped when it reaches its target) and a fast
// one (docs/kernel.md): a two-thread meet-in-the-middle search from all left
// and all right copies, which on large regions with few cut points mostly
// settles the question at the cost of one bidirectional search; otherwise (for an open gamma the
// sliced region is a disk) the cycles of the two outermost cut points fence in a strip that holds
// an optimal cycle of every other cut point, searched with landmark bounds and A*. Both return the
// same length; the fast kernel's answer does not depend on the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::pd {

using mesh::Index;

enum class KernelKind { Reference, Fast };
KernelKind parse_kernel(const std::string& name);  // "reference" | "fast"
std::string kernel_name(KernelKind kind);

/// The sliced region as a weighted graph in CSR form.
struct SlicedGraph {
  std::vector<Index> offsets;  // node u's arcs: [offsets[u], offsets[u+1])
  std::vector<Index> arc_target;
  std::vector<double> arc_weight;
  std::vector<Index> node_vertex;  // mesh vertex of each node
  /// (left copy, right copy) for each interior vertex of gamma, in order.
  std::vector<std::pair<Index, Index>> terminals;
  /// Whether gamma is a closed loop (S-moves) rather than a wall-to-wall path.
  bool closed = false;
  // Arc order (the fast kernel reads sides of paths from it): each node's
  // arcs follow the counter-clockwise rotation around its vertex. A left copy
  // lists its arcs from gamma's next vertex round to the previous one, a
  // right copy from the previous round to the next, so the cut itself lies
  // between a copy's last arc and its first. Arc weights are symmetric.
  Index n_nodes() const { return static_cast<Index>(node_vertex.size()); }
};

/// Builds the sliced graph. Open gamma = (a0, t1, ..., tk, b0): a0 and b0
/// are wall vertices (not free), t1..tk are free and are the cut points.
/// Closed gamma (a cycle, used by S-moves): every vertex is a cut point. The
/// graph holds the free vertices connected to the first cut point, with the
/// cut points doubled. `is_free(v)` says whether a vertex may be used;
/// `weight(a, b)` gives positive edge weights (called with a < b, so the
/// graph is symmetric even for a criterion that is not).
/// \pre every free vertex is an interior vertex of `mesh`.
SlicedGraph build_sliced_graph(const mesh::TriangleMesh& mesh, const std::vector<Index>& gamma,
                               const std::function<bool(Index)>& is_free,
                               const std::function<double(Index, Index)>& weight,
                               bool closed = false);

/// Which way the fast kernel went (see across_cut_fast.cpp); for tests and
/// benchmarks.
enum class FastRoute {
  None,           // the reference kernel, or no cut point
  Single,         // one cut point: one bidirectional search
  Meet,           // the meet stage found the answer
  MeetThenStrip,  // the meet stage did not settle it; the strip did
  Strip,          // many cut points: the strip directly
  Closed,         // closed gamma
};

struct AcrossCutResult {
  bool found = false;
  double length = 0;
  std::vector<Index> cycle;   // mesh vertices, closed, first not repeated
  int terminal = -1;          // index into terminals of the winning pair
  std::int64_t searches = 0;  // searches started
  std::int64_t settled = 0;   // nodes settled over all searches
  FastRoute route = FastRoute::None;
};

AcrossCutResult shortest_across_cut(const SlicedGraph& graph, KernelKind kind);
AcrossCutResult shortest_across_cut_reference(const SlicedGraph& graph);
/// When the fast kernel tries the meet stage first (see docs/kernel.md); the
/// defaults come from tailor_kernel_regions: the stage pays on large regions
/// (where it settles most cases) and costs more than it saves on small ones.
/// For ablation studies and tests.
struct FastKernelOptions {
  int meet_max_cut_points = 24;  // with more cut points the strip alone is far ahead
  Index meet_min_nodes = 10000;  // smaller regions go straight to the strip
};

AcrossCutResult shortest_across_cut_fast(const SlicedGraph& graph,
                                         const FastKernelOptions& options = {});

}  // namespace tailor::pd
