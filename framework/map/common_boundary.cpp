// One boundary polygon for two hexagons (see common_boundary.h).
#include "framework/map/common_boundary.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "framework/core/error.h"
#include "framework/map/edge_insertion.h"

namespace tailor::map {

namespace {

// Two fractions closer than this are one point (exactly: the rounding of
// fractions computed on two surfaces).
constexpr double kSameFraction = 1e-12;

// Inserts the missing fractions of `want` into `hex`, fixing side_fraction.
int insert_fractions(HexagonPatch& hex, const std::array<std::vector<double>, 6>& own,
                     const std::array<std::vector<double>, 6>& want) {
  std::vector<EdgePoint> requests;
  std::vector<double> request_fraction;
  std::vector<int> request_side;
  for (int k = 0; k < 6; ++k) {
    const auto& f = own[k];
    const auto& side = hex.sides[k];
    std::size_t i = 0;
    for (double x : want[k]) {
      while (i + 1 < f.size() && f[i + 1] < x - kSameFraction) ++i;
      if (i + 1 >= f.size()) break;
      if (std::abs(x - f[i]) <= kSameFraction || std::abs(x - f[i + 1]) <= kSameFraction) continue;
      if (!(x > f[i] && x < f[i + 1])) continue;
      requests.push_back({side[i], side[i + 1], (x - f[i]) / (f[i + 1] - f[i])});
      request_fraction.push_back(x);
      request_side.push_back(k);
    }
  }
  // Every boundary vertex gets its fraction (the corners too: 0 at their side).
  hex.side_fraction.assign(hex.mesh.n_vertices(), std::numeric_limits<double>::quiet_NaN());
  for (int k = 0; k < 6; ++k)
    for (std::size_t i = 0; i + 1 < hex.sides[k].size(); ++i)
      hex.side_fraction[hex.sides[k][i]] = own[k][i];
  if (requests.empty()) return 0;
  std::vector<Eigen::Vector3d> positions = hex.mesh.positions();
  std::vector<std::array<Index, 3>> triangles = hex.mesh.triangles();
  const Index old_n = hex.mesh.n_vertices();
  const EdgeInsertion inserted = insert_edge_points(positions, triangles, requests, 0.0);
  hex.mesh = mesh::TriangleMesh(std::move(positions), std::move(triangles));
  const Index n = hex.mesh.n_vertices();
  hex.to_dec.resize(n, mesh::kInvalid);
  hex.pants_vertex.resize(n, mesh::kInvalid);
  hex.side_fraction.resize(n, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t r = 0; r < requests.size(); ++r) {
    if (inserted.vertex[r] < old_n)
      throw AlgorithmError("share_boundary_points: a side point was not inserted");
    hex.side_fraction[inserted.vertex[r]] = request_fraction[r];
  }
  for (int k = 0; k < 6; ++k) {
    std::vector<Index> side;
    const auto& old = hex.sides[k];
    for (std::size_t i = 0; i + 1 < old.size(); ++i) {
      side.push_back(old[i]);
      for (Index v : inserted.inserted_between(old[i], old[i + 1])) side.push_back(v);
    }
    side.push_back(old.back());
    hex.sides[k] = std::move(side);
  }
  return static_cast<int>(requests.size());
}

}  // namespace

std::array<std::vector<double>, 6> side_fractions(const HexagonPatch& hex) {
  std::array<std::vector<double>, 6> out;
  const std::array<double, 6> lengths = hex.side_lengths();
  for (int k = 0; k < 6; ++k) {
    const auto& side = hex.sides[k];
    double acc = 0;
    for (std::size_t i = 0; i < side.size(); ++i) {
      double f = lengths[k] > 0 ? acc / lengths[k] : 0;
      if (i == 0) f = 0;
      if (i + 1 == side.size()) f = 1;
      if (i > 0 && i + 1 < side.size() && side[i] < static_cast<Index>(hex.side_fraction.size()) &&
          std::isfinite(hex.side_fraction[side[i]]))
        f = hex.side_fraction[side[i]];
      out[k].push_back(f);
      if (i + 1 < side.size()) acc += hex.mesh.edge_length(side[i], side[i + 1]);
    }
    // Fractions must increase along the side (a curve map is monotone).
    for (std::size_t i = 1; i < out[k].size(); ++i)
      if (!(out[k][i] > out[k][i - 1]))
        throw AlgorithmError(
            fmt::format("hexagon side {}: its points' fractions do not increase ({} then {})", k,
                        out[k][i - 1], out[k][i]));
  }
  return out;
}

int share_boundary_points(HexagonPatch& a, HexagonPatch& b) {
  if (a.labels != b.labels)
    throw AlgorithmError("share_boundary_points: the hexagons do not correspond");
  const auto fa = side_fractions(a), fb = side_fractions(b);
  return insert_fractions(a, fa, fb) + insert_fractions(b, fb, fa);
}

}  // namespace tailor::map
