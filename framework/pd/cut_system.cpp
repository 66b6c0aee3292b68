// Cut system computation (see cut_system.h).
//
// Why tree-cotree works here: for a spanning tree T of a closed surface and a
// non-tree edge e, the fundamental cycle loop(e) separates the surface iff
// the dual edge e* is a bridge of the dual graph restricted to non-tree edges
// (the faces on one side are joined to the rest only through e). Capping the
// boundaries with cones makes the cut surface closed without changing which
// loops separate it. Loops are closed in the shortest-path tree of the free
// (interior) vertices only, so they never touch a boundary.
#include "framework/pd/cut_system.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <Eigen/Geometry>

#include "framework/core/error.h"
#include "framework/core/profile.h"
#include "framework/io/json_file.h"
#include "framework/mesh/polyline.h"
#include "framework/pd/dijkstra.h"
#include "framework/pd/wall_paths.h"
#include "framework/topology/topology.h"

namespace tailor::pd {
namespace {

struct CappedMesh {
  TriangleMesh mesh;
  Index n_original = 0;  // vertices >= this are cone apexes
};

CappedMesh cap_boundaries(const TriangleMesh& m) {
  std::vector<Eigen::Vector3d> positions = m.positions();
  std::vector<std::array<Index, 3>> tris = m.triangles();
  for (const auto& loop : topology::boundary_loops(m)) {
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    for (Index v : loop) center += m.position(v);
    const Index cone = static_cast<Index>(positions.size());
    positions.push_back(center / static_cast<double>(loop.size()));
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Index a = loop[i], b = loop[(i + 1) % loop.size()];
      tris.push_back({b, a, cone});  // boundary halfedge a->b is matched by b->a
    }
  }
  CappedMesh c;
  c.n_original = m.n_vertices();
  c.mesh = TriangleMesh(std::move(positions), std::move(tris));
  return c;
}

// Work arrays of the per-root loop search, kept across roots and handles:
// allocating them afresh cost as much in page faults as the search itself.
struct LoopWorkspace {
  std::vector<Index> parent, settled_order, queue;
  std::vector<std::pair<Index, Index>> dual_edges;
  std::vector<Index> dual_halfedge;
  // find_bridges
  std::vector<Index> deg, fill, disc, low;
  std::vector<std::pair<Index, Index>> adj;
  std::vector<char> bridge;
  struct Frame {
    Index node, parent_edge, next;
  };
  std::vector<Frame> stack;
};

// Bridges of an undirected multigraph (iterative Tarjan; edges by id), in
// ws.bridge.
const std::vector<char>& find_bridges(Index n_nodes,
                                      const std::vector<std::pair<Index, Index>>& edges,
                                      LoopWorkspace& ws) {
  auto& deg = ws.deg;
  deg.assign(n_nodes + 1, 0);
  for (const auto& [a, b] : edges) {
    ++deg[a + 1];
    ++deg[b + 1];
  }
  for (Index i = 0; i < n_nodes; ++i) deg[i + 1] += deg[i];
  auto& adj = ws.adj;  // (neighbour, edge id)
  adj.resize(deg[n_nodes]);
  ws.fill.assign(deg.begin(), deg.end() - 1);
  for (Index e = 0; e < static_cast<Index>(edges.size()); ++e) {
    adj[ws.fill[edges[e].first]++] = {edges[e].second, e};
    adj[ws.fill[edges[e].second]++] = {edges[e].first, e};
  }
  auto& bridge = ws.bridge;
  bridge.assign(edges.size(), 0);
  auto &disc = ws.disc, &low = ws.low;
  disc.assign(n_nodes, -1);
  low.assign(n_nodes, 0);
  auto& stack = ws.stack;
  stack.clear();
  Index time = 0;
  for (Index root = 0; root < n_nodes; ++root) {
    if (disc[root] >= 0) continue;
    disc[root] = low[root] = time++;
    stack.push_back({root, -1, deg[root]});
    while (!stack.empty()) {
      LoopWorkspace::Frame& fr = stack.back();
      if (fr.next < deg[fr.node + 1]) {
        const auto [u, e] = adj[fr.next++];
        if (e == fr.parent_edge) continue;
        if (disc[u] < 0) {
          disc[u] = low[u] = time++;
          stack.push_back({u, e, deg[u]});
        } else {
          low[fr.node] = std::min(low[fr.node], disc[u]);
        }
      } else {
        const Index v = fr.node, pe = fr.parent_edge;
        stack.pop_back();
        if (!stack.empty()) {
          const Index p = stack.back().node;
          low[p] = std::min(low[p], low[v]);
          if (low[v] > disc[p]) bridge[pe] = 1;
        }
      }
    }
  }
  return bridge;
}

// The free (interior, non-cone) vertices of the capped mesh as a weighted
// graph in CSR form, neighbours in for_each_neighbor order: built once per
// handle, so the criterion is asked once per edge, not once per root.
struct FreeGraph {
  std::vector<Index> offsets, target;
  std::vector<double> weight;
};

FreeGraph build_free_graph(const LayeredMesh& lm, const CappedMesh& cm,
                           const std::vector<char>* allowed,
                           const std::vector<double>* factor = nullptr) {
  const TriangleMesh& m = cm.mesh;
  const TriangleMesh& top = lm.top();
  const int level = lm.n_levels() - 1;
  auto is_free = [&](Index v) {
    return v < cm.n_original && !top.is_boundary_vertex(v) && (!allowed || (*allowed)[v]);
  };
  FreeGraph fg;
  fg.offsets.assign(m.n_vertices() + 1, 0);
  for (Index v = 0; v < m.n_vertices(); ++v) {
    if (is_free(v))
      m.for_each_neighbor(v, [&](Index u) {
        if (!is_free(u)) return;
        fg.target.push_back(u);
        fg.weight.push_back(lm.weight(level, v, u) *
                            (factor ? 0.5 * ((*factor)[v] + (*factor)[u]) : 1.0));
      });
    fg.offsets[v + 1] = static_cast<Index>(fg.target.size());
  }
  return fg;
}

struct LoopCandidate {
  double length = DijkstraBuffers::kInf;
  std::vector<Index> cycle;
};

// Best non-separating tree-cotree loop rooted at r. `bound` prunes the
// search (a loop through r shorter than bound stays within bound/2 of r).
LoopCandidate best_loop_from_root(const LayeredMesh& lm, const CappedMesh& cm, const FreeGraph& fg,
                                  Index root, double bound, DijkstraBuffers& d, LoopWorkspace& ws,
                                  std::vector<double>* dist_out, const std::vector<char>* allowed) {
  const TriangleMesh& m = cm.mesh;
  const int level = lm.n_levels() - 1;
  const TriangleMesh& top = lm.top();
  auto is_free = [&](Index v) {
    return v < cm.n_original && !top.is_boundary_vertex(v) && (!allowed || (*allowed)[v]);
  };
  const Index n = m.n_vertices();
  d.reset(n);
  d.relax(root, 0.0, mesh::kInvalid);
  std::vector<Index>& parent = ws.parent;
  parent.assign(n, -2);  // -2: not in tree yet
  std::vector<Index>& settled_order = ws.settled_order;
  settled_order.clear();
  for (Index v; (v = d.pop()) != mesh::kInvalid;) {
    const double dv = d.dist(v);
    // Stop before settling: a settled vertex must have its tree parent, or
    // a loop through it would be closed along a path the tree does not hold.
    if (dv > bound / 2 && !dist_out) break;
    d.settle(v);
    parent[v] = d.pred(v);
    settled_order.push_back(v);
    for (Index a = fg.offsets[v]; a < fg.offsets[v + 1]; ++a) {
      const Index u = fg.target[a];
      if (!d.settled(u)) d.relax(u, dv + fg.weight[a], v);
    }
  }
  if (dist_out) {
    dist_out->assign(n, DijkstraBuffers::kInf);
    for (Index v : settled_order) (*dist_out)[v] = d.dist(v);
  }
  // Extend to a spanning tree by BFS over all edges (non-free vertices and
  // unsettled free ones hang below the shortest-path tree).
  std::vector<Index>& queue = ws.queue;
  queue.assign(settled_order.begin(), settled_order.end());
  for (std::size_t qi = 0; qi < queue.size(); ++qi) {
    const Index v = queue[qi];
    m.for_each_neighbor(v, [&](Index u) {
      if (parent[u] == -2) {
        parent[u] = v;
        queue.push_back(u);
      }
    });
  }
  // Dual graph of non-tree edges.
  auto& dual_edges = ws.dual_edges;
  auto& dual_halfedge = ws.dual_halfedge;
  dual_edges.clear();
  dual_halfedge.clear();
  for (Index h = 0; h < m.n_halfedges(); ++h) {
    const Index o = m.opposite(h);
    if (o < h) continue;
    const Index a = m.tail(h), b = m.head(h);
    if (parent[a] == b || parent[b] == a) continue;
    dual_edges.push_back({TriangleMesh::face(h), TriangleMesh::face(o)});
    dual_halfedge.push_back(h);
  }
  const std::vector<char>& bridge = find_bridges(m.n_faces(), dual_edges, ws);
  LoopCandidate best;
  Index best_a = mesh::kInvalid, best_b = mesh::kInvalid;
  for (std::size_t e = 0; e < dual_edges.size(); ++e) {
    if (bridge[e]) continue;
    const Index h = dual_halfedge[e];
    const Index a = m.tail(h), b = m.head(h);
    if (!d.settled(a) || !d.settled(b) || !is_free(a) || !is_free(b)) continue;
    const double len = d.dist(a) + d.dist(b) + lm.weight(level, a, b);
    if (len < best.length ||
        (len == best.length && std::minmax(a, b) < std::minmax(best_a, best_b))) {
      best.length = len;
      best_a = a;
      best_b = b;
    }
  }
  if (best_a == mesh::kInvalid) return best;
  // Loop: a -> LCA <- b, closed by edge (b, a).
  std::vector<Index> pa, pb;
  for (Index v = best_a; v != mesh::kInvalid; v = d.pred(v)) pa.push_back(v);
  for (Index v = best_b; v != mesh::kInvalid; v = d.pred(v)) pb.push_back(v);
  while (pa.size() >= 2 && pb.size() >= 2 && pa[pa.size() - 2] == pb[pb.size() - 2]) {
    pa.pop_back();
    pb.pop_back();
  }
  // Now pa.back() == pb.back() == LCA.
  std::vector<Index> cycle(pa.begin(), pa.end());
  for (auto it = pb.rbegin() + 1; it != pb.rend(); ++it) cycle.push_back(*it);
  best.cycle = std::move(cycle);
  return best;
}

bool is_connected_after_cut(const TriangleMesh& m,
                            const std::vector<std::pair<Index, Index>>& edges) {
  CutResult c = cut_along_edges(m, edges);
  int count = 0;
  face_components(c.mesh, &count);
  return count == 1;
}

}  // namespace

