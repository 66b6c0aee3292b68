// Topological surgery (see surgery.h).
#include "framework/consistent/surgery.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/core/error.h"
#include "framework/io/json_file.h"
#include "framework/topology/topology.h"

namespace tailor::consistent {

nlohmann::json SurgeryPlan::to_json() const {
  nlohmann::json pts = nlohmann::json::array();
  for (const SurgeryPoint& p : points) pts.push_back(point_to_json(p));
  nlohmann::json prs = nlohmann::json::array();
  for (const auto& [a, b] : pairs) prs.push_back({a, b});
  return {{"points", pts}, {"pairs", prs}};
}

nlohmann::json point_to_json(const SurgeryPoint& p) {
  if (p.vertex) return {{"vertex", *p.vertex}};
  return {{"xyz", {p.xyz->x(), p.xyz->y(), p.xyz->z()}}};
}

SurgeryPoint point_from_json(const nlohmann::json& p, const std::string& what) {
  SurgeryPoint sp;
  try {
    if (p.is_number()) {
      sp.vertex = io::json_index(p, io::kMaxIndexLimit, what + ": a vertex id");
    } else if (p.is_object() && p.contains("vertex")) {
      sp.vertex = io::json_index(p.at("vertex"), io::kMaxIndexLimit, what + ": \"vertex\"");
    } else if (p.is_object() && p.contains("xyz")) {
      const auto v = p.at("xyz").get<std::vector<double>>();
      if (v.size() != 3 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
        throw InvalidInput(fmt::format("{}: \"xyz\" must be three finite numbers", what));
      sp.xyz = Eigen::Vector3d(v[0], v[1], v[2]);
    } else {
      throw InvalidInput(fmt::format(
          "{}: a point is {{\"vertex\": id}}, {{\"xyz\": [x, y, z]}} or a vertex id", what));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(fmt::format("{}: {}", what, e.what()));
  }
  return sp;
}

Index snap_point(const mesh::TriangleMesh& input, const SurgeryPoint& p, const std::string& what,
                 double* distance) {
  const Index n_in = input.n_vertices();
  if (p.vertex) {
    const Index v = *p.vertex;
    if (v < 0 || v >= n_in)
      throw InvalidInput(fmt::format("{}: vertex {} is off the mesh (0..{})", what, v, n_in - 1));
    if (distance) *distance = 0;
    return v;
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& q : input.positions()) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  double dist = std::numeric_limits<double>::infinity();
  Index v = mesh::kInvalid;
  for (Index u = 0; u < n_in; ++u) {
    const double d = (input.position(u) - *p.xyz).norm();
    if (d < dist) {
      dist = d;
      v = u;
    }
  }
  if (!(dist <= 0.15 * (hi - lo).norm()))
    throw InvalidInput(fmt::format(
        "{}: ({}, {}, {}) is off the mesh ({:.3g} from the nearest vertex, more than 15% of the "
        "bounding box diagonal)",
        what, p.xyz->x(), p.xyz->y(), p.xyz->z(), dist));
  if (distance) *distance = dist;
  return v;
}

SurgeryPlan SurgeryPlan::from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw InvalidInput("surgery: a plan must be a JSON object");
  for (const auto& [key, value] : j.items())
    if (key != "points" && key != "pairs")
      throw InvalidInput(fmt::format("surgery: unknown key '{}' (known: points, pairs)", key));
  SurgeryPlan plan;
  try {
    if (j.contains("points")) {
      if (!j.at("points").is_array()) throw InvalidInput("surgery: \"points\" must be an array");
      for (const auto& p : j.at("points"))
        plan.points.push_back(
            point_from_json(p, fmt::format("surgery point {}", plan.points.size())));
    }
    if (j.contains("pairs"))
      for (const auto& p : j.at("pairs")) {
        if (!p.is_array() || p.size() != 2)
          throw InvalidInput("surgery: a pair is [i, j] (two point indices)");
        const std::string what = fmt::format("surgery: pair {}", plan.pairs.size());
        plan.pairs.push_back({io::json_index(p.at(0), io::kMaxIndexLimit, what),
                              io::json_index(p.at(1), io::kMaxIndexLimit, what)});
      }
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(fmt::format("surgery: {}", e.what()));
  }
  std::vector<int> in_pair(plan.points.size(), 0);
  for (const auto& [a, b] : plan.pairs) {
    const int n = static_cast<int>(plan.points.size());
    if (a < 0 || b < 0 || a >= n || b >= n || a == b)
      throw InvalidInput(fmt::format(
          "surgery: pair [{}, {}] must name two different points of 0..{}", a, b, n - 1));
    if (in_pair[a]++ || in_pair[b]++)
      throw InvalidInput(fmt::format("surgery: point {} is in two pairs", in_pair[a] > 1 ? a : b));
  }
  return plan;
}

std::vector<SurgeryPlan> read_surgery_file(const std::string& path, int n_surfaces) {
  const nlohmann::json j = io::read_json_file(path, "surgery file");
  try {
    std::vector<SurgeryPlan> plans;
    if (j.is_object() && j.contains("surfaces")) {
      if (!j.at("surfaces").is_array() || static_cast<int>(j.at("surfaces").size()) != n_surfaces)
        throw InvalidInput(
            fmt::format("\"surfaces\" must list one plan per surface ({})", n_surfaces));
      for (const auto& p : j.at("surfaces")) plans.push_back(SurgeryPlan::from_json(p));
    } else {
      plans.assign(n_surfaces, SurgeryPlan::from_json(j));
    }
    // Plans of different sizes are checked by the consistent decomposition
    // (allowed without pairs: holes then match boundaries by geometry).
    return plans;
  } catch (const InvalidInput& e) {
    throw InvalidInput(fmt::format("{}: {}", path, e.what()));
  }
}

SurgeryResult apply_surgery(const mesh::TriangleMesh& input, const SurgeryPlan& plan) {
  const Index n_in = input.n_vertices();
  const int n_points = static_cast<int>(plan.points.size());
  SurgeryResult r;
  // 1. Snap every point to a vertex.
  for (int k = 0; k < n_points; ++k) {
    double dist = 0;
    const Index v = snap_point(input, plan.points[k], fmt::format("surgery point {}", k), &dist);
    if (input.is_boundary_vertex(v))
      throw InvalidInput(fmt::format("surgery point {}: vertex {} is on a boundary", k, v));
    for (int j = 0; j < k; ++j)
      if (r.vertex_of_point[j] == v)
        throw InvalidInput(fmt::format("surgery points {} and {} are the same vertex {}", j, k, v));
    r.vertex_of_point.push_back(v);
    r.snap_distance.push_back(dist);
  }
  for (int a = 0; a < n_points; ++a)
    for (int b = a + 1; b < n_points; ++b)
      if (input.find_edge(r.vertex_of_point[a], r.vertex_of_point[b]) != mesh::kInvalid)
        throw InvalidInput(fmt::format(
            "surgery points {} and {} are too close together (vertices {} and {} are adjacent: "
            "their holes would touch)",
            a, b, r.vertex_of_point[a], r.vertex_of_point[b]));

  // 2. Shrink the rings that touch a boundary or another point's ring.
  mesh::TriangleMesh m = input;
  std::vector<char> near(n_in, 0);  // closed neighbourhoods of the points
  for (Index v : r.vertex_of_point) {
    near[v] = 1;
    input.for_each_neighbor(v, [&](Index u) { near[u] = 1; });
  }
  r.rings_refined.assign(n_points, 0);
  for (int k = 0; k < n_points; ++k) {
    const Index v = r.vertex_of_point[k];
    bool touches = false;
    input.for_each_neighbor(v, [&](Index u) {
      if (input.is_boundary_vertex(u)) touches = true;
      input.for_each_neighbor(u, [&](Index w) {
        if (w != v && near[w] &&
            std::find(r.vertex_of_point.begin(), r.vertex_of_point.end(), w) !=
                r.vertex_of_point.end())
          touches = true;  // u is also next to another point: the rings would share u
      });
    });
    // Rings of two points also touch when a ring vertex of one is a ring vertex
    // of the other's neighbour set: checked above through shared ring vertices.
    if (!touches) continue;
    std::vector<Index> ring;
    m.for_each_neighbor(v, [&](Index u) { ring.push_back(u); });
    for (Index u : ring) {
      const Index h = m.find_edge(v, u);
      const Index hi2 = m.is_boundary_halfedge(h) ? m.opposite(h) : h;
      m.split_edge(hi2);
      ++r.rings_refined[k];
    }
  }
  // After shrinking, rings must be disjoint and off the boundary.
  std::vector<int> ring_owner(m.n_vertices(), -1);
  for (int k = 0; k < n_points; ++k) {
    const Index v = r.vertex_of_point[k];
    bool bad = false;
    int other = -1;
    m.for_each_neighbor(v, [&](Index u) {
      if (m.is_boundary_vertex(u)) bad = true;
      if (ring_owner[u] >= 0) other = ring_owner[u];
      ring_owner[u] = k;
    });
    if (bad)
      throw InvalidInput(fmt::format("surgery point {}: its hole would touch a boundary", k));
    if (other >= 0)
      throw InvalidInput(fmt::format(
          "surgery points {} and {} are too close together (their holes would share a vertex)",
          other, k));
  }

  // 3. Remove the fans and the points' vertices.
  std::vector<char> is_point(m.n_vertices(), 0);
  for (Index v : r.vertex_of_point) is_point[v] = 1;
  std::vector<Index> old_to_new(m.n_vertices(), mesh::kInvalid);
  std::vector<Eigen::Vector3d> positions;
  for (Index v = 0; v < m.n_vertices(); ++v)
    if (!is_point[v]) {
      old_to_new[v] = static_cast<Index>(positions.size());
      positions.push_back(m.position(v));
    }
  std::vector<std::array<Index, 3>> tris;
  for (const auto& t : m.triangles()) {
    if (is_point[t[0]] || is_point[t[1]] || is_point[t[2]]) continue;
    tris.push_back({old_to_new[t[0]], old_to_new[t[1]], old_to_new[t[2]]});
  }
  r.mesh = mesh::TriangleMesh(std::move(positions), std::move(tris));
  r.old_to_new.assign(old_to_new.begin(), old_to_new.begin() + n_in);
  // 4. The hole of every point: the boundary loop through its ring.
  const auto loops = topology::boundary_loops(r.mesh);
  for (int k = 0; k < n_points; ++k) {
    Index first = mesh::kInvalid;
    m.for_each_neighbor(r.vertex_of_point[k], [&](Index u) {
      if (first == mesh::kInvalid) first = old_to_new[u];
    });
    auto it = std::find_if(loops.begin(), loops.end(), [&](const std::vector<Index>& l) {
      return std::find(l.begin(), l.end(), first) != l.end();
    });
    if (it == loops.end())
      throw AlgorithmError(fmt::format("surgery point {}: its hole is not a boundary loop", k));
    r.hole_loops.push_back(*it);
  }
  return r;
}

std::vector<std::pair<int, int>> surgery_pairing_prefix(
    int genus, int boundaries, int n_points, const std::vector<std::pair<int, int>>& pairs) {
  // W as labels: cut-loop sides, original boundaries, holes (label 1000000 + point).
  const int originals = boundaries - n_points;
  std::vector<int> W;
  for (int i = 0; i < 2 * genus + originals; ++i) W.push_back(i);
  for (int p = 0; p < n_points; ++p) W.push_back(1000000 + p);
  int next_label = 2000000;
  std::vector<std::pair<int, int>> out;
  for (const auto& [a, b] : pairs) {
    if (W.size() <= 3) break;  // the last pants holds the remaining pair (see surgery_pair_cycles)
    const auto ia = std::find(W.begin(), W.end(), 1000000 + a) - W.begin();
    const auto ib = std::find(W.begin(), W.end(), 1000000 + b) - W.begin();
    const int i = static_cast<int>(std::min(ia, ib)), j = static_cast<int>(std::max(ia, ib));
    out.push_back({i, j});
    W.erase(W.begin() + j);
    W.erase(W.begin() + i);
    W.push_back(next_label++);
  }
  return out;
}

std::vector<int> surgery_pair_cycles(int genus, int boundaries,
                                     const std::vector<std::pair<int, int>>& pairs) {
  const int steps = 2 * genus + boundaries - 3;
  std::vector<int> out;
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    if (static_cast<int>(q) < steps) {
      out.push_back(genus + static_cast<int>(q));  // the cycle of Algorithm 1's step q
      continue;
    }
    // Every step was a pair's: the last pants holds this pair and the cycle
    // of the step before (none when the surface is one pants).
    out.push_back(steps > 0 ? genus + steps - 1 : -1);
  }
  return out;
}

int find_same_loop(const std::vector<std::vector<Index>>& loops, const std::vector<Index>& loop) {
  const std::set<Index> want(loop.begin(), loop.end());
  for (std::size_t j = 0; j < loops.size(); ++j)
    if (loops[j].size() == loop.size() && std::set<Index>(loops[j].begin(), loops[j].end()) == want)
      return static_cast<int>(j);
  return -1;
}

std::vector<int> holes_last_order(const std::vector<std::vector<Index>>& loops,
                                  const std::vector<std::vector<Index>>& hole_loops) {
  std::vector<int> holes;
  for (const auto& hole : hole_loops) {
    holes.push_back(find_same_loop(loops, hole));
    if (holes.back() < 0) throw AlgorithmError("surgery: a hole is not a boundary loop");
  }
  std::vector<int> order;
  for (int j = 0; j < static_cast<int>(loops.size()); ++j)
    if (std::find(holes.begin(), holes.end(), j) == holes.end()) order.push_back(j);
  order.insert(order.end(), holes.begin(), holes.end());
  return order;
}

SurgeryDecomposition decompose_with_surgery(const mesh::TriangleMesh& mesh,
                                            const criteria::Criterion& criterion,
                                            const pd::InitialDecompositionOptions& options,
                                            const SurgeryPlan& plan,
                                            pd::InitialDecompositionStats* stats) {
  SurgeryDecomposition out;
  out.surgery = apply_surgery(mesh, plan);
  const topology::SurfaceType type = topology::compute_topology(out.surgery.mesh).type;
  if (!type.admits_pants_decomposition()) {
    // 2g + b - 2 >= 1 pants are needed: b >= 3 - 2g boundaries.
    const int missing = 3 - 2 * type.genus - type.boundaries;
    throw InvalidInput(fmt::format(
        "after {} surgery points the surface has genus {} and {} boundaries, which admits no "
        "pants decomposition: it needs {} more surgery point{}",
        plan.points.size(), type.genus, type.boundaries, missing, missing == 1 ? "" : "s"));
  }
  // Given loops name input vertices: renumber them like the punched mesh.
  pd::InitialDecompositionOptions o = options;
  for (std::size_t i = 0; i < o.given_loops.size(); ++i)
    for (Index& v : o.given_loops[i]) {
      if (v < 0 || v >= static_cast<Index>(out.surgery.old_to_new.size()))
        continue;  // checked later
      const Index w = out.surgery.old_to_new[v];
      if (w == mesh::kInvalid)
        throw InvalidInput(
            fmt::format("--loops: loop {} passes through surgery point vertex {}", i, v));
      v = w;
    }
  pd::InitialDecomposer d(out.surgery.mesh, criterion, o);
  d.compute_cut_system();
  const int n_points = static_cast<int>(plan.points.size());
  const std::vector<int> order = holes_last_order(d.boundary_loops(), out.surgery.hole_loops);
  std::vector<int> ident(type.genus);
  for (int i = 0; i < type.genus; ++i) ident[i] = i;
  d.reorder_initial_boundaries(ident, std::vector<bool>(type.genus, false), order);
  d.cut_pants(surgery_pairing_prefix(type.genus, type.boundaries, n_points, plan.pairs), false);
  out.decomposition = d.finish(stats);
  for (int p = 0; p < n_points; ++p) out.hole_boundaries.push_back(type.boundaries - n_points + p);
  out.pair_cycles = surgery_pair_cycles(type.genus, type.boundaries, plan.pairs);
  return out;
}

}  // namespace tailor::consistent
