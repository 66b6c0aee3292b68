// Tearing handles for surfaces of different genus (see handle_tearing.h).
#include "framework/consistent/handle_tearing.h"

#include <algorithm>
#include <numbers>
#include <set>

#include <fmt/format.h>

#include "framework/consistent/assignment.h"
#include "framework/consistent/loop_matching.h"
#include "framework/consistent/surgery.h"
#include "framework/core/error.h"
#include "framework/mesh/polyline.h"
#include "framework/pd/cut_mesh.h"
#include "framework/pd/layered_mesh.h"
#include "framework/topology/topology.h"

namespace tailor::consistent {
namespace {

std::vector<Eigen::Vector3d> points_of(const mesh::TriangleMesh& m, const std::vector<Index>& l) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(l.size());
  for (Index v : l) out.push_back(m.position(v));
  return out;
}

// The mean direction from the loop into the faces on its left (the faces
// holding its directed edges): which way the loop's left side lies.
Eigen::Vector3d left_direction(const mesh::TriangleMesh& m, const std::vector<Index>& loop) {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Index u = loop[i], v = loop[(i + 1) % loop.size()];
    const Index h = m.find_halfedge(u, v);
    if (h == mesh::kInvalid) continue;
    const auto& t = m.triangle(mesh::TriangleMesh::face(h));
    const Eigen::Vector3d centre = (m.position(t[0]) + m.position(t[1]) + m.position(t[2])) / 3;
    d += centre - 0.5 * (m.position(u) + m.position(v));
  }
  return d;
}

// The boundary loop of `torn` through the copy of loop vertex loop[0] that
// the face left of the loop's first edge uses.
int left_side_loop(const TearResult& r, const std::vector<std::vector<Index>>& boundaries,
                   const std::vector<Index>& loop) {
  const Index h = r.untorn.find_halfedge(loop[0], loop[1]);
  if (h == mesh::kInvalid) throw AlgorithmError("tearing a handle: its loop is not an edge loop");
  const Index copy = r.torn.tail(h);  // faces and corners keep their order when cut
  for (std::size_t b = 0; b < boundaries.size(); ++b)
    if (std::find(boundaries[b].begin(), boundaries[b].end(), copy) != boundaries[b].end())
      return static_cast<int>(b);
  throw AlgorithmError("tearing a handle: its left side is not a boundary loop of the torn mesh");
}

}  // namespace

TearResult tear_handles(const mesh::TriangleMesh& mesh, const criteria::Criterion& criterion,
                        const pd::CutSystemOptions& options,
                        const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& pairs) {
  TearResult r;
  r.input_vertices = mesh.n_vertices();
  if (pairs.empty()) return r;  // nothing to tear: an empty result
  const topology::SurfaceType type = topology::compute_topology(mesh).type;
  const int n = static_cast<int>(pairs.size());
  if (type.genus < n)
    throw InvalidInput(
        fmt::format("cannot tear {} handles of a surface of genus {}", n, type.genus));

  // The cut system: genus disjoint, jointly non-separating loops, so tearing
  // any n of them leaves a connected surface of genus - n.
  pd::LayeredMesh lm(mesh, &criterion, criterion.vertex_fields(mesh));
  const std::vector<std::vector<Index>> loops = pd::compute_cut_system(lm, type.genus, options);
  r.untorn = lm.base();

  // Pairs to loops: optimal assignment by centroid distance.
  Eigen::MatrixXd cost(n, static_cast<int>(loops.size()));
  std::vector<double> size(loops.size());
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const auto pts = points_of(r.untorn, loops[i]);
    size[i] = mesh::closed_polyline_length(pts) / (2 * std::numbers::pi);
    const Eigen::Vector3d c = loop_centroid(pts);
    for (int q = 0; q < n; ++q)
      cost(q, static_cast<int>(i)) = (c - 0.5 * (pairs[q].first + pairs[q].second)).norm();
  }
  const std::vector<int> loop_of_pair = optimal_assignment(cost);

  std::vector<std::pair<Index, Index>> edges;
  for (int q = 0; q < n; ++q) {
    std::vector<Index> loop = loops[loop_of_pair[q]];
    // Left side towards the pair's first point.
    if (left_direction(r.untorn, loop).dot(pairs[q].first - pairs[q].second) < 0)
      std::reverse(loop.begin(), loop.end());
    r.pair_distance.push_back(cost(q, loop_of_pair[q]) / std::max(size[loop_of_pair[q]], 1e-300));
    for (const auto& e : pd::edges_of(loop, true)) edges.push_back(e);
    r.loops.push_back(std::move(loop));
  }
  pd::CutResult cut = pd::cut_along_edges(r.untorn, edges);
  r.torn = std::move(cut.mesh);
  r.to_untorn = std::move(cut.to_parent);

  const std::vector<std::vector<Index>> boundaries = topology::boundary_loops(r.torn);
  for (const auto& loop : r.loops) {
    const int left = left_side_loop(r, boundaries, loop);
    // The right side: the other boundary made of copies of this loop's
    // vertices (which copy keeps the original id varies along the loop).
    const std::set<Index> on_loop(loop.begin(), loop.end());
    int right = -1;
    for (std::size_t b = 0; b < boundaries.size() && right < 0; ++b)
      if (static_cast<int>(b) != left && boundaries[b].size() == loop.size() &&
          std::all_of(boundaries[b].begin(), boundaries[b].end(),
                      [&](Index v) { return on_loop.count(r.to_untorn[v]) > 0; }))
        right = static_cast<int>(b);
    if (right < 0)
      throw AlgorithmError(
          "tearing a handle: its right side is not a boundary loop of the torn mesh");
    r.sides.emplace_back(boundaries[left], boundaries[right]);
  }
  const topology::SurfaceType after = topology::compute_topology(r.torn).type;
  if (after.genus != type.genus - n || after.boundaries != type.boundaries + 2 * n)
    throw AlgorithmError(
        fmt::format("tearing {} handles gave genus {} with {} boundaries (want {} with {})", n,
                    after.genus, after.boundaries, type.genus - n, type.boundaries + 2 * n));
  return r;
}

