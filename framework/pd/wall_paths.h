// Shortest paths between walls (boundary loops or marked vertex sets) through
// free vertices: the building block for the connecting paths of the
// homotopic-cycle construction and for gamma.
#pragma once

#include <algorithm>
#include <functional>
#include <vector>

#include "framework/pd/dijkstra.h"
#include "framework/pd/layered_mesh.h"

namespace tailor::pd {

/// Shortest path (s, f1, ..., fm, t) with s in `sources`, t with is_target(t),
/// and every fi free (is_free); m >= 1. Empty when no such path exists.
/// Weights are the criterion's at level `level` of `mesh`.
/// (A template so the predicates inline: this search runs on every trace.)
template <class IsFree, class IsTarget>
std::vector<Index> shortest_wall_path(const LayeredMesh& mesh, int level,
                                      const std::vector<Index>& sources, IsFree&& is_free,
                                      IsTarget&& is_target, DijkstraBuffers& buffers,
                                      double* length = nullptr);

/// The same with edge weights weight(a, b) (level ids) instead of the criterion's.
template <class IsFree, class IsTarget, class Weight>
std::vector<Index> shortest_wall_path_by(const TriangleMesh& m, const std::vector<Index>& sources,
                                         IsFree&& is_free, IsTarget&& is_target, Weight&& weight,
                                         DijkstraBuffers& d, double* length = nullptr) {
  d.reset(m.n_vertices());
  for (Index s : sources) d.relax(s, 0.0, mesh::kInvalid);  // sources: pred == kInvalid
  Index reached = mesh::kInvalid;
  for (Index v; (v = d.pop()) != mesh::kInvalid;) {
    d.settle(v);
    const bool source = d.pred(v) == mesh::kInvalid;
    if (!source && is_target(v)) {
      reached = v;
      break;
    }
    const double dv = d.dist(v);
    m.for_each_neighbor(v, [&](Index u) {
      if (d.settled(u)) return;
      const bool free = is_free(u);
      if (!free && (source || !is_target(u))) return;
      d.relax(u, dv + weight(v, u), v);
    });
  }
  std::vector<Index> path;
  if (reached == mesh::kInvalid) return path;
  if (length) *length = d.dist(reached);
  for (Index v = reached; v != mesh::kInvalid; v = d.pred(v)) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

template <class IsFree, class IsTarget>
std::vector<Index> shortest_wall_path(const LayeredMesh& lm, int level,
                                      const std::vector<Index>& sources, IsFree&& is_free,
                                      IsTarget&& is_target, DijkstraBuffers& d, double* length) {
  return shortest_wall_path_by(
      lm.level(level), sources, is_free, is_target,
      [&](Index a, Index b) { return lm.weight(level, a, b); }, d, length);
}

}  // namespace tailor::pd