int refine_boundary_full(LayeredMesh& lm) {
  const core::ScopedTimer timer("refine_boundary");
  return lm.make_walls_full([](Index) { return false; }, [](Index, Index) { return false; },
                            [](Index) { return true; });
}

int refine_boundary_full(LayeredMesh& lm, const std::vector<int>& face_component, int component) {
  const core::ScopedTimer timer("refine_boundary");
  // Faces appended by splits belong to the region being refined.
  const Index n_known = static_cast<Index>(face_component.size());
  return lm.make_walls_full(
      [](Index) { return false; }, [](Index, Index) { return false; },
      [&](Index f) { return f >= n_known || face_component[f] == component; });
}

namespace {

// The loop of every root (farthest-point samples), shortest first; with
// roots = 0 (every vertex) only the shortest of all.
std::vector<LoopCandidate> nonseparating_cycle_candidates(const LayeredMesh& lm,
                                                          const CutSystemOptions& options) {
  const TriangleMesh& top = lm.top();
  const CappedMesh cm = cap_boundaries(top);
  std::vector<Index> free_vertices;
  for (Index v = 0; v < top.n_vertices(); ++v)
    if (!top.is_boundary_vertex(v)) free_vertices.push_back(v);
  if (free_vertices.empty()) return {};
  const FreeGraph fg = build_free_graph(lm, cm, nullptr);
  if (options.roots <= 0) {
    // Every free vertex a root, each search pruned at half the best loop so far.
    DijkstraBuffers d;
    LoopWorkspace ws;
    LoopCandidate best;
    for (Index root : free_vertices) {
      LoopCandidate c = best_loop_from_root(lm, cm, fg, root, best.length, d, ws, nullptr, nullptr);
      if (c.length < best.length) best = std::move(c);
    }
    return best.cycle.empty() ? std::vector<LoopCandidate>{} : std::vector<LoopCandidate>{best};
  }
  // Farthest-point sampling of roots: each root's search updates the
  // nearest-root distance of every vertex and stops where it does not lower
  // it (exact: distances are 1-Lipschitz), so the sampling costs about one
  // search in all; the next root maximises the distance.
  const int n_roots = std::min<int>(options.roots, free_vertices.size());
  std::vector<Index> roots = {free_vertices.front()};
  {
    std::vector<double> nearest(cm.mesh.n_vertices(), DijkstraBuffers::kInf);
    DijkstraBuffers d;
    while (static_cast<int>(roots.size()) < n_roots) {
      d.reset(cm.mesh.n_vertices());
      d.relax(roots.back(), 0.0, mesh::kInvalid);
      nearest[roots.back()] = 0.0;
      for (Index v; (v = d.pop()) != mesh::kInvalid;) {
        d.settle(v);
        const double dv = d.dist(v);
        for (Index a = fg.offsets[v]; a < fg.offsets[v + 1]; ++a) {
          const Index u = fg.target[a];
          const double du = dv + fg.weight[a];
          if (!d.settled(u) && du < nearest[u] && d.relax(u, du, v)) nearest[u] = du;
        }
      }
      Index far = mesh::kInvalid;
      double far_d = -1;
      for (Index v : free_vertices)
        if (nearest[v] > far_d && nearest[v] < DijkstraBuffers::kInf) {
          far_d = nearest[v];
          far = v;
        }
      if (far == mesh::kInvalid || far_d <= 0) break;
      roots.push_back(far);
    }
  }
  // Each root's shortest non-separating loop, in parallel (a whole-mesh
  // tree-cotree each); the same at any thread count.
  std::vector<LoopCandidate> per_root(roots.size());
  tbb::parallel_for(std::size_t(0), roots.size(), [&](std::size_t k) {
    DijkstraBuffers d;
    LoopWorkspace ws;
    per_root[k] =
        best_loop_from_root(lm, cm, fg, roots[k], DijkstraBuffers::kInf, d, ws, nullptr, nullptr);
  });
  std::vector<LoopCandidate> found;
  for (auto& c : per_root)
    if (c.cycle.size() >= 3) found.push_back(std::move(c));
  if (found.empty()) return found;
  // Shortest first; among loops equally short up to rounding (a symmetric
  // surface), the earliest root's, so the order does not hang on the last bit.
  double shortest = DijkstraBuffers::kInf;
  for (const auto& c : found) shortest = std::min(shortest, c.length);
  const auto first = std::find_if(found.begin(), found.end(), [&](const LoopCandidate& c) {
    return c.length <= shortest * (1 + 1e-9);
  });
  std::rotate(found.begin(), first, first + 1);
  std::stable_sort(
      found.begin() + 1, found.end(),
      [](const LoopCandidate& x, const LoopCandidate& y) { return x.length < y.length; });
  return found;
}

}  // namespace

