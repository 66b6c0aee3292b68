// Arcs a search may not take: the fence of the fast kernel's strip. A path
// from a left copy to a right copy splits the sliced disk in two; fencing it
// forbids the arcs that leave its nodes on one side, read off the
// counter-clockwise arc order of the sliced graph (see SlicedGraph).
#pragma once

#include <cstdint>
#include <vector>

#include "framework/core/error.h"
#include "framework/pd/across_cut.h"

namespace tailor::pd::detail {

// Arcs the searches of a strip may not take.
class ArcFilter {
 public:
  explicit ArcFilter(const SlicedGraph& g) : g_(g) {}
  bool active() const { return !forbidden_.empty(); }
  bool blocks(Index a) const { return !forbidden_.empty() && forbidden_[a] != 0; }

  /// Forbids the arcs leaving `path`'s nodes on its far side: the left of the
  /// walk from its first node to its last when `keep_right`, else the right.
  /// The path must run from a left copy to a right copy.
  void fence(const std::vector<Index>& path, bool keep_right) {
    if (forbidden_.empty()) forbidden_.assign(g_.arc_target.size(), 0);
    const std::size_t n = path.size();
    for (std::size_t j = 0; j < n; ++j) {
      const Index x = path[j], begin = g_.offsets[x], degree = g_.offsets[x + 1] - begin;
      // Rotation positions of the path's previous and next node at x. The ends
      // of the path are copies of cut points; the cut's direction there lies
      // between the copy's last arc and its first, written -0.5.
      const double p = j > 0 ? position(x, path[j - 1]) : -0.5;
      const double s = j + 1 < n ? position(x, path[j + 1]) : -0.5;
      // Facing s, counter-clockwise from s round to p is the left side.
      const double from = keep_right ? s : p, to = keep_right ? p : s;
      for (Index q = 0; q < degree; ++q)
        if (strictly_between(from, to, static_cast<double>(q))) forbidden_[begin + q] = 1;
    }
  }

  /// Whether a path uses only allowed arcs, in both directions.
  bool allows(const std::vector<Index>& path) const {
    if (forbidden_.empty()) return true;
    for (std::size_t j = 0; j + 1 < path.size(); ++j) {
      const Index a = path[j], b = path[j + 1];
      if (forbidden_[g_.offsets[a] + static_cast<Index>(position(a, b))] ||
          forbidden_[g_.offsets[b] + static_cast<Index>(position(b, a))])
        return false;
    }
    return true;
  }

 private:
  double position(Index x, Index u) const {
    for (Index a = g_.offsets[x]; a < g_.offsets[x + 1]; ++a)
      if (g_.arc_target[a] == u) return static_cast<double>(a - g_.offsets[x]);
    throw AlgorithmError("across-cut kernel: a path step is not an arc");
  }
  // q in the open cyclic interval (from, to) of rotation positions.
  static bool strictly_between(double from, double to, double q) {
    return from < to ? (from < q && q < to) : (q > from || q < to);
  }

  const SlicedGraph& g_;
  std::vector<std::uint8_t> forbidden_;
};

}  // namespace tailor::pd::detail
