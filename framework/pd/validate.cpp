// Independent pants-decomposition check (see validate.h).
#include "framework/pd/validate.h"

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "framework/core/error.h"
#include "framework/pd/cut_mesh.h"
#include "framework/topology/topology.h"

namespace tailor::pd {

ValidationReport validate_decomposition(const mesh::TriangleMesh& m,
                                        const std::vector<std::vector<Index>>& cycles,
                                        const std::vector<Pants>* claimed,
                                        const std::vector<std::vector<Index>>* boundary_loops) {
  ValidationReport r;
  const topology::Topology topo = topology::compute_topology(m);
  r.genus = topo.type.genus;
  r.boundaries = topo.type.boundaries;
  r.n_cycles = static_cast<int>(cycles.size());
  auto fail = [&](std::string why) {
    r.valid = false;
    r.reason = std::move(why);
    return r;
  };
  if (!topo.type.admits_pants_decomposition()) return fail(topo.type.why_no_decomposition());
  const int want_cycles = topo.type.n_cycles(), want_pants = topo.type.n_pants();
  if (r.n_cycles != want_cycles)
    return fail(fmt::format("{} cycles, but a (g={}, b={}) surface needs 3g+b-3 = {}", r.n_cycles,
                            r.genus, r.boundaries, want_cycles));
  std::vector<int> owner(m.n_vertices(), -1), pos(m.n_vertices(), -1);
  for (int c = 0; c < r.n_cycles; ++c) {
    const auto& cyc = cycles[c];
    if (cyc.size() < 3)
      return fail(fmt::format("cycle {} has {} vertices (at least 3 needed)", c, cyc.size()));
    for (std::size_t k = 0; k < cyc.size(); ++k) {
      const Index v = cyc[k];
      if (v < 0 || v >= m.n_vertices())
        return fail(
            fmt::format("cycle {} uses vertex {}, out of range 0..{}", c, v, m.n_vertices() - 1));
      if (owner[v] == c)
        return fail(fmt::format("cycle {} is not simple: vertex {} repeats", c, v));
      if (owner[v] >= 0)
        return fail(
            fmt::format("cycles {} and {} are not disjoint: both use vertex {}", owner[v], c, v));
      if (m.is_boundary_vertex(v))
        return fail(fmt::format("cycle {} touches the mesh boundary at vertex {}", c, v));
      owner[v] = c;
      pos[v] = static_cast<int>(k);
    }
    for (std::size_t k = 0; k < cyc.size(); ++k)
      if (m.find_edge(cyc[k], cyc[(k + 1) % cyc.size()]) == mesh::kInvalid)
        return fail(
            fmt::format("cycle {} is not along mesh edges: vertices {} and {} are not adjacent", c,
                        cyc[k], cyc[(k + 1) % cyc.size()]));
  }
  std::vector<std::pair<Index, Index>> edges;
  for (const auto& cyc : cycles) {
    const auto e = edges_of(cyc, true);
    edges.insert(edges.end(), e.begin(), e.end());
  }
  const CutResult cut = cut_along_edges(m, edges);
  int n_comp = 0;
  r.face_patch = face_components(cut.mesh, &n_comp);
  r.n_patches = n_comp;
  if (n_comp != want_pants)
    return fail(fmt::format("cutting along the cycles leaves {} patches, but {} pants are needed",
                            n_comp, want_pants));
  // Per patch: V, E, F and boundary loops.
  const mesh::TriangleMesh& cm = cut.mesh;
  std::vector<long> V(n_comp, 0), E(n_comp, 0), F(n_comp, 0);
  std::vector<int> vertex_comp(cm.n_vertices(), -1);
  for (Index f = 0; f < cm.n_faces(); ++f) {
    const int p = r.face_patch[f];
    ++F[p];
    for (int i = 0; i < 3; ++i) {
      const Index h = 3 * f + i;
      const Index o = cm.opposite(h);
      if (o == mesh::kInvalid || h < o) ++E[p];
      const Index v = cm.tail(h);
      if (vertex_comp[v] < 0) {
        vertex_comp[v] = p;
        ++V[p];
      }
    }
  }
  std::vector<int> n_loops(n_comp, 0);
  r.patch_slots.assign(n_comp, {});
  std::vector<int> boundary_of(m.n_vertices(), -1);
  for (std::size_t b = 0; b < topo.boundary_loops.size(); ++b)
    for (Index v : topo.boundary_loops[b]) boundary_of[v] = static_cast<int>(b);
  if (boundary_loops) {
    // The given order must list exactly the mesh's boundary loops.
    if (boundary_loops->size() != topo.boundary_loops.size())
      return fail(fmt::format("{} boundary loops listed, the mesh has {}", boundary_loops->size(),
                              topo.boundary_loops.size()));
    std::vector<int> order(topo.boundary_loops.size(), -1);
    for (std::size_t j = 0; j < boundary_loops->size(); ++j) {
      const auto& loop = (*boundary_loops)[j];
      const int b =
          loop.empty() || loop[0] < 0 || loop[0] >= m.n_vertices() ? -1 : boundary_of[loop[0]];
      if (b < 0 || order[b] >= 0 || loop.size() != topo.boundary_loops[b].size())
        return fail(fmt::format("listed boundary loop {} is not a boundary loop of the mesh", j));
      for (Index v : loop)
        if (v < 0 || v >= m.n_vertices() || boundary_of[v] != b)
          return fail(fmt::format("listed boundary loop {} is not a boundary loop of the mesh", j));
      order[b] = static_cast<int>(j);
    }
    for (Index v = 0; v < m.n_vertices(); ++v)
      if (boundary_of[v] >= 0) boundary_of[v] = order[boundary_of[v]];
  }
  for (const auto& loop : topology::boundary_loops(cm)) {
    const int p = vertex_comp[loop[0]];
    ++n_loops[p];
    const Index b0 = cut.to_parent[loop[0]], b1 = cut.to_parent[loop[1]];
    BoundaryRef ref;
    if (boundary_of[b0] >= 0) {
      ref.boundary = boundary_of[b0];
    } else if (owner[b0] >= 0) {
      const auto& cyc = cycles[owner[b0]];
      const std::size_t n = cyc.size(), k = pos[b0];
      ref.cycle = owner[b0];
      ref.side = cyc[(k + 1) % n] == b1 ? +1 : -1;
    }
    r.patch_slots[p].push_back(ref);
  }
  for (int p = 0; p < n_comp; ++p) {
    const long chi = V[p] - E[p] + F[p];
    if (chi != -1 || n_loops[p] != 3)
      return fail(
          fmt::format("patch {} is not a pants: Euler characteristic {} (want -1) and {} boundary "
                      "loops (want 3)",
                      p, chi, n_loops[p]));
  }
  if (claimed) {
    if (static_cast<int>(claimed->size()) != n_comp)
      return fail(fmt::format("the file lists {} pants but the cycles cut {} patches",
                              claimed->size(), n_comp));
    std::set<std::set<BoundaryRef>> actual;
    for (const auto& s : r.patch_slots) actual.insert({s.begin(), s.end()});
    for (std::size_t p = 0; p < claimed->size(); ++p) {
      const auto& slots = (*claimed)[p].slots;
      if (!actual.count({slots.begin(), slots.end()}))
        return fail(
            fmt::format("pants {} of the file does not match any patch cut by the cycles", p));
    }
  }
  r.valid = true;
  return r;
}

std::vector<int> pants_of_faces(const ValidationReport& r, const std::vector<Pants>& pants) {
  auto canonical = [](std::vector<BoundaryRef> slots) {
    for (auto& x : slots)
      if (!x.is_cycle()) x.side = 0;
    std::sort(slots.begin(), slots.end());
    return slots;
  };
  std::vector<int> pants_of_patch(r.patch_slots.size(), -1);
  std::vector<char> taken(pants.size(), 0);
  for (std::size_t i = 0; i < r.patch_slots.size(); ++i) {
    const std::vector<BoundaryRef> a = canonical(r.patch_slots[i]);
    for (std::size_t p = 0; p < pants.size() && pants_of_patch[i] < 0; ++p)
      if (!taken[p] &&
          a == canonical(std::vector<BoundaryRef>(pants[p].slots.begin(), pants[p].slots.end())))
        pants_of_patch[i] = static_cast<int>(p), taken[p] = 1;
    if (pants_of_patch[i] < 0) throw InvalidInput("a patch matches none of the recorded pants");
  }
  std::vector<int> out(r.face_patch.size());
  for (std::size_t f = 0; f < out.size(); ++f) out[f] = pants_of_patch[r.face_patch[f]];
  return out;
}

}  // namespace tailor::pd
