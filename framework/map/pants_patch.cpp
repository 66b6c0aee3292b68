// Cutting a decomposition into its pants, with boundaries named by slot and
// curve (see pants_patch.h).
#include "framework/map/pants_patch.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>

#include <fmt/format.h>

#include "framework/core/error.h"
#include "framework/pd/cut_mesh.h"
#include "framework/topology/topology.h"

namespace tailor::map {

namespace {

std::uint64_t edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

}  // namespace

mesh::TriangleMesh submesh(const mesh::TriangleMesh& m, const std::vector<Index>& faces,
                           std::vector<Index>* parent) {
  std::unordered_map<Index, Index> local;
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<Index, 3>> triangles;
  if (parent) parent->clear();
  for (Index f : faces) {
    std::array<Index, 3> t;
    for (int i = 0; i < 3; ++i) {
      const Index v = m.triangle(f)[i];
      const auto [it, fresh] = local.emplace(v, static_cast<Index>(positions.size()));
      if (fresh) {
        positions.push_back(m.position(v));
        if (parent) parent->push_back(v);
      }
      t[i] = it->second;
    }
    triangles.push_back(t);
  }
  return mesh::TriangleMesh(std::move(positions), std::move(triangles));
}

CurveSet decomposition_curves(const pd::Decomposition& dec, const mesh::TriangleMesh& mesh) {
  CurveSet set;
  set.n_cycles = static_cast<int>(dec.cycles.size());
  set.curves = dec.cycles;
  for (const auto& loop : dec.boundary_loops) {
    std::vector<Index> curve = loop;
    // Surface on the left: a->b must be a boundary halfedge.
    if (curve.size() >= 2) {
      const Index h = mesh.find_halfedge(curve[0], curve[1]);
      if (h == mesh::kInvalid || !mesh.is_boundary_halfedge(h))
        std::reverse(curve.begin() + 1, curve.end());
    }
    set.curves.push_back(std::move(curve));
  }
  return set;
}

std::vector<PantsPatch> extract_pants(const pd::Decomposition& dec, const mesh::TriangleMesh& mesh,
                                      const CurveSet& curves) {
  // Directed edge of every curve: key -> (curve, tail vertex).
  std::unordered_map<std::uint64_t, std::pair<int, Index>> curve_edge;
  std::vector<std::pair<Index, Index>> cycle_edges;
  for (int k = 0; k < static_cast<int>(curves.curves.size()); ++k) {
    const auto& c = curves.curves[k];
    for (std::size_t i = 0; i < c.size(); ++i) {
      const Index a = c[i], b = c[(i + 1) % c.size()];
      curve_edge[edge_key(a, b)] = {k, a};
      if (curves.is_cycle(k)) cycle_edges.emplace_back(a, b);
    }
  }
  const pd::CutResult cut = pd::cut_along_edges(mesh, cycle_edges);
  const int n_pants = static_cast<int>(dec.pants.size());
  std::vector<std::vector<Index>> faces_of(n_pants);
  for (Index f = 0; f < static_cast<Index>(dec.face_patch.size()); ++f)
    faces_of[dec.face_patch[f]].push_back(f);

  std::vector<PantsPatch> out(n_pants);
  for (int p = 0; p < n_pants; ++p) {
    PantsPatch& patch = out[p];
    patch.pants = p;
    std::vector<Index> in_cut;
    patch.mesh = submesh(cut.mesh, faces_of[p], &in_cut);
    for (Index v : in_cut) patch.to_dec.push_back(cut.to_parent[v]);

    const auto loops = topology::boundary_loops(patch.mesh);
    if (loops.size() != 3)
      throw AlgorithmError(fmt::format("pants {} has {} boundaries, not 3", p, loops.size()));
    std::array<bool, 3> used{false, false, false};
    for (const auto& loop : loops) {
      const Index a = patch.to_dec[loop[0]], b = patch.to_dec[loop[1]];
      const auto it = curve_edge.find(edge_key(a, b));
      if (it == curve_edge.end())
        throw AlgorithmError(fmt::format("pants {}: a boundary lies on no cycle or boundary", p));
      const int k = it->second.first;
      const bool along = it->second.second == a;  // loop runs with the curve
      pd::BoundaryRef ref;
      if (curves.is_cycle(k)) {
        ref.cycle = k;
        ref.side = along ? +1 : -1;
      } else {
        ref.boundary = k - curves.n_cycles;
      }
      int slot = -1;
      for (int s = 0; s < 3; ++s) {
        const pd::BoundaryRef& r = dec.pants[p].slots[s];
        const bool same = ref.is_cycle() ? (r.cycle == ref.cycle && r.side == ref.side)
                                         : (!r.is_cycle() && r.boundary == ref.boundary);
        if (same && !used[s]) slot = s;
      }
      if (slot < 0)
        throw AlgorithmError(fmt::format("pants {}: a boundary is not one of its slots", p));
      used[slot] = true;
      patch.curve[slot] = k;
      patch.reversed[slot] = !along;
      // The loop in the curve's order, starting at the curve's vertex 0.
      const auto& curve = curves.curves[k];
      const std::size_t n = loop.size();
      if (n != curve.size())
        throw AlgorithmError(fmt::format("pants {}: boundary {} is not the whole curve", p, slot));
      std::size_t start = n;
      for (std::size_t i = 0; i < n; ++i)
        if (patch.to_dec[loop[i]] == curve[0]) start = i;
      if (start == n) throw AlgorithmError(fmt::format("pants {}: curve start not found", p));
      std::vector<Index>& cv = patch.curve_vertices[slot];
      cv.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        cv[i] = along ? loop[(start + i) % n] : loop[(start + n - i) % n];
      for (std::size_t i = 0; i < n; ++i)
        if (patch.to_dec[cv[i]] != curve[i])
          throw AlgorithmError(
              fmt::format("pants {}: boundary {} does not follow its curve", p, slot));
    }
  }
  return out;
}

namespace {
// Splits the interior edges for which keep(tail, head) holds.
template <class Keep>
int split_interior(Patch& patch, Keep&& keep) {
  mesh::TriangleMesh& m = patch.mesh;
  std::vector<std::pair<Index, Index>> chords;
  for (Index h = 0; h < m.n_halfedges(); ++h) {
    const Index o = m.opposite(h);
    if (o == mesh::kInvalid || o < h) continue;
    if (keep(m.tail(h), m.head(h))) chords.emplace_back(m.tail(h), m.head(h));
  }
  for (const auto& [a, b] : chords) {
    const Index h = m.find_edge(a, b);  // still an edge: only other edges were split
    m.split_edge(h);
    patch.to_dec.push_back(mesh::kInvalid);
  }
  return static_cast<int>(chords.size());
}
}  // namespace

int split_boundary_chords(Patch& patch) {
  const mesh::TriangleMesh& m = patch.mesh;
  return split_interior(
      patch, [&](Index a, Index b) { return m.is_boundary_vertex(a) && m.is_boundary_vertex(b); });
}

int split_interior_edges(Patch& patch) {
  return split_interior(patch, [](Index, Index) { return true; });
}

}  // namespace tailor::map