pd::Decomposition glue_torn_handles(const pd::Decomposition& t, const TearResult& tear,
                                    const criteria::Criterion& criterion) {
  if (tear.empty()) return t;
  const Index n_torn = tear.torn.n_vertices(), n_untorn = tear.untorn.n_vertices();
  if (t.input_vertices != n_torn)
    throw AlgorithmError("gluing torn handles: the decomposition is not of the torn mesh");
  const int handles = static_cast<int>(tear.loops.size());
  const int kept = t.boundaries - 2 * handles;
  for (int h = 0; h < handles; ++h)
    if (kept < 0 || find_same_loop(t.boundary_loops, tear.sides[h].first) != kept + 2 * h ||
        find_same_loop(t.boundary_loops, tear.sides[h].second) != kept + 2 * h + 1)
      throw AlgorithmError(
          "gluing torn handles: the torn sides are not the decomposition's last boundaries");
  auto glued_id = [&](Index v) { return v < n_torn ? tear.to_untorn[v] : v - n_torn + n_untorn; };

  pd::Decomposition g;
  g.input_vertices = tear.input_vertices;
  g.genus = t.genus + handles;
  g.boundaries = kept;
  g.criterion = t.criterion;
  g.timings = t.timings;
  g.positions.assign(tear.untorn.positions().begin(), tear.untorn.positions().end());
  for (auto it = t.positions.begin() + n_torn; it != t.positions.end(); ++it)
    g.positions.push_back(*it);
  if (!t.fields.empty()) {  // the first copy of a torn vertex keeps its id
    g.fields = t.fields.empty_like();
    for (std::size_t v = 0; v < static_cast<std::size_t>(n_untorn); ++v)
      g.fields.push_from(t.fields, v);
    for (std::size_t v = n_torn; v < t.fields.size(); ++v) g.fields.push_from(t.fields, v);
  }
  for (std::array<Index, 3> tri : t.triangles) {
    for (Index& v : tri) v = glued_id(v);
    g.triangles.push_back(tri);
  }
  g.face_patch = t.face_patch;
  for (int b = 0; b < kept; ++b) {
    g.boundary_loops.push_back(t.boundary_loops[b]);
    for (Index& v : g.boundary_loops.back()) v = glued_id(v);
  }
  g.cycles = t.cycles;
  for (auto& c : g.cycles)
    for (Index& v : c) v = glued_id(v);
  g.cycle_costs = t.cycle_costs;
  g.total_cost = t.total_cost;
  const int shared = static_cast<int>(t.cycles.size());
  for (int h = 0; h < handles; ++h) {
    g.cycles.push_back(tear.loops[h]);
    g.cycle_costs.push_back(criterion.cycle_cost(g.positions, g.fields, tear.loops[h]));
    g.total_cost += g.cycle_costs.back();
  }
  g.pants = t.pants;
  for (pd::Pants& p : g.pants)
    for (pd::BoundaryRef& s : p.slots)
      if (!s.is_cycle() && s.boundary >= kept) {
        const int h = (s.boundary - kept) / 2;
        s = {.cycle = shared + h, .side = (s.boundary - kept) % 2 == 0 ? +1 : -1, .boundary = -1};
      }
  return g;
}

std::vector<pd::Pants> torn_pants(const std::vector<pd::Pants>& pants, int n_cycles,
                                  const std::vector<TornCycle>& torn) {
  const int shared = n_cycles - static_cast<int>(torn.size());
  std::vector<pd::Pants> out = pants;
  for (std::size_t h = 0; h < torn.size(); ++h)
    if (torn[h].cycle != shared + static_cast<int>(h) || torn[h].left_boundary < 0 ||
        torn[h].right_boundary < 0)
      throw InvalidInput(fmt::format(
          "torn handle {}: its cycle must be cycle {} (torn cycles come last) and its boundaries "
          "must be non-negative",
          h, shared + static_cast<int>(h)));
  for (pd::Pants& p : out)
    for (pd::BoundaryRef& s : p.slots)
      if (s.is_cycle() && s.cycle >= shared) {
        const TornCycle& t = torn[s.cycle - shared];
        s = {.cycle = -1, .side = 0, .boundary = s.side > 0 ? t.left_boundary : t.right_boundary};
      }
  return out;
}

}  // namespace tailor::consistent
