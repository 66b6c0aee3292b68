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
#include "framework/map/seam_twist.h"
#include "framework/pd/cut_mesh.h"

namespace tailor::map {

namespace {
// Seams between prescribed ends (surface B) pay this factor on inner
// vertices next to a boundary, so they do not run along a boundary and wall
// off the later seams' ends. Free seams (surface A, their ends chosen) do not pay it.
constexpr double kNearBoundaryCost = 4.0;
// Seams pay 1 + kMiddlePull * (distance of their function from 1/2) per unit
// length: seam 0 of the stream function (stream_function), seams 1 and 2 of
// seam 0's across-seam function (across_seam_harmonic). So seam 0 runs along
// the middle streamline between its boundaries, and seams 1 and 2 opposite
// it. Plain shortest paths do not keep to the middle: on the outer side of a
// tube (positive curvature) the shortest path between two far points leaves
// it for one flank, and the two hexagons come out unequal (a torus pants of
// the Table 1 chain: 15K against 5K faces, arc-length eps 0.16 against 0.49;
// with the pull 10K and 10K, 0.27 both). Measured with 5, 20 and 60 on the
// chain, eight and fertility pairs: eps within 0.01 of each other.
constexpr double kMiddlePull = 20.0;
}  // namespace

std::vector<double> right_bank_offsets(const mesh::TriangleMesh& m,
                                       const std::vector<Index>& seam) {
  const pd::CutResult cut = pd::cut_along_edges(m, pd::edges_of(seam, false));
  std::vector<char> on_seam(m.n_vertices(), 0), left(cut.mesh.n_vertices(), 0);
  for (Index v : seam) on_seam[v] = 1;
  // Face indices survive the cut: the face of halfedge a -> b lies left of
  // the seam's edge (a, b), and its copies of a and b are the left bank's.
  for (std::size_t i = 0; i + 1 < seam.size(); ++i) {
    const Index a = seam[i], b = seam[i + 1];
    Index h = m.find_edge(a, b);
    if (h == mesh::kInvalid) throw AlgorithmError("seam function: the seam is not a path");
    if (m.tail(h) != a) h = m.opposite(h);
    if (h == mesh::kInvalid) throw AlgorithmError("seam function: the seam runs on a boundary");
    for (Index c : cut.mesh.triangle(h / 3))
      if (cut.to_parent[c] == a || cut.to_parent[c] == b) left[c] = 1;
  }
  std::vector<double> offset(3 * static_cast<std::size_t>(m.n_faces()), 0.0);
  for (Index f = 0; f < m.n_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Index v = cut.mesh.triangle(f)[c];
      if (on_seam[cut.to_parent[v]] && !left[v]) offset[3 * f + c] = 1.0;
    }
  return offset;
}

namespace {
std::vector<double> harmonic_across(const mesh::TriangleMesh& m, const std::vector<Index>& seam,
                                    const std::vector<Index>& zero) {
  const std::vector<double> offset = right_bank_offsets(m, seam);
  std::vector<char> fixed(m.n_vertices(), 0);
  for (Index v : zero) fixed[v] = 1;
  const Eigen::MatrixXd x = harmonic_extension(m, fixed, Eigen::MatrixXd::Zero(m.n_vertices(), 1),
                                               HarmonicWeights::Cotangent, 1e-6, &offset);
  return {x.col(0).data(), x.col(0).data() + x.rows()};
}
}  // namespace

std::vector<double> across_seam_harmonic(const mesh::TriangleMesh& m,
                                         const std::vector<Index>& seam) {
  return harmonic_across(m, seam, seam);
}

std::vector<double> stream_function(const mesh::TriangleMesh& m, const std::vector<Index>& cut,
                                    const std::vector<Index>& third) {
  return harmonic_across(m, cut, third);
}

SeamStepCost::SeamStepCost(const mesh::TriangleMesh& mesh, double near_boundary_cost,
                           const pd::GuideDistance* guide, const std::vector<double>* vertex_factor)
    : mesh_(mesh),
      near_boundary_cost_(near_boundary_cost),
      guide_(guide),
      vertex_factor_(vertex_factor),
      near_boundary_(mesh.n_vertices(), 0) {
  for (Index v = 0; v < mesh.n_vertices(); ++v)
    if (mesh.is_boundary_vertex(v))
      mesh.for_each_neighbor(v, [&](Index u) { near_boundary_[u] = 1; });
}

double SeamStepCost::operator()(Index v, Index u) const {
  double factor = !mesh_.is_boundary_vertex(u) && near_boundary_[u] ? near_boundary_cost_ : 1.0;
  if (guide_) factor *= guide_->factor(0.5 * (mesh_.position(v) + mesh_.position(u)));
  if (vertex_factor_) factor *= 0.5 * ((*vertex_factor_)[v] + (*vertex_factor_)[u]);
  return factor * mesh_.edge_length(v, u);
}

std::vector<Index> shortest_interior_path(const mesh::TriangleMesh& m,
                                          const std::vector<Index>& sources,
                                          const std::vector<char>& is_target,
                                          const std::vector<char>& blocked,
                                          double near_boundary_cost, const pd::GuideDistance* guide,
                                          const std::vector<double>* vertex_factor) {
  const Index n = m.n_vertices();
  const SeamStepCost step(m, near_boundary_cost, guide, vertex_factor);
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<Index> from(n, mesh::kInvalid);
  using Item = std::pair<double, Index>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (Index s : sources) {
    dist[s] = 0;
    queue.push({0, s});
  }
  while (!queue.empty()) {
    const double d = queue.top().first;  // (no structured binding: the lambda
    const Index v = queue.top().second;  // below captures them, not in clang 14)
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
      const double nd = d + step(v, u);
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
  for (SeamMetric m : kAllSeamMetrics)
    if (to_string(m) == name) return m;
  throw InvalidInput(
      fmt::format("unknown seam metric '{}' (choose surface, shortest or disk)", name));
}

std::string to_string(SeamMetric metric) {
  switch (metric) {
    case SeamMetric::Surface:
      return "surface";
    case SeamMetric::Shortest:
      return "shortest";
    case SeamMetric::Disk:
      return "disk";
  }
  return "?";
}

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

// Per vertex the cost factor that pulls seams 1 and 2 to the middle as seen
// across seam 0; empty when the system cannot be solved (no pull then).
std::vector<double> middle_pull(const mesh::TriangleMesh& m, const std::vector<Index>& seam0) {
  try {
    std::vector<double> factor = across_seam_harmonic(m, seam0);
    for (double& f : factor) f = 1.0 + kMiddlePull * std::abs(f - 0.5);
    return factor;
  } catch (const AlgorithmError&) {
    return {};
  }
}

// Per vertex the cost factor that pulls seam 0 to the middle streamline (the
// stream function's level 1/2, stream_function() with `cut` a first path
// between the same boundaries); empty when the system cannot be solved.
std::vector<double> streamline_pull(const mesh::TriangleMesh& m, const std::vector<Index>& cut,
                                    const std::vector<Index>& third) {
  try {
    std::vector<double> factor = stream_function(m, cut, third);
    for (double& f : factor) f = 1.0 + kMiddlePull * std::abs(f - std::floor(f) - 0.5);
    return factor;
  } catch (const AlgorithmError&) {
    return {};
  }
}

// The vertex of a loop (other than `not_this`) with the smallest factor: where
// the middle meets the loop.
Index middle_of(const std::vector<Index>& loop, const std::vector<double>& factor, Index not_this) {
  Index best = mesh::kInvalid;
  for (Index v : loop)
    if (v != not_this && (best == mesh::kInvalid || factor[v] < factor[best])) best = v;
  return best;
}

Seams free_surface_seams(const PantsPatch& pants, bool keep_to_middle) {
  // Seam 0 runs along the middle streamline from boundary 0 to boundary 1
  // (streamline_pull of a first, shortest path). Seams 1 and 2 keep to the
  // middle as seen across seam 0 (middle_pull), leaving boundaries 1 and 0
  // where that middle meets them; seam 2 leaves boundary 2 opposite (half its
  // length away from) seam 1's end. Without a solvable system the seams are
  // the plain shortest paths from the boundaries' opposite points, as they
  // are without `keep_to_middle`. For a symmetric pants the two hexagons are
  // its mirror halves.
  const mesh::TriangleMesh& m = pants.mesh;
  const Index n = m.n_vertices();
  std::vector<char> blocked(n, 0);
  Seams seams;
  const auto& g = pants.curve_vertices;
  seams[0] = shortest_interior_path(m, g[0], mark(n, g[1]), blocked);
  if (seams[0].empty()) no_seam(pants, 0);
  if (const auto pull0 =
          keep_to_middle ? streamline_pull(m, seams[0], g[2]) : std::vector<double>{};
      !pull0.empty())
    if (auto middle = shortest_interior_path(m, g[0], mark(n, g[1]), blocked, 1.0, nullptr, &pull0);
        !middle.empty())
      seams[0] = std::move(middle);
  block(blocked, seams[0]);
  const std::vector<double> pull =
      keep_to_middle ? middle_pull(m, seams[0]) : std::vector<double>{};
  const std::vector<double>* factor = pull.empty() ? nullptr : &pull;
  const Index start1 =
      factor ? middle_of(g[1], pull, seams[0].back()) : opposite_on(m, g[1], seams[0].back());
  seams[1] = shortest_interior_path(m, {start1}, mark(n, g[2]), blocked, 1.0, nullptr, factor);
  if (seams[1].empty()) no_seam(pants, 1);
  block(blocked, seams[1]);
  const Index start2 = opposite_on(m, g[2], seams[1].back());
  const Index end2 =
      factor ? middle_of(g[0], pull, seams[0].front()) : opposite_on(m, g[0], seams[0].front());
  seams[2] = shortest_interior_path(m, {start2}, mark(n, {end2}), blocked, 1.0, nullptr, factor);
  if (seams[2].empty()) no_seam(pants, 2);
  return seams;
}

}  // namespace

Seams free_seams(const PantsPatch& pants, SeamMetric metric) {
  if (metric != SeamMetric::Disk) return free_surface_seams(pants, metric == SeamMetric::Surface);
  // The same procedure on a copy of the pants laid flat on the disk: its
  // edge lengths are the flattening's.
  const std::vector<Eigen::Vector2d> uv = disk_flattening(pants);
  std::vector<Eigen::Vector3d> flat(uv.size());
  for (std::size_t v = 0; v < uv.size(); ++v) flat[v] = {uv[v].x(), uv[v].y(), 0.0};
  PantsPatch disk = pants;
  disk.mesh =
      mesh::TriangleMesh(std::move(flat), pants.mesh.triangles(), pants.mesh.opposite_table());
  return free_surface_seams(disk, false);
}

Seams seams_between(const PantsPatch& pants, const std::array<std::array<Index, 2>, 3>& ends,
                    const std::array<pd::ArcGuide, 3>* guides, bool keep_to_middle,
                    const std::array<SeamTwist, 3>* twists, SeamWinding* winding,
                    bool match_winding) {
  const mesh::TriangleMesh& m = pants.mesh;
  const Index n = m.n_vertices();
  std::array<std::optional<pd::GuideDistance>, 3> near;
  for (int s = 0; s < 3 && guides; ++s)
    if (!(*guides)[s].empty()) near[s].emplace((*guides)[s]);
  std::vector<char> blocked(n, 0);
  for (const auto& e : ends) blocked[e[0]] = blocked[e[1]] = 1;
  // The pants' flows, each cut along a first shortest path between its ends.
  PantsFlows flows;
  if (twists) {
    std::array<std::vector<Index>, 3> cuts;
    for (int s = 0; s < 3; ++s)
      cuts[s] =
          shortest_interior_path(m, {ends[s][0]}, mark(n, {ends[s][1]}), std::vector<char>(n, 0));
    flows = pants_flows(pants, cuts);
  }
  auto solved = [&](int s) { return !flows[s].empty() && !flows[(s + 2) % 3].empty(); };
  Seams seams;
  std::vector<double> pull;  // seam 0's middle_pull, once seam 0 is found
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
    bool matched = false;
    auto find = [&](const std::vector<double>* factor) {
      // Of the wanted winding where one is wanted; else (or where no such
      // seam is free) the shortest between the ends.
      if (twists && match_winding && solved(s))
        for (const std::vector<char>* walls : {&here, &blocked}) {
          std::vector<Index> path =
              shortest_path_with_twist(m, flows, s, (*twists)[s], ends[s][0], ends[s][1], *walls,
                                       kNearBoundaryCost, guide, factor);
          if (!path.empty()) {
            matched = true;
            return path;
          }
        }
      matched = false;
      std::vector<Index> path = shortest_interior_path(m, {ends[s][0]}, mark(n, {ends[s][1]}), here,
                                                       kNearBoundaryCost, guide, factor);
      if (path.empty())
        path = shortest_interior_path(m, {ends[s][0]}, mark(n, {ends[s][1]}), blocked,
                                      kNearBoundaryCost, guide, factor);
      return path;
    };
    seams[s] = find(pull.empty() ? nullptr : &pull);
    if (seams[s].empty()) no_seam(pants, s);
    bool seam_matched = matched;
    if (s == 0 && keep_to_middle) {
      // As the free seams: seam 0 along the middle streamline, seams 1 and 2
      // in the middle as seen across it.
      if (const auto pull0 = streamline_pull(m, seams[0], pants.curve_vertices[2]); !pull0.empty())
        if (auto middle = find(&pull0); !middle.empty() && (matched || !seam_matched)) {
          seams[0] = std::move(middle);
          seam_matched = matched;
        }
      pull = middle_pull(m, seams[0]);
    }
    block(blocked, seams[s]);
    if (winding && twists) {
      winding->used = true;
      winding->wanted_own[s] = (*twists)[s].own;
      winding->wanted_previous[s] = (*twists)[s].previous;
      winding->matched[s] = seam_matched;
      if (solved(s)) {
        const SeamTwist got = seam_twist(flows, s, seams[s]);
        winding->own[s] = got.own;
        winding->previous[s] = got.previous;
      }
    }
  }
  return seams;
}

}  // namespace tailor::map