std::vector<Index> shortest_nonseparating_cycle(const LayeredMesh& lm,
                                                const CutSystemOptions& options) {
  auto candidates = nonseparating_cycle_candidates(lm, options);
  return candidates.empty() ? std::vector<Index>{} : std::move(candidates.front().cycle);
}

namespace {

std::vector<Index> restricted_cycle(const LayeredMesh& lm, const CutSystemOptions& options,
                                    const std::vector<char>& allowed,
                                    const std::vector<Index>& roots,
                                    const std::vector<double>* factor) {
  const TriangleMesh& top = lm.top();
  const CappedMesh cm = cap_boundaries(top);
  DijkstraBuffers d;
  LoopWorkspace ws;
  const FreeGraph fg = build_free_graph(lm, cm, &allowed, factor);
  LoopCandidate best;
  for (Index root : roots) {
    if (root < 0 || root >= top.n_vertices() || !allowed[root] || top.is_boundary_vertex(root))
      continue;
    LoopCandidate c = best_loop_from_root(lm, cm, fg, root, best.length, d, ws, nullptr, &allowed);
    if (c.length < best.length) best = std::move(c);
  }
  (void)options;
  return best.cycle;
}

}  // namespace

std::vector<Index> shortest_nonseparating_cycle(const LayeredMesh& lm,
                                                const CutSystemOptions& options,
                                                const std::vector<char>& allowed,
                                                const std::vector<Index>& roots) {
  const TriangleMesh& top = lm.top();
  if (roots.empty()) {
    // Farthest-point roots are not restricted; the tube is: pick the first
    // allowed free vertex as the only root.
    for (Index v = 0; v < top.n_vertices(); ++v)
      if (allowed[v] && !top.is_boundary_vertex(v))
        return shortest_nonseparating_cycle(lm, options, allowed, {v});
    return {};
  }
  return restricted_cycle(lm, options, allowed, roots, nullptr);
}

