// Seams by Dijkstra over interior vertices, one after another.
#include "framework/map/seams.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <queue>

#include "framework/core/error.h"
#include "framework/map/harmonic.h"

namespace tailor::map {

namespace {
// Seams between prescribed ends (surface B) pay this factor on inner
// vertices next to a boundary, so they do not run along a boundary and wall
// off the later seams' ends. Free seams (surface A) are plain shortest paths.
constexpr double kNearBoundaryCost = 4.0;
}  // namespace

std::vector<Index> shortest_interior_path(const mesh::TriangleMesh& m,
                                          const std::vector<Index>& sources,
                                          const std::vector<char>& is_target,
                                          const std::vector<char>& blocked,
                                          double near_boundary_cost,
                                          const pd::GuideDistance* guide) {
  const Index n = m.n_vertices();
  std::vector<char> near_boundary(n, 0);
  for (Index v = 0; v < n; ++v)
    if (m.is_boundary_vertex(v)) m.for_each_neighbor(v, [&](Index u) { near_boundary[u] = 1; });
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<Index> from(n, mesh::kInvalid);
  using Item = std::pair<double, Index>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (Index s : sources) {
    dist[s] = 0;
    queue.push({0, s});
  }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[v]) continue;
    if (is_target[v] && from[v] != mesh::kInvalid) {
      std::vector<Index> path;
      for (Index x = v; x != mesh::kInvalid; x = from[x]) path.push_back(x);
      return {path.rbegin(), path.rend()};
    }
    // Only sources and interior vertices are expanded.
    if (m.is_boundary_vertex(v) && from[v] != mesh::kInvalid) continue;
    m.for_each_neighbor(v, [&](Index u) {
      if (blocked[u]) return;
      if (m.is_boundary_vertex(u) && !is_target[u]) return;
      double factor = !m.is_boundary_vertex(u) && near_boundary[u] ? near_boundary_cost : 1.0;
      if (guide) factor *= guide->factor(0.5 * (m.position(v) + m.position(u)));
      const double nd = d + factor * m.edge_length(v, u);
      if (nd < dist[u]) {
        dist[u] = nd;
        from[u] = v;
        queue.push({nd, u});
      }
    });
  }
  return {};
}

namespace {

void block(std::vector<char>& blocked, const std::vector<Index>& path) {
  for (Index v : path) blocked[v] = 1;
}

std::vector<char> mark(Index n, const std::vector<Index>& vertices) {
  std::vector<char> m(n, 0);
  for (Index v : vertices) m[v] = 1;
  return m;
}

[[noreturn]] void no_seam(const PantsPatch& pants, int s) {
  throw AlgorithmError(
      fmt::format("pants {}: no seam from boundary {} to {} disjoint from the others (the pants is "
                  "too thin at this resolution)",
                  pants.pants, s, (s + 1) % 3));
}

}  // namespace

namespace {
// The vertex of a closed loop about half its length away from v.
Index opposite_on(const mesh::TriangleMesh& m, const std::vector<Index>& loop, Index v) {
  const std::size_t n = loop.size();
  std::size_t i = 0;
  while (i < n && loop[i] != v) ++i;
  double total = 0;
  for (std::size_t k = 0; k < n; ++k) total += m.edge_length(loop[k], loop[(k + 1) % n]);
  double acc = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = (i + k) % n, b = (i + k + 1) % n;
    const double e = m.edge_length(loop[a], loop[b]);
    if (acc + e >= 0.5 * total) {
      const Index pick = 0.5 * total - acc <= acc + e - 0.5 * total ? loop[a] : loop[b];
      return pick == v ? loop[b] : pick;
    }
    acc += e;
  }
  return loop[(i + n / 2) % n];
}
}  // namespace

SeamMetric parse_seam_metric(const std::string& name) {
  if (name == "surface") return SeamMetric::Surface;
  if (name == "disk") return SeamMetric::Disk;
  throw InvalidInput(fmt::format("unknown seam metric '{}' (choose surface or disk)", name));
}

std::string to_string(SeamMetric metric) { return metric == SeamMetric::Disk ? "disk" : "surface"; }

