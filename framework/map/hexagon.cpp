// Slicing pants into hexagons and laying their corners out.
#include "framework/map/hexagon.h"

#include <algorithm>
#include <numbers>
#include <unordered_map>

#include <fmt/format.h>

#include "framework/core/error.h"
#include "framework/pd/cut_mesh.h"
#include "framework/topology/topology.h"

namespace tailor::map {

std::array<double, 6> HexagonPatch::side_lengths() const {
  std::array<double, 6> l{};
  for (int k = 0; k < 6; ++k)
    for (std::size_t i = 0; i + 1 < sides[k].size(); ++i)
      l[k] += mesh.edge_length(sides[k][i], sides[k][i + 1]);
  return l;
}

std::array<HexagonPatch, 2> slice_pants(const PantsPatch& pants, const Seams& seams) {
  std::vector<std::pair<Index, Index>> cut_edges;
  std::unordered_map<Index, int> label_of;  // pants vertex -> corner label
  for (int s = 0; s < 3; ++s) {
    for (const auto& e : pd::edges_of(seams[s], false)) cut_edges.push_back(e);
    label_of[seams[s].front()] = 2 * s;
    label_of[seams[s].back()] = 2 * s + 1;
  }
  const pd::CutResult cut = pd::cut_along_edges(pants.mesh, cut_edges);
  int n_components = 0;
  const std::vector<int> component = pd::face_components(cut.mesh, &n_components);
  if (n_components != 2)
    throw AlgorithmError(
        fmt::format("pants {}: the seams cut it into {} pieces, not 2", pants.pants, n_components));
  std::array<HexagonPatch, 2> out;
  for (int c = 0; c < 2; ++c) {
    HexagonPatch& hex = out[c];
    std::vector<Index> faces, in_cut;
    for (Index f = 0; f < cut.mesh.n_faces(); ++f)
      if (component[f] == c) faces.push_back(f);
    hex.mesh = submesh(cut.mesh, faces, &in_cut);
    for (Index v : in_cut) {
      hex.pants_vertex.push_back(cut.to_parent[v]);
      hex.to_dec.push_back(pants.to_dec[cut.to_parent[v]]);
    }
    const auto loops = topology::boundary_loops(hex.mesh);
    if (loops.size() != 1)
      throw AlgorithmError(
          fmt::format("pants {}: a hexagon has {} boundaries, not 1", pants.pants, loops.size()));
    const auto& loop = loops[0];
    std::vector<std::size_t> corner_at;
    for (std::size_t i = 0; i < loop.size(); ++i)
      if (label_of.count(hex.pants_vertex[loop[i]])) corner_at.push_back(i);
    if (corner_at.size() != 6)
      throw AlgorithmError(
          fmt::format("pants {}: a hexagon has {} corners, not 6", pants.pants, corner_at.size()));
    // Start at label 0.
    std::size_t first = 0;
    for (std::size_t k = 0; k < 6; ++k)
      if (label_of[hex.pants_vertex[loop[corner_at[k]]]] == 0) first = k;
    const std::size_t n = loop.size();
    for (int k = 0; k < 6; ++k) {
      const std::size_t i0 = corner_at[(first + k) % 6], i1 = corner_at[(first + k + 1) % 6];
      hex.corners[k] = loop[i0];
      hex.labels[k] = label_of[hex.pants_vertex[loop[i0]]];
      for (std::size_t i = i0;; i = (i + 1) % n) {
        hex.sides[k].push_back(loop[i]);
        if (i == i1) break;
      }
    }
  }
  return out;
}

HexagonLayout parse_hexagon_layout(const std::string& name) {
  for (HexagonLayout l : kAllHexagonLayouts)
    if (to_string(l) == name) return l;
  throw InvalidInput(
      fmt::format("unknown hexagon layout '{}' (choose regular, arc-length or optimized)", name));
}

std::string to_string(HexagonLayout layout) {
  switch (layout) {
    case HexagonLayout::Regular:
      return "regular";
    case HexagonLayout::ArcLength:
      return "arc-length";
    case HexagonLayout::Optimized:
      return "optimized";
  }
  return "?";
}

namespace {
Corners on_circle(const std::array<double, 6>& fractions) {
  Corners c;
  double angle = 0;
  for (int k = 0; k < 6; ++k) {
    c[k] = {std::cos(angle), std::sin(angle)};
    angle += 2 * std::numbers::pi * fractions[k];
  }
  return c;
}
}  // namespace

Corners regular_corners() {
  std::array<double, 6> f;
  f.fill(1.0 / 6);
  return on_circle(f);
}

Corners arc_length_corners(const std::array<double, 6>& la, const std::array<double, 6>& lb) {
  double sa = 0, sb = 0;
  for (int k = 0; k < 6; ++k) sa += la[k], sb += lb[k];
  std::array<double, 6> f;
  for (int k = 0; k < 6; ++k) f[k] = 0.5 * (la[k] / sa + lb[k] / sb);
  return on_circle(f);
}

bool is_simple_ccw(const Corners& corners) { return is_simple_ccw(straight_shape(corners)); }

HexagonShape straight_shape(const Corners& corners) {
  HexagonShape s;
  s.corners = corners;
  for (int k = 0; k < 6; ++k) s.controls[k] = 0.5 * (corners[k] + corners[(k + 1) % 6]);
  return s;
}

std::vector<Eigen::Vector2d> outline(const HexagonShape& shape, int samples) {
  std::vector<Eigen::Vector2d> out;
  for (int k = 0; k < 6; ++k)
    for (int i = 0; i < samples; ++i) {
      const double s = static_cast<double>(i) / samples;
      out.push_back((1 - s) * (1 - s) * shape.corners[k] + 2 * s * (1 - s) * shape.controls[k] +
                    s * s * shape.corners[(k + 1) % 6]);
    }
  return out;
}

bool is_simple_ccw(const HexagonShape& shape) {
  const std::vector<Eigen::Vector2d> p = outline(shape);
  const std::size_t n = p.size();
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
  };
  double area = 0;
  for (std::size_t i = 0; i < n; ++i) area += cross(p[i], p[(i + 1) % n]);
  if (!(area > 0)) return false;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      const Eigen::Vector2d a = p[i], r = p[(i + 1) % n] - a, b = p[j], s = p[(j + 1) % n] - b;
      const double d = cross(r, s);
      if (d == 0) continue;
      const double t = cross(b - a, s) / d, u = cross(b - a, r) / d;
      if (t > 0 && t < 1 && u > 0 && u < 1) return false;
    }
  return true;
}

}  // namespace tailor::map