namespace {

// The cycle of the top level that follows `guide`: the shortest
// non-separating cycle among the free vertices within a tube around it,
// widening the tube until one exists. Empty when none does even at 8x.
// The closed edge path through the trace vertices in order: shortest paths
// between consecutive ones through free vertices within `radius` of the
// trace (geodesic distance `geo`), with the detours where a path steps back
// over the last ones erased, so no vertex repeats. Empty when two
// consecutive trace vertices are not connected there.
std::vector<Index> closed_trace_walk(const TriangleMesh& top, const std::vector<Index>& trace,
                                     const std::vector<double>& geo, double radius) {
  const std::vector<Eigen::Vector3d>& pos = top.positions();
  DijkstraBuffers d;
  std::vector<char> seen(top.n_vertices(), 0);
  std::vector<Index> walk;
  for (std::size_t k = 0; k < trace.size(); ++k) {
    const Index s = trace[k], t = trace[(k + 1) % trace.size()];
    if (s == mesh::kInvalid || t == mesh::kInvalid) return {};
    if (s == t) continue;
    const std::vector<Index> path = shortest_wall_path_by(
        top, {s}, [&](Index v) { return !top.is_boundary_vertex(v) && geo[v] <= radius; },
        [&](Index v) { return v == t; }, [&](Index a, Index b) { return (pos[a] - pos[b]).norm(); },
        d);
    if (path.empty()) return {};
    for (std::size_t i = 1; i < path.size(); ++i) {  // s itself ends the previous piece
      const Index v = path[i];
      if (seen[v]) {
        while (!walk.empty() && walk.back() != v) seen[walk.back()] = 0, walk.pop_back();
        continue;
      }
      seen[v] = 1;
      walk.push_back(v);
    }
  }
  return walk;
}

std::vector<Index> guided_cycle(const LayeredMesh& lm, const CutSystemOptions& options,
                                const std::vector<Eigen::Vector3d>& guide) {
  const TriangleMesh& top = lm.top();
  const Index n = top.n_vertices();
  const double length = mesh::closed_polyline_length(guide);
  if (guide.size() < 3 || !(length > 0)) return {};
  // The guide's trace on this mesh: the vertex nearest each guide point
  // (data-parallel over vertices), then geodesic distances from that trace.
  // Geodesic, not Euclidean: a Euclidean tube would also take in parts of
  // the surface that are near in space but far along it (across a hole).
  const std::vector<Eigen::Vector3d>& pos = top.positions();
  std::vector<Index> trace(guide.size(), mesh::kInvalid);
  for (std::size_t k = 0; k < guide.size(); ++k) {
    double best = std::numeric_limits<double>::infinity();
    Index best_v = mesh::kInvalid;
#pragma omp parallel
    {
      double local = std::numeric_limits<double>::infinity();
      Index local_v = mesh::kInvalid;
#pragma omp for schedule(static) nowait
      for (long long v = 0; v < static_cast<long long>(n); ++v) {
        if (top.is_boundary_vertex(static_cast<Index>(v))) continue;
        const double d = (pos[v] - guide[k]).squaredNorm();
        if (d < local || (d == local && static_cast<Index>(v) < local_v)) {
          local = d;
          local_v = static_cast<Index>(v);
        }
      }
#pragma omp critical
      if (local < best || (local == best && local_v < best_v)) {
        best = local;
        best_v = local_v;
      }
    }
    trace[k] = best_v;
  }
  std::vector<double> geo(n, std::numeric_limits<double>::infinity());
  {
    DijkstraBuffers d;
    d.reset(n);
    for (Index v : trace)
      if (v != mesh::kInvalid) d.relax(v, 0.0, mesh::kInvalid);
    for (Index v; (v = d.pop()) != mesh::kInvalid;) {
      d.settle(v);
      geo[v] = d.dist(v);
      if (geo[v] > length) break;  // no tube is wider than the guide is long
      top.for_each_neighbor(v, [&](Index u) {
        if (!d.settled(u) && !top.is_boundary_vertex(u))
          d.relax(u, geo[v] + (pos[u] - pos[v]).norm(), v);
      });
    }
  }
  // Roots: the trace vertices at evenly spaced guide points.
  const int n_roots = std::max(1, options.roots <= 0 ? 8 : options.roots);
  std::vector<Index> roots;
  for (int r = 0; r < n_roots; ++r) {
    const Index v = trace[(guide.size() * r) / n_roots];
    if (v != mesh::kInvalid) roots.push_back(v);
  }
  const Eigen::Vector3d guide_area = mesh::closed_polyline_vector_area(guide);
  // Widen the tube until a cycle winds around the guide's axis (|cos| of
  // the vector areas >= 0.7); edges are dearer away from the guide, so the
  // cycle hugs it. Without such a cycle, the best-agreeing one found.
  // The tube starts a few edges wide (so it holds only cycles parallel to
  // the guide: a wide tube around a long loop would also hold the short
  // loops around the handle's cross-section) and doubles up to the guide's length.
  double edge_sum = 0;
  std::size_t edges = 0;
  for (Index v = 0; v < n; v += std::max<Index>(1, n / 2000))
    top.for_each_neighbor(v, [&](Index u) {
      edge_sum += (pos[u] - pos[v]).norm();
      ++edges;
    });
  const double start = options.guide_radius * (edges ? edge_sum / edges : length / guide.size());
  std::vector<Index> best;
  double best_agreement = -1;
  for (double radius = start; radius <= std::max(start, length); radius *= 2) {
    std::vector<char> allowed(n, 0);
    std::vector<double> factor(n, 1.0);
    for (Index v = 0; v < n; ++v) {
      allowed[v] = geo[v] <= radius;
      factor[v] = 1.0 + 4.0 * options.guide_strength * geo[v] * geo[v] / (radius * radius);
    }
    std::vector<Index> cycle = restricted_cycle(lm, options, allowed, roots, &factor);
    if (cycle.size() < 3) continue;
    std::vector<Eigen::Vector3d> pts;
    for (Index v : cycle) pts.push_back(pos[v]);
    const Eigen::Vector3d a = mesh::closed_polyline_vector_area(pts);
    const double denom = a.norm() * guide_area.norm();
    const double agreement = denom > 0 ? std::abs(a.dot(guide_area)) / denom : 0.0;
    if (agreement > best_agreement) {
      best_agreement = agreement;
      best = std::move(cycle);
    }
    if (best_agreement >= 0.7) break;
  }
  if (best_agreement >= 0.7) return best;
  // No cycle in any tube winds like the guide. A thin guide (there and back
  // along a narrow part) has a vector area of no definite direction, and
  // when it runs through a thin handle every tube around it holds that
  // handle's short meridian, the shortest non-separating cycle there
  // (hand_868_holes2 against its own subdivision: 4.9 long against a guide
  // of 94). Then the guide's own trace, closed into an edge path (shortest
  // paths inside the narrowest tube between consecutive trace vertices, with
  // detours erased), is the loop, if it is non-separating and still runs
  // along the whole guide: it is in the guide's class by construction. It is
  // not tightened (the search's moves shorten it if that pays).
  const std::vector<Index> walk = closed_trace_walk(top, trace, geo, start);
  if (walk.size() < 3) return best;
  if (!is_connected_after_cut(top, edges_of(walk, true))) return best;
  // It must still run along the whole guide (the erasure may have cut a
  // strand of a thin guide short).
  double cover = 0;
  for (const Eigen::Vector3d& g : guide) {
    double best2 = std::numeric_limits<double>::infinity();
    for (Index v : walk) best2 = std::min(best2, (pos[v] - g).squaredNorm());
    cover += std::sqrt(best2);
  }
  cover /= static_cast<double>(guide.size());
  if (!(cover <= start)) return best;
  return walk;
}

}  // namespace

