// Point insertion on edges: faces at an edge are found through an edge ->
// faces table kept current as faces are split.
#include "framework/map/edge_insertion.h"

#include <algorithm>
#include <cstdint>
#include <map>
#include <unordered_map>

#include "framework/core/error.h"

namespace tailor::map {

namespace {

std::uint64_t key_of(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

}  // namespace

std::vector<Index> EdgeInsertion::inserted_between(Index a, Index b) const {
  if (const auto it = chains.find({a, b}); it != chains.end()) return it->second;
  if (const auto it = chains.find({b, a}); it != chains.end())
    return {it->second.rbegin(), it->second.rend()};
  return {};
}

EdgeInsertion insert_edge_points(std::vector<Eigen::Vector3d>& positions,
                                 std::vector<std::array<Index, 3>>& triangles,
                                 const std::vector<EdgePoint>& points, double snap) {
  EdgeInsertion out;
  out.vertex.assign(points.size(), mesh::kInvalid);
  out.parent_face.resize(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) out.parent_face[f] = static_cast<Index>(f);

  // Requests per edge, as fractions from the edge's first-requested end.
  std::map<std::pair<Index, Index>, std::vector<std::pair<double, int>>> per_edge;
  std::unordered_map<std::uint64_t, std::pair<Index, Index>> oriented;
  for (int r = 0; r < static_cast<int>(points.size()); ++r) {
    const EdgePoint& p = points[r];
    if (p.lambda <= snap) {
      out.vertex[r] = p.a;
      continue;
    }
    if (p.lambda >= 1 - snap) {
      out.vertex[r] = p.b;
      continue;
    }
    auto [it, fresh] = oriented.emplace(key_of(p.a, p.b), std::make_pair(p.a, p.b));
    const auto edge = it->second;
    const double lambda = edge.first == p.a ? p.lambda : 1 - p.lambda;
    per_edge[edge].push_back({lambda, r});
  }
  if (per_edge.empty()) return out;

  std::unordered_multimap<std::uint64_t, Index> faces_at;
  faces_at.reserve(3 * triangles.size());
  for (Index f = 0; f < static_cast<Index>(triangles.size()); ++f)
    for (int i = 0; i < 3; ++i)
      faces_at.emplace(key_of(triangles[f][i], triangles[f][(i + 1) % 3]), f);
  auto erase = [&](Index a, Index b, Index f) {
    auto [lo, hi] = faces_at.equal_range(key_of(a, b));
    for (auto it = lo; it != hi; ++it)
      if (it->second == f) {
        faces_at.erase(it);
        return;
      }
  };

  for (auto& [edge, list] : per_edge) {
    std::sort(list.begin(), list.end());
    const auto [a, b] = edge;
    if (faces_at.count(key_of(a, b)) == 0)
      throw AlgorithmError("insert_edge_points: a point is not on an edge of the mesh");
    std::vector<Index> chain;
    Index current = a;
    double last = -1;
    for (const auto& [lambda, r] : list) {
      if (!chain.empty() && lambda - last <= snap) {  // the same point twice
        out.vertex[r] = chain.back();
        continue;
      }
      last = lambda;
      const Index m = static_cast<Index>(positions.size());
      positions.push_back((1 - lambda) * positions[a] + lambda * positions[b]);
      // Split every face at edge {current, b}.
      std::vector<Index> faces;
      auto [lo, hi] = faces_at.equal_range(key_of(current, b));
      for (auto it = lo; it != hi; ++it) faces.push_back(it->second);
      for (Index f : faces) {
        std::array<Index, 3> t = triangles[f];
        int i = 0;  // rotate so that the edge is t[0] -> t[1]
        while (
            !((t[i] == current && t[(i + 1) % 3] == b) || (t[i] == b && t[(i + 1) % 3] == current)))
          ++i;
        const Index u = t[i], w = t[(i + 1) % 3], c = t[(i + 2) % 3];
        const Index g = static_cast<Index>(triangles.size());
        erase(u, w, f);
        erase(w, c, f);
        triangles[f] = {u, m, c};
        triangles.push_back({m, w, c});
        out.parent_face.push_back(out.parent_face[f]);
        faces_at.emplace(key_of(u, m), f);
        faces_at.emplace(key_of(m, c), f);
        faces_at.emplace(key_of(m, c), g);
        faces_at.emplace(key_of(m, w), g);
        faces_at.emplace(key_of(w, c), g);
      }
      chain.push_back(m);
      out.vertex[r] = m;
      current = m;
    }
    out.chains[edge] = chain;
  }
  return out;
}

std::vector<Index> splice_curve(const std::vector<Index>& curve, const EdgeInsertion& insertion) {
  std::vector<Index> out;
  const std::size_t n = curve.size();
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(curve[i]);
    for (Index v : insertion.inserted_between(curve[i], curve[(i + 1) % n])) out.push_back(v);
  }
  return out;
}

}  // namespace tailor::map
