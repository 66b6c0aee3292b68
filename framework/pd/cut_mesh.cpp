// Cutting along edges via a union-find over face corners (see cut_mesh.h):
// corners at a vertex are merged across every uncut interior edge; each
// resulting class is one vertex of the cut mesh. Only a vertex on a cut edge
// can split, so only the corners at such vertices take part; every other
// vertex keeps its id and its corners untouched (most of the mesh: a cut
// touches a few cycles' vertices).
#include "framework/pd/cut_mesh.h"

#include <algorithm>
#include <numeric>
#include <queue>
#include <unordered_set>

#include "framework/core/error.h"
#include "framework/core/profile.h"

namespace tailor::pd {

std::vector<std::pair<Index, Index>> edges_of(const std::vector<Index>& v, bool closed) {
  std::vector<std::pair<Index, Index>> e;
  for (std::size_t i = 0; i + 1 < v.size(); ++i) e.emplace_back(v[i], v[i + 1]);
  if (closed && v.size() > 2) e.emplace_back(v.back(), v.front());
  return e;
}

CutResult cut_along_edges(const TriangleMesh& m,
                          const std::vector<std::pair<Index, Index>>& edges) {
  const core::ScopedTimer timer("cut_along_edges");
  const Index nh = m.n_halfedges();
  const Index nv = m.n_vertices();
  std::vector<char> is_cut(nh, 0);
  std::vector<char> on_cut(nv, 0);  // endpoint of a cut edge: its corners may split
  for (const auto& [a, b] : edges) {
    const Index h = m.find_edge(a, b);
    if (h == mesh::kInvalid) throw AlgorithmError("cut_along_edges: not an edge of the mesh");
    is_cut[h] = 1;
    const Index o = m.opposite(h);
    if (o != mesh::kInvalid) is_cut[o] = 1;
    on_cut[a] = on_cut[b] = 1;
  }
  // Union-find over corners (corner c = halfedge c, at vertex tail(c)).
  std::vector<Index> parent(nh);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto unite = [&](Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  for (Index h = 0; h < nh; ++h) {
    const Index o = m.opposite(h);
    if (o == mesh::kInvalid || o < h || is_cut[h]) continue;
    // h: a->b in face f, o: b->a in face g. Corner of a in f is h; in g it is next(o).
    if (on_cut[m.tail(h)]) unite(h, TriangleMesh::next(o));
    if (on_cut[m.tail(o)]) unite(TriangleMesh::next(h), o);
  }
  // Assign ids: the first class seen at a vertex keeps its id.
  std::vector<Index> class_id(nh, mesh::kInvalid);
  std::vector<Index> first_root(nv, mesh::kInvalid);
  std::vector<Index> to_parent(nv);
  std::iota(to_parent.begin(), to_parent.end(), 0);
  Index next_id = nv;
  std::vector<std::array<Index, 3>> tris = m.triangles();
  for (Index c = 0; c < nh; ++c) {
    if (!on_cut[m.tail(c)]) continue;  // one class: the vertex itself (tris already say so)
    const Index root = find(c);
    if (class_id[root] == mesh::kInvalid) {
      const Index v = m.tail(c);
      if (first_root[v] == mesh::kInvalid) {
        first_root[v] = root;
        class_id[root] = v;
      } else {
        class_id[root] = next_id++;
        to_parent.push_back(v);
      }
    }
    tris[c / 3][c % 3] = class_id[root];
  }
  std::vector<Eigen::Vector3d> positions(next_id);
  for (Index v = 0; v < next_id; ++v) positions[v] = m.position(to_parent[v]);
  // Twins are the parent's, except across the cut.
  std::vector<Index> opposite(nh);
  for (Index h = 0; h < nh; ++h) opposite[h] = is_cut[h] ? mesh::kInvalid : m.opposite(h);
  CutResult r{TriangleMesh(std::move(positions), std::move(tris), std::move(opposite)),
              std::move(to_parent)};
  return r;
}

std::vector<int> face_components(const TriangleMesh& m, int* count) {
  std::vector<int> comp(m.n_faces(), -1);
  int n = 0;
  std::vector<Index> stack;
  for (Index f0 = 0; f0 < m.n_faces(); ++f0) {
    if (comp[f0] >= 0) continue;
    comp[f0] = n;
    stack.push_back(f0);
    while (!stack.empty()) {
      const Index f = stack.back();
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        const Index o = m.opposite(3 * f + i);
        if (o == mesh::kInvalid) continue;
        const Index g = TriangleMesh::face(o);
        if (comp[g] < 0) {
          comp[g] = n;
          stack.push_back(g);
        }
      }
    }
    ++n;
  }
  if (count) *count = n;
  return comp;
}

}  // namespace tailor::pd