// A round takes further loops up to this factor of its shortest one.
constexpr double kRoundSlack = 1.5;
// A round samples `roots` roots for each cycle still to find, up to this many
// cycles: the roots then land near most uncut handles, so the round's loops
// are short ones (genus 64: cut loops 2026 -> 407, near the 64 meridians'
// 401) and many are taken at once.
constexpr int kRoundCycles = 24;

std::vector<std::vector<Index>> compute_cut_system(LayeredMesh& lm, int genus,
                                                   const CutSystemOptions& options) {
  std::vector<std::vector<Index>> cycles;
  if (!options.guides.empty() && static_cast<int>(options.guides.size()) != genus)
    throw InvalidInput(
        fmt::format("cut system: {} guides for {} cycles", options.guides.size(), genus));
  if (!(options.guide_radius > 0) || !std::isfinite(options.guide_radius))
    throw InvalidInput("cut system: the guide radius must be a positive number of edge lengths");
  if (!(options.guide_strength > 0) || !std::isfinite(options.guide_strength))
    throw InvalidInput("cut system: the guide strength must be a positive number");
  if (lm.n_levels() == 1) {
    lm.push_cut({});
  }
  refine_boundary_full(lm);
  while (static_cast<int>(cycles.size()) < genus) {
    const int i = static_cast<int>(cycles.size());
    // This round's cycles: the shortest; then, unguided with sampled roots,
    // every other root's loop that is disjoint from and not adjacent to the
    // ones taken, as long as all of them together leave the surface
    // connected. Those loops are still the shortest through their roots
    // after the first cut (it is elsewhere), so a round does the work of
    // several: the searches from the roots cover the whole mesh, and at
    // genus 64 one cycle per round cost 10 s of 24.
    std::vector<LoopCandidate> round;
    if (!options.guides.empty()) {
      round.push_back({0.0, guided_cycle(lm, options, options.guides[i])});
      if (round.back().cycle.size() < 3)
        throw AlgorithmError(fmt::format(
            "cut system: no non-separating cycle follows guide {} of {} (the surfaces may not "
            "correspond there)",
            i + 1, genus));
    } else {
      CutSystemOptions round_options = options;
      if (options.roots > 0) {
        round_options.roots = options.roots * std::min(genus - i, kRoundCycles);
      }
      round = nonseparating_cycle_candidates(lm, round_options);
    }
    if (round.empty() || round.front().cycle.size() < 3)
      throw AlgorithmError(fmt::format(
          "cut system: no non-separating cycle found for handle {} of {}", i + 1, genus));
    std::vector<std::pair<Index, Index>> edges = edges_of(round.front().cycle, true);
    if (!is_connected_after_cut(lm.top(), edges))
      throw AlgorithmError(
          "cut system: the traced loop separates the surface (tree-cotree check failed)");
    const TriangleMesh& top = lm.top();
    std::vector<char> near_taken(top.n_vertices(), 0);
    auto take = [&](const std::vector<Index>& cycle) {
      for (Index v : cycle) {
        near_taken[v] = 1;
        top.for_each_neighbor(v, [&](Index u) { near_taken[u] = 1; });
      }
    };
    take(round.front().cycle);
    std::vector<std::vector<Index>> taken = {round.front().cycle};
    for (std::size_t k = 1; k < round.size() && i + static_cast<int>(taken.size()) < genus; ++k) {
      // Only loops about as short as the round's shortest: a root's loop can
      // be long where the root sits far from any handle.
      if (round[k].length > kRoundSlack * round.front().length) break;
      const auto& c = round[k].cycle;
      if (std::any_of(c.begin(), c.end(), [&](Index v) { return near_taken[v] != 0; })) continue;
      std::vector<std::pair<Index, Index>> with = edges;
      const auto e = edges_of(c, true);
      with.insert(with.end(), e.begin(), e.end());
      if (!is_connected_after_cut(top, with)) continue;
      edges = std::move(with);
      take(c);
      taken.push_back(c);
    }
    for (const auto& cycle : taken) {
      std::vector<Index> base_cycle;
      for (Index v : cycle) base_cycle.push_back(lm.to_base(lm.n_levels() - 1, v));
      cycles.push_back(std::move(base_cycle));
    }
    lm.cut_top(edges);
    refine_boundary_full(lm);
  }
  return cycles;
}

