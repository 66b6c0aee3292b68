// The initial pants decomposition (paper §2.2-2.3, Algorithm 1): a cut system
// of g non-separating cycles, then repeatedly the shortest cycle homotopic to
// w_i o w_j cut off with w_i and w_j as a pants, until three boundaries remain.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "framework/core/criterion.h"
#include "framework/mesh/triangle_mesh.h"
#include "framework/pd/across_cut.h"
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

/// Computes a pants decomposition of `mesh` (connected, manifold, oriented).
/// \throw InvalidInput when the surface admits no pants decomposition (sphere,
/// disk, annulus, torus) or the options / given loops are invalid.
Decomposition initial_decomposition(const mesh::TriangleMesh& mesh,
                                    const criteria::Criterion& criterion,
                                    const InitialDecompositionOptions& options = {},
                                    InitialDecompositionStats* stats = nullptr);

}  // namespace tailor::pd
