// Multi-source Dijkstra between walls (see wall_paths.h).
#include "framework/pd/wall_paths.h"

#include <algorithm>

namespace tailor::pd {

std::vector<Index> shortest_wall_path(const LayeredMesh& lm, int level,
                                      const std::vector<Index>& sources,
                                      const std::function<bool(Index)>& is_free,
                                      const std::function<bool(Index)>& is_target,
                                      DijkstraBuffers& d, double* length) {
  const TriangleMesh& m = lm.level(level);
  d.reset(m.n_vertices());
  for (Index s : sources) d.relax(s, 0.0, mesh::kInvalid);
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
      d.relax(u, dv + lm.weight(level, v, u), v);
    });
  }
  std::vector<Index> path;
  if (reached == mesh::kInvalid) return path;
  if (length) *length = d.dist(reached);
  for (Index v = reached; v != mesh::kInvalid; v = d.pred(v)) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace tailor::pd
