// The region machinery shared by the initial decomposition and the moves:
// identifying the boundary loops of a cut level (which cycle side or
// original boundary each is), and the shortest cycle homotopic to w_i o w_j
// inside a genus-0 region (paper §2.3), traced with the across-a-cut kernel.
#pragma once

#include <algorithm>
#include <functional>
#include <vector>

#include "framework/core/error.h"
#include "framework/pd/across_cut.h"
#include "framework/pd/arc_guide.h"
#include "framework/pd/decomposition.h"
#include "framework/pd/layered_mesh.h"

namespace tailor::pd {

/// Says which cycle side or original boundary a boundary loop of a cut level is.
class LoopIdentifier {
 public:
  LoopIdentifier(const std::vector<std::vector<Index>>& original_boundaries, Index n_base) {
    ensure(n_base);
    for (std::size_t k = 0; k < original_boundaries.size(); ++k)
      for (Index v : original_boundaries[k]) boundary_of_[v] = static_cast<int>(k);
  }
  void add_cycle(const std::vector<Index>& cycle) {
    const int c = static_cast<int>(cycles_.size());
    cycles_.push_back(cycle);
    for (std::size_t p = 0; p < cycle.size(); ++p) {
      ensure(cycle[p] + 1);
      cycle_of_[cycle[p]] = c;
      pos_[cycle[p]] = static_cast<int>(p);
    }
  }
  /// Reverses cycle c's direction (its +1 and -1 sides swap).
  void reverse_cycle(int c) {
    std::vector<Index>& cyc = cycles_[c];
    std::reverse(cyc.begin(), cyc.end());
    for (std::size_t p = 0; p < cyc.size(); ++p) pos_[cyc[p]] = static_cast<int>(p);
  }
  const std::vector<std::vector<Index>>& cycles() const { return cycles_; }
  /// Vertex `copy` is the other side's copy of cycle vertex `same` (a mesh
  /// cut open along a cycle in its base): it identifies as `same`.
  void add_alias(Index copy, Index same) {
    if (static_cast<Index>(alias_.size()) <= copy) alias_.resize(copy + 1, -1);
    alias_[copy] = same;
  }
  /// Identifies a loop given by base ids of two consecutive vertices.
  BoundaryRef identify(Index b0, Index b1) const {
    b0 = resolve(b0);
    b1 = resolve(b1);
    BoundaryRef r;
    if (b0 < static_cast<Index>(boundary_of_.size()) && boundary_of_[b0] >= 0) {
      r.boundary = boundary_of_[b0];
      return r;
    }
    if (b0 >= static_cast<Index>(cycle_of_.size()) || cycle_of_[b0] < 0) return r;  // unknown
    const int c = cycle_of_[b0];
    const auto& cyc = cycles_[c];
    const std::size_t n = cyc.size(), p = static_cast<std::size_t>(pos_[b0]);
    r.cycle = c;
    if (cyc[(p + 1) % n] == b1)
      r.side = +1;
    else if (cyc[(p + n - 1) % n] == b1)
      r.side = -1;
    else
      throw AlgorithmError("loop identification: boundary loop does not follow its cycle");
    return r;
  }

 private:
  void ensure(Index n) {
    if (static_cast<Index>(cycle_of_.size()) < n) {
      cycle_of_.resize(n, -1);
      pos_.resize(n, -1);
      boundary_of_.resize(n, -1);
    }
  }
  Index resolve(Index v) const {
    return v >= 0 && v < static_cast<Index>(alias_.size()) && alias_[v] >= 0 ? alias_[v] : v;
  }
  std::vector<int> cycle_of_, pos_, boundary_of_;
  std::vector<Index> alias_;
  std::vector<std::vector<Index>> cycles_;
};

struct LevelLoop {
  std::vector<Index> vertices;  // level ids, in boundary-halfedge order
  BoundaryRef ref;
  int component = -1;
};

/// The pants index of every face, from a level 1 cut along all cycles:
/// each patch's boundary loops must be exactly one recorded pants' slots.
/// \throw AlgorithmError otherwise.
std::vector<int> label_patches_from_cut(const std::vector<Pants>& pants, const LayeredMesh& lm,
                                        const LoopIdentifier& id);

/// The boundary loops of a level with their identity and face component.
std::vector<LevelLoop> loops_of_level(const LayeredMesh& lm, int level, const LoopIdentifier& id,
                                      const std::vector<int>& face_comp);

struct TraceResult {
  std::vector<Index> cycle;  // level-1 ids
  double length = 0;
  std::int64_t searches = 0, settled = 0;
  int splits = 0;  // refinement splits made for the connecting paths
  /// The path that connected w_i to w_j (positions, from w_i's side): what
  /// another surface's trace of the corresponding cycle follows as its guide.
  std::vector<Eigen::Vector3d> arc;
  /// The cycle's positions: the other surface's `cycle_guide`.
  std::vector<Eigen::Vector3d> cycle_points;
};

/// Shortest cycle homotopic to w_i o w_j inside the region of level 1
/// bounded by `region_loops` (level-1 vertex lists; the region has genus 0
/// and at least 3 boundaries), via paper §2.3: connect w_i and w_j by a
/// shortest path, the other boundaries by a tree of shortest paths, cut them
/// open (an annulus, refined so its boundary is a full subcomplex), connect
/// its two sides by gamma and take the shortest path across gamma. Expects
/// exactly two levels; leaves two levels (refined). `on_graph` (optional) is
/// called with the sliced region before the kernel runs.
/// The region's faces are traced in a mesh of their own and the splits
/// replayed on `lm`, so the cost follows the region's size; the cycle and the
/// splits are the same as when tracing on the whole mesh. With a `guide`
/// (non-empty), the connecting path of w_i and w_j follows it (arc_guide.h);
/// with a `cycle_guide`, the cycle's search pays the guide's factor too, so
/// that of the cycles of that class it takes one near the guide (another
/// surface's corresponding cycle) when the class has several about as
/// cheap: the minima criterion's meridians beside either neck of a chain's
/// middle torus.
TraceResult trace_homotopic_cycle(LayeredMesh& lm,
                                  const std::vector<std::vector<Index>>& region_loops, int i, int j,
                                  KernelKind kernel,
                                  const std::function<void(const SlicedGraph&)>& on_graph = {},
                                  const ArcGuide* guide = nullptr,
                                  const ArcGuide* cycle_guide = nullptr);

/// Whether trace_homotopic_cycle and apply_move work on copies of their
/// regions (the default) or on the whole mesh (the earlier way; for the
/// benchmarks that compare the two in one run, and the test that they give
/// the same results). Process-wide.
void set_region_tracing(bool on);
bool region_tracing();

}  // namespace tailor::pd
