// The initial pants decomposition (paper §2.2-2.3, Algorithm 1): a cut system
// of g non-separating cycles, then repeatedly the shortest cycle homotopic to
// w_i o w_j cut off with w_i and w_j as a pants, until three boundaries remain.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/criterion.h"
#include "framework/mesh/triangle_mesh.h"
#include "framework/pd/across_cut.h"
#include "framework/pd/arc_guide.h"
#include "framework/pd/cut_system.h"
#include "framework/pd/decomposition.h"

namespace tailor::pd {

enum class Pairing {
  Order,     // always the first two boundaries; the new cycle goes last (needed for consistency)
  Nearest,   // the pair minimising |w_i| + |w_j| + 2 d(w_i, w_j) (one search per step)
  Cheapest,  // the candidate pair whose new cycle is cheapest (one trace per candidate)
};
Pairing parse_pairing(const std::string& name);  // "order" | "nearest" | "cheapest"

struct InitialDecompositionOptions {
  KernelKind kernel = KernelKind::Fast;  // shortest-path-across-a-cut implementation
  Pairing pairing = Pairing::Nearest;
  /// With Pairing::Cheapest: each boundary is paired with at most this many
  /// nearest others (by connecting-path cost); 0 = all pairs.
  int pairing_candidates = 3;
  CutSystemOptions cut_system;  // tree-cotree roots
  /// Cut system given by the user (base vertex ids); empty = compute it.
  std::vector<std::vector<Index>> given_loops;
  /// given_loops is the cut system even when empty (a correspondence's
  /// loops): right for genus 0, refused on a surface of genus > 0.
  bool loops_given = false;
  /// Progress messages (one line each); may be empty.
  std::function<void(const std::string&)> progress;
  /// Called with every sliced region handed to the kernel (for tests that
  /// compare kernels and for benchmarks); may be empty.
  std::function<void(const SlicedGraph&)> on_sliced_graph;
  bool is_valid(std::string* why) const;
};

struct InitialDecompositionStats {
  std::int64_t kernel_searches = 0;
  std::int64_t kernel_settled = 0;
  int refinement_splits = 0;
};

/// Algorithm 1 in phases, so that several surfaces can be decomposed
/// consistently (paper §4.1): compute (or take) the cut system, renumber the
/// 2g+b initial boundaries to a correspondence, then cut the pants, choosing
/// pairs or replaying another surface's pairing sequence.
/// initial_decomposition() below runs the three phases in order.
class InitialDecomposer {
 public:
  /// \throw InvalidInput when the surface admits no pants decomposition or
  /// the options are invalid.
  InitialDecomposer(const mesh::TriangleMesh& mesh, const criteria::Criterion& criterion,
                    const InitialDecompositionOptions& options = {});
  ~InitialDecomposer();
  InitialDecomposer(const InitialDecomposer&) = delete;
  InitialDecomposer& operator=(const InitialDecomposer&) = delete;

  int genus() const;
  int boundaries() const;
  /// Phase 1: the g cut loops (given or computed), in base ids of positions().
  /// \throw InvalidInput for invalid given loops.
  const std::vector<std::vector<Index>>& compute_cut_system();
  /// The cut loops in their current order and direction.
  const std::vector<std::vector<Index>>& cut_loops() const;
  /// The original boundary loops in their current order (base ids).
  const std::vector<std::vector<Index>>& boundary_loops() const;
  /// Base positions: the input plus any vertices refinement added so far.
  const std::vector<Eigen::Vector3d>& positions() const;
  /// Phase 1b (optional): cut loop i becomes old loop loop_order[i] (reversed
  /// where reverse[i], which swaps its two sides), boundary i becomes old
  /// boundary boundary_order[i]. \throw InvalidInput for non-permutations.
  void reorder_initial_boundaries(const std::vector<int>& loop_order,
                                  const std::vector<bool>& reverse,
                                  const std::vector<int>& boundary_order);
  /// Phase 2: Algorithm 1 over W = (cut loop 0 left, right, loop 1 left, ...,
  /// boundary 0, ...); each step joins W[i], W[j] (i < j), removes them and
  /// appends the new cycle's far side. With `replay` empty the pairing option
  /// chooses (i, j); otherwise step k uses replay[k]. With `complete` false,
  /// `replay` is only a prefix (e.g. surgery pairs joined first) and the
  /// pairing option chooses the remaining steps. Returns the pairs used.
  /// `guides` (optional): per step, a guide for its connecting path (e.g.
  /// another surface's arcs() carried into this surface's frame; an empty
  /// guide or a step beyond the list is traced unguided). `cycle_guides`
  /// (optional): per step, a guide for the cycle itself (the other surface's
  /// cycles(), carried over): of the cycles of the class, one near it.
  /// \throw InvalidInput for a replay of the wrong length or with bad pairs.
  std::vector<std::pair<int, int>> cut_pants(const std::vector<std::pair<int, int>>& replay = {},
                                             bool complete = true,
                                             const std::vector<ArcGuide>* guides = nullptr,
                                             const std::vector<ArcGuide>* cycle_guides = nullptr);
  /// Per step of cut_pants: the path that connected the pair (positions).
  const std::vector<std::vector<Eigen::Vector3d>>& arcs() const;
  /// Per step of cut_pants: the cycle it traced (positions).
  const std::vector<std::vector<Eigen::Vector3d>>& traced_cycles() const;
  /// Phase 3: the decomposition (mesh, cycles, costs, pants, face labels).
  Decomposition finish(InitialDecompositionStats* stats = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Computes a pants decomposition of `mesh` (connected, manifold, oriented).
/// \throw InvalidInput when the surface admits no pants decomposition (sphere,
/// disk, annulus, torus) or the options / given loops are invalid.
Decomposition initial_decomposition(const mesh::TriangleMesh& mesh,
                                    const criteria::Criterion& criterion,
                                    const InitialDecompositionOptions& options = {},
                                    InitialDecompositionStats* stats = nullptr);

}  // namespace tailor::pd
