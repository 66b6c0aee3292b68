// Surfaces for decomposition tests: generated genus-g meshes and the same
// with holes punched (faces removed), so every (g, b) type can be built.
#pragma once

#include <map>
#include <vector>

#include "framework/generate/genus_surface.h"
#include "framework/mesh/triangle_mesh.h"

namespace tailor::testing {

inline mesh::TriangleMesh generated_surface(int genus, std::int64_t vertices) {
  auto s = generate::generate_genus_surface({.genus = genus, .target_vertices = vertices});
  return mesh::TriangleMesh(std::move(s.positions), std::move(s.triangles));
}

/// Removes `holes` well-separated single faces (and unreferenced vertices
/// stay referenced: a face removal keeps all its vertices), giving `holes`
/// boundary loops of 3 edges each.
inline mesh::TriangleMesh with_holes(const mesh::TriangleMesh& m, int holes) {
  std::vector<std::array<mesh::Index, 3>> tris = m.triangles();
  std::vector<char> used(m.n_vertices(), 0), removed(tris.size(), 0);
  int made = 0;
  for (std::size_t f = 0; f < tris.size() && made < holes; f += tris.size() / (holes + 1) + 1) {
    std::size_t g = f;
    // Find a face none of whose vertices (or their neighbours) touches an earlier hole.
    while (g < tris.size()) {
      bool ok = true;
      for (mesh::Index v : tris[g]) {
        if (used[v]) ok = false;
        m.for_each_neighbor(v, [&](mesh::Index u) { ok = ok && !used[u]; });
      }
      if (ok) break;
      ++g;
    }
    if (g >= tris.size()) break;
    removed[g] = 1;
    for (mesh::Index v : tris[g]) {
      used[v] = 1;
      m.for_each_neighbor(v, [&](mesh::Index u) { used[u] = 1; });
    }
    ++made;
  }
  std::vector<std::array<mesh::Index, 3>> kept;
  for (std::size_t f = 0; f < tris.size(); ++f)
    if (!removed[f]) kept.push_back(tris[f]);
  return mesh::TriangleMesh(m.positions(), std::move(kept));
}

/// An icosphere-like closed genus-0 surface: the genus-1 generator cannot
/// give one, so use an octahedron subdivided `levels` times, projected to
/// the unit sphere.
inline mesh::TriangleMesh sphere(int levels) {
  std::vector<Eigen::Vector3d> p = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                    {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  std::vector<std::array<mesh::Index, 3>> t = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                               {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<mesh::Index, mesh::Index>, mesh::Index> mid;
    auto midpoint = [&](mesh::Index a, mesh::Index b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      p.push_back((p[a] + p[b]).normalized());
      return mid[key] = static_cast<mesh::Index>(p.size() - 1);
    };
    std::vector<std::array<mesh::Index, 3>> next;
    for (auto [a, b, c] : t) {
      const mesh::Index ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.push_back({a, ab, ca});
      next.push_back({ab, b, bc});
      next.push_back({ca, bc, c});
      next.push_back({ab, bc, ca});
    }
    t = std::move(next);
  }
  return mesh::TriangleMesh(std::move(p), std::move(t));
}

}  // namespace tailor::testing
