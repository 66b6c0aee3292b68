// Topological invariants (see topology.h).
#include "framework/topology/topology.h"

#include <algorithm>

#include <fmt/format.h>

namespace tailor::topology {

std::vector<std::vector<Index>> boundary_loops(const mesh::TriangleMesh& m) {
  std::vector<std::vector<Index>> loops;
  std::vector<char> seen(m.n_vertices(), 0);
  for (Index v = 0; v < m.n_vertices(); ++v) {
    if (!m.is_boundary_vertex(v) || seen[v]) continue;
    std::vector<Index> loop;
    Index u = v;
    do {
      seen[u] = 1;
      loop.push_back(u);
      u = m.head(m.vertex_halfedge(u));  // the outgoing boundary halfedge
    } while (u != v && !seen[u]);
    loops.push_back(std::move(loop));  // starts at its smallest id: v is the first unseen
  }
  return loops;
}

std::string SurfaceType::name() const {
  if (genus == 0 && boundaries == 0) return "sphere";
  if (genus == 0 && boundaries == 1) return "disk";
  if (genus == 0 && boundaries == 2) return "annulus";
  if (genus == 1 && boundaries == 0) return "torus";
  return fmt::format("({}, {}) surface", genus, boundaries);
}

std::string SurfaceType::why_no_decomposition() const {
  if (admits_pants_decomposition()) return "";
  return fmt::format(
      "a {} (genus {}, {} boundaries) admits no pants decomposition: it has 3g+b-3 = {} cycles "
      "and 2g+b-2 = {} pants (a decomposition needs 2g+b-2 >= 1 and is impossible for sphere, "
      "disk, annulus and torus)",
      name(), genus, boundaries, 3 * genus + boundaries - 3, 2 * genus + boundaries - 2);
}

Topology compute_topology(const mesh::TriangleMesh& m) {
  Topology t;
  t.vertices = m.n_vertices();
  t.edges = m.n_edges();
  t.faces = m.n_faces();
  t.euler_characteristic = t.vertices - t.edges + t.faces;
  t.boundary_loops = boundary_loops(m);
  for (const auto& loop : t.boundary_loops) {
    double len = 0;
    for (std::size_t i = 0; i < loop.size(); ++i)
      len += m.edge_length(loop[i], loop[(i + 1) % loop.size()]);
    t.boundary_lengths.push_back(len);
  }
  t.type.boundaries = static_cast<int>(t.boundary_loops.size());
  t.type.genus = (2 - t.euler_characteristic - t.type.boundaries) / 2;
  return t;
}

}  // namespace tailor::topology
