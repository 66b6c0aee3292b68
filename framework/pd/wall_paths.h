// Shortest paths between walls (boundary loops or marked vertex sets) through
// free vertices: the building block for the connecting paths of the
// homotopic-cycle construction and for gamma.
#pragma once

#include <functional>
#include <vector>

#include "framework/pd/dijkstra.h"
#include "framework/pd/layered_mesh.h"

namespace tailor::pd {

/// Shortest path (s, f1, ..., fm, t) with s in `sources`, t with is_target(t),
/// and every fi free (is_free); m >= 1. Empty when no such path exists.
/// Weights are the criterion's at level `level` of `mesh`.
std::vector<Index> shortest_wall_path(const LayeredMesh& mesh, int level,
                                      const std::vector<Index>& sources,
                                      const std::function<bool(Index)>& is_free,
                                      const std::function<bool(Index)>& is_target,
                                      DijkstraBuffers& buffers, double* length = nullptr);

}  // namespace tailor::pd