void apply_given_cut_system(LayeredMesh& lm, int genus, int boundaries,
                            const std::vector<std::vector<Index>>& loops) {
  const TriangleMesh& base = lm.base();
  if (static_cast<int>(loops.size()) != genus)
    throw InvalidInput(
        fmt::format("--loops: {} loops given, but the surface has genus {} and needs "
                    "exactly {} disjoint non-separating loops",
                    loops.size(), genus, genus));
  std::vector<int> owner(base.n_vertices(), -1);
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const auto& loop = loops[i];
    if (loop.size() < 3)
      throw InvalidInput(
          fmt::format("--loops: loop {} has {} vertices (at least 3 needed)", i, loop.size()));
    for (std::size_t j = 0; j < loop.size(); ++j) {
      const Index v = loop[j];
      if (v < 0 || v >= base.n_vertices())
        throw InvalidInput(fmt::format("--loops: loop {} uses vertex {}, out of range 0..{}", i, v,
                                       base.n_vertices() - 1));
      if (owner[v] == static_cast<int>(i))
        throw InvalidInput(fmt::format("--loops: loop {} is not simple (vertex {} repeats)", i, v));
      if (owner[v] >= 0)
        throw InvalidInput(fmt::format(
            "--loops: loops {} and {} are not disjoint (both use vertex {})", owner[v], i, v));
      if (base.is_boundary_vertex(v))
        throw InvalidInput(
            fmt::format("--loops: loop {} touches the mesh boundary at vertex {}", i, v));
      owner[v] = static_cast<int>(i);
    }
    for (std::size_t j = 0; j < loop.size(); ++j)
      if (base.find_edge(loop[j], loop[(j + 1) % loop.size()]) == mesh::kInvalid)
        throw InvalidInput(
            fmt::format("--loops: loop {} is not along mesh edges ({} and {} are not adjacent)", i,
                        loop[j], loop[(j + 1) % loop.size()]));
  }
  std::vector<std::pair<Index, Index>> edges;
  for (const auto& loop : loops) {
    const auto e = edges_of(loop, true);
    edges.insert(edges.end(), e.begin(), e.end());
  }
  if (lm.n_levels() == 1) lm.push_cut({});
  lm.cut_top(edges);
  int components = 0;
  face_components(lm.top(), &components);
  const topology::Topology t = topology::compute_topology(lm.top());
  if (components != 1)
    throw InvalidInput(
        "--loops: the loops are separating (cutting along them disconnects the surface)");
  if (t.type.boundaries != 2 * genus + boundaries ||
      t.euler_characteristic != 2 - 2 * genus - boundaries)
    throw InvalidInput(
        fmt::format("--loops: cutting along the loops does not leave a genus-0 surface "
                    "with {} boundaries (got {} boundaries)",
                    2 * genus + boundaries, t.type.boundaries));
  refine_boundary_full(lm);
}

std::vector<std::vector<Index>> read_loops_file(const std::string& path) {
  // Bounded, and a folder or a device such as /dev/zero is one line.
  std::istringstream in(io::read_text_file(path, "loops file"));
  std::vector<std::vector<Index>> loops;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    for (char& c : line)
      if (c == ',' || c == '\t' || c == '\r') c = ' ';
    std::istringstream tokens(line);
    std::vector<Index> loop;
    std::string tok;
    while (tokens >> tok) {
      long long value = 0;
      auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), value);
      if (ec != std::errc() || ptr != tok.data() + tok.size() || value < 0 ||
          value > (1LL << 31) - 1)
        throw ReadError(fmt::format("{}:{}: '{}' is not a vertex id", path, line_no, tok));
      loop.push_back(static_cast<Index>(value));
    }
    if (!loop.empty()) loops.push_back(std::move(loop));
  }
  // Given loops that hold nothing are not "no loops given".
  if (loops.empty())
    throw ReadError(
        fmt::format("{}: the loops file lists no loops (one loop per line: vertex ids)", path));
  return loops;
}

}  // namespace tailor::pd