std::vector<Eigen::Vector2d> disk_flattening(const PantsPatch& pants) {
  const mesh::TriangleMesh& m = pants.mesh;
  const Index n = m.n_vertices();
  auto loop_length = [&](const std::vector<Index>& loop) {
    double total = 0;
    for (std::size_t k = 0; k < loop.size(); ++k)
      total += m.edge_length(loop[k], loop[(k + 1) % loop.size()]);
    return total;
  };
  int outer = 0;
  for (int s = 1; s < 3; ++s)
    if (loop_length(pants.curve_vertices[s]) > loop_length(pants.curve_vertices[outer])) outer = s;
  // The outer boundary on the unit circle by arc length; every other vertex
  // (the inner boundaries' too: natural boundary conditions) is free.
  Eigen::MatrixXd uv = Eigen::MatrixXd::Zero(n, 2);
  std::vector<char> fixed(n, 0);
  const std::vector<Index>& loop = pants.curve_vertices[outer];
  const double total = loop_length(loop);
  double acc = 0;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const double angle = 2 * std::numbers::pi * acc / total;
    uv.row(loop[k]) << std::cos(angle), std::sin(angle);
    fixed[loop[k]] = 1;
    acc += m.edge_length(loop[k], loop[(k + 1) % loop.size()]);
  }
  // Cotangent weights clamped positive: the system stays definite on obtuse
  // meshes, and the seams only need a fold-free-ish picture.
  try {
    uv = harmonic_extension(m, fixed, uv, HarmonicWeights::Cotangent, 1e-6);
  } catch (const AlgorithmError& e) {
    throw AlgorithmError(
        fmt::format("pants {}: disk flattening for the seams: {}", pants.pants, e.what()));
  }
  std::vector<Eigen::Vector2d> out(n);
  for (Index v = 0; v < n; ++v) out[v] = uv.row(v).transpose();
  return out;
}

namespace {

Seams free_surface_seams(const PantsPatch& pants) {
  // Seam 0 is the shortest path between boundaries 0 and 1. Each later seam
  // leaves a boundary at the point opposite (half its length away from) the
  // seam already ending there, so every boundary is split into two arcs of
  // equal length and the two hexagons are the pants' two "halves" (for a
  // symmetric pants: the hemispheres either side of the holes' equator).
  const mesh::TriangleMesh& m = pants.mesh;
  const Index n = m.n_vertices();
  std::vector<char> blocked(n, 0);
  Seams seams;
  const auto& g = pants.curve_vertices;
  seams[0] = shortest_interior_path(m, g[0], mark(n, g[1]), blocked);
  if (seams[0].empty()) no_seam(pants, 0);
  block(blocked, seams[0]);
  const Index start1 = opposite_on(m, g[1], seams[0].back());
  std::vector<Index> targets;
  for (Index v : g[2]) targets.push_back(v);
  seams[1] = shortest_interior_path(m, {start1}, mark(n, targets), blocked);
  if (seams[1].empty()) no_seam(pants, 1);
  block(blocked, seams[1]);
  const Index start2 = opposite_on(m, g[2], seams[1].back());
  const Index end2 = opposite_on(m, g[0], seams[0].front());
  seams[2] = shortest_interior_path(m, {start2}, mark(n, {end2}), blocked);
  if (seams[2].empty()) no_seam(pants, 2);
  return seams;
}

}  // namespace

Seams free_seams(const PantsPatch& pants, SeamMetric metric) {
  if (metric == SeamMetric::Surface) return free_surface_seams(pants);
  // The same procedure on a copy of the pants laid flat on the disk: its
  // edge lengths are the flattening's.
  const std::vector<Eigen::Vector2d> uv = disk_flattening(pants);
  std::vector<Eigen::Vector3d> flat(uv.size());
  for (std::size_t v = 0; v < uv.size(); ++v) flat[v] = {uv[v].x(), uv[v].y(), 0.0};
  PantsPatch disk = pants;
  disk.mesh =
      mesh::TriangleMesh(std::move(flat), pants.mesh.triangles(), pants.mesh.opposite_table());
  return free_surface_seams(disk);
}

Seams seams_between(const PantsPatch& pants, const std::array<std::array<Index, 2>, 3>& ends,
                    const std::array<pd::ArcGuide, 3>* guides) {
  const mesh::TriangleMesh& m = pants.mesh;
  const Index n = m.n_vertices();
  std::array<std::optional<pd::GuideDistance>, 3> near;
  for (int s = 0; s < 3 && guides; ++s)
    if (!(*guides)[s].empty()) near[s].emplace((*guides)[s]);
  std::vector<char> blocked(n, 0);
  for (const auto& e : ends) blocked[e[0]] = blocked[e[1]] = 1;
  Seams seams;
  for (int s = 0; s < 3; ++s) {
    blocked[ends[s][0]] = blocked[ends[s][1]] = 0;
    // The later seams' ends keep their inner neighbours, unless this seam's
    // own ends need them.
    std::vector<char> here = blocked;
    std::vector<char> own(n, 0);
    for (Index e : ends[s]) m.for_each_neighbor(e, [&](Index u) { own[u] = 1; });
    for (int later = s + 1; later < 3; ++later)
      for (Index e : ends[later])
        m.for_each_neighbor(e, [&](Index u) {
          if (!own[u] && !m.is_boundary_vertex(u)) here[u] = 1;
        });
    const pd::GuideDistance* guide = near[s] ? &*near[s] : nullptr;
    seams[s] = shortest_interior_path(m, {ends[s][0]}, mark(n, {ends[s][1]}), here,
                                      kNearBoundaryCost, guide);
    if (seams[s].empty())
      seams[s] = shortest_interior_path(m, {ends[s][0]}, mark(n, {ends[s][1]}), blocked,
                                        kNearBoundaryCost, guide);
    if (seams[s].empty()) no_seam(pants, s);
    block(blocked, seams[s]);
  }
  return seams;
}

}  // namespace tailor::map
