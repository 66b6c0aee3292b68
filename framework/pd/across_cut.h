// The shortest-path-across-a-cut kernel behind the homotopic-cycle step
// (paper §2.3), A-moves and S-moves: a region is sliced along a path gamma;
// every interior vertex t of gamma gets a left and a right copy; the answer
// is the shortest path from a left copy to its own right copy, which closes
// into the shortest simple cycle of the region crossing gamma once.
//
// Two exact implementations share one interface: the paper's reference (one
// full Dijkstra per vertex of gamma) and a fast one (bidirectional searches,
// pruned by the best cycle found so far, run in parallel with TBB). Both
// return the same length; ties are broken by the lower gamma index so the
// result is independent of the thread count.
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
  Index n_nodes() const { return static_cast<Index>(node_vertex.size()); }
};

/// Builds the sliced graph. Open gamma = (a0, t1, ..., tk, b0): a0 and b0
/// are wall vertices (not free), t1..tk are free and are the cut points.
/// Closed gamma (a cycle, used by S-moves): every vertex is a cut point. The
/// graph holds the free vertices connected to the first cut point, with the
/// cut points doubled. `is_free(v)` says whether a vertex may be used;
/// `weight(a, b)` gives positive edge weights.
/// \pre every free vertex is an interior vertex of `mesh`.
SlicedGraph build_sliced_graph(const mesh::TriangleMesh& mesh, const std::vector<Index>& gamma,
                               const std::function<bool(Index)>& is_free,
                               const std::function<double(Index, Index)>& weight,
                               bool closed = false);

struct AcrossCutResult {
  bool found = false;
  double length = 0;
  std::vector<Index> cycle;   // mesh vertices, closed, first not repeated
  int terminal = -1;          // index into terminals of the winning pair
  std::int64_t searches = 0;  // searches started
  std::int64_t settled = 0;   // nodes settled over all searches
};

AcrossCutResult shortest_across_cut(const SlicedGraph& graph, KernelKind kind);
AcrossCutResult shortest_across_cut_reference(const SlicedGraph& graph);
AcrossCutResult shortest_across_cut_fast(const SlicedGraph& graph);

}  // namespace tailor::pd
