// Halfedge connectivity construction and edge splitting for TriangleMesh.
#include "framework/mesh/triangle_mesh.h"

#include <algorithm>
#include <cassert>
#include <numeric>

namespace tailor::mesh {

TriangleMesh::TriangleMesh(std::vector<Eigen::Vector3d> positions,
                           std::vector<std::array<Index, 3>> triangles)
    : positions_(std::move(positions)), triangles_(std::move(triangles)) {
  build_connectivity();
}

TriangleMesh::TriangleMesh(std::vector<Eigen::Vector3d> positions,
                           std::vector<std::array<Index, 3>> triangles, std::vector<Index> opposite)
    : positions_(std::move(positions)),
      triangles_(std::move(triangles)),
      opposite_(std::move(opposite)) {
  assert(static_cast<Index>(opposite_.size()) == n_halfedges());
  build_vertex_tables();
}

void TriangleMesh::build_vertex_tables() {
  const Index nh = n_halfedges();
  vertex_halfedge_.assign(n_vertices(), kInvalid);
  is_boundary_vertex_.assign(n_vertices(), 0);
  n_edges_ = 0;
  for (Index h = 0; h < nh; ++h) {
    const Index o = opposite_[h];
    if (o == kInvalid || h < o) ++n_edges_;
    const Index v = tail(h);
    if (o == kInvalid) {
      vertex_halfedge_[v] = h;
      is_boundary_vertex_[v] = 1;
    } else if (vertex_halfedge_[v] == kInvalid) {
      vertex_halfedge_[v] = h;
    }
  }
}

void TriangleMesh::build_connectivity() {
  const Index nh = n_halfedges();
  const Index nv = n_vertices();
  opposite_.assign(nh, kInvalid);
  vertex_halfedge_.assign(nv, kInvalid);
  is_boundary_vertex_.assign(nv, 0);

  // Sort halfedges by (min vertex, max vertex) to pair twins without hashing:
  // a counting sort on the smaller endpoint, then a short scan per bucket.
  std::vector<Index> bucket_start(nv + 1, 0);
  for (Index h = 0; h < nh; ++h) ++bucket_start[std::min(tail(h), head(h)) + 1];
  std::partial_sum(bucket_start.begin(), bucket_start.end(), bucket_start.begin());
  std::vector<Index> order(nh);
  {
    std::vector<Index> fill(bucket_start.begin(), bucket_start.end() - 1);
    for (Index h = 0; h < nh; ++h) order[fill[std::min(tail(h), head(h))]++] = h;
  }
  n_edges_ = 0;
  for (Index v = 0; v < nv; ++v) {
    const Index b = bucket_start[v], e = bucket_start[v + 1];
    for (Index i = b; i < e; ++i) {
      const Index h = order[i];
      if (opposite_[h] != kInvalid) continue;
      const Index other = std::max(tail(h), head(h));
      bool paired = false;
      for (Index j = i + 1; j < e; ++j) {
        const Index g = order[j];
        if (opposite_[g] == kInvalid && std::max(tail(g), head(g)) == other && tail(g) == head(h)) {
          opposite_[h] = g;
          opposite_[g] = h;
          paired = true;
          break;
        }
      }
      (void)paired;
      ++n_edges_;
    }
  }
  // Edges counted once per unpaired-or-first halfedge: paired ones were
  // skipped via the opposite_ check, so n_edges_ is the undirected count.
  for (Index h = 0; h < nh; ++h) {
    const Index v = tail(h);
    if (opposite_[h] == kInvalid) {
      vertex_halfedge_[v] = h;
      is_boundary_vertex_[v] = 1;
    } else if (vertex_halfedge_[v] == kInvalid) {
      vertex_halfedge_[v] = h;
    }
  }
}

Index TriangleMesh::find_halfedge(Index v, Index u) const {
  const Index start = vertex_halfedge_[v];
  if (start == kInvalid) return kInvalid;
  Index h = start;
  do {
    if (head(h) == u) return h;
    h = rotate_ccw(h);
  } while (h != kInvalid && h != start);
  return kInvalid;
}

Index TriangleMesh::find_edge(Index v, Index u) const {
  Index h = find_halfedge(v, u);
  if (h != kInvalid) return h;
  return find_halfedge(u, v);
}

Index TriangleMesh::split_edge(Index h) {
  const Eigen::Vector3d mid = 0.5 * (positions_[tail(h)] + positions_[head(h)]);
  return split_edge(h, mid);
}

Index TriangleMesh::split_edge(Index h, const Eigen::Vector3d& point) {
  // Named copies, not structured bindings: the lambdas below capture them
  // (clang 14, which builds the fuzzers, does not capture bindings).
  const SplitParts parts = split_edge_arrays(positions_, triangles_, opposite_, h, point);
  const Index a = parts.a, b = parts.b, c = parts.c, d = parts.d, m = parts.m;
  const Index f1 = parts.f1, f2 = parts.f2, f3 = parts.f3, f4 = parts.f4;
  auto he = [](Index f, int i) { return 3 * f + i; };
  vertex_halfedge_.push_back(kInvalid);
  is_boundary_vertex_.push_back(0);
  n_edges_ += 3;

  // Vertex halfedges: keep boundary ones pointing at outgoing boundary
  // halfedges; interior ones just need to be valid.
  vertex_halfedge_[m] = he(f3, 0);
  auto fix = [&](Index v, Index candidate) {
    const Index cur = vertex_halfedge_[v];
    if (cur == kInvalid || face(cur) == f1 || face(cur) == f2) {
      // The old halfedge may have moved; recompute from a known outgoing one.
      vertex_halfedge_[v] = candidate;
    }
  };
  // Outgoing halfedges after the split: a: he(f1,0), he(f4,1); b: he(f3,1), he(f2,0);
  // c: he(f1,2), he(f3,2)... (c->a, c->m); d: he(f2,2), he(f4,2).
  auto boundary_outgoing = [&](std::initializer_list<Index> hs) {
    for (Index x : hs)
      if (opposite_[x] == kInvalid) return x;
    return *hs.begin();
  };
  for (Index v : {a, b, c, d}) {
    if (is_boundary_vertex_[v]) {
      // The boundary halfedge of v might have been one of the rewritten ones.
      const Index cur = vertex_halfedge_[v];
      if (face(cur) == f1 || face(cur) == f2) {
        Index cand;
        if (v == a)
          cand = boundary_outgoing({he(f1, 0), he(f4, 1)});
        else if (v == b)
          cand = boundary_outgoing({he(f3, 1), he(f2, 0)});
        else if (v == c)
          cand = boundary_outgoing({he(f1, 2), he(f3, 2)});
        else
          cand = boundary_outgoing({he(f2, 2), he(f4, 2)});
        vertex_halfedge_[v] = cand;
      }
    } else {
      if (v == a)
        fix(v, he(f1, 0));
      else if (v == b)
        fix(v, he(f3, 1));
      else if (v == c)
        fix(v, he(f1, 2));
      else
        fix(v, he(f2, 2));
    }
  }
  return m;
}

void TriangleMesh::release_arrays(std::vector<Eigen::Vector3d>& positions,
                                  std::vector<std::array<Index, 3>>& triangles,
                                  std::vector<Index>& opposite) {
  positions = std::move(positions_);
  triangles = std::move(triangles_);
  opposite = std::move(opposite_);
  *this = TriangleMesh();
}

void TriangleMesh::flip_edge(Index h) {
  const Index o = opposite_[h];
  assert(o != kInvalid && "flip_edge needs an interior edge");
  const Index f1 = face(h), f2 = face(o);
  const Index a = tail(h), b = head(h);
  const Index c = tail(prev(h)), d = tail(prev(o));
  assert(c != d);
  const Index t_bc = opposite_[next(h)], t_ca = opposite_[prev(h)];
  const Index t_ad = opposite_[next(o)], t_db = opposite_[prev(o)];
  // f1 = (c, a, d): c->a (0), a->d (1), d->c (2);  f2 = (d, b, c): d->b (0), b->c (1), c->d (2).
  triangles_[f1] = {c, a, d};
  triangles_[f2] = {d, b, c};
  auto he = [](Index f, int i) { return 3 * f + i; };
  auto link = [&](Index x, Index y) {
    opposite_[x] = y;
    if (y != kInvalid) opposite_[y] = x;
  };
  link(he(f1, 0), t_ca);
  link(he(f1, 1), t_ad);
  link(he(f1, 2), he(f2, 2));
  link(he(f2, 0), t_db);
  link(he(f2, 1), t_bc);
  // Vertex halfedges in the two faces may have moved; a boundary vertex keeps
  // pointing at its outgoing boundary halfedge.
  auto reset = [&](Index v, std::initializer_list<Index> outgoing) {
    const Index cur = vertex_halfedge_[v];
    if (cur != kInvalid && face(cur) != f1 && face(cur) != f2) return;
    Index pick = *outgoing.begin();
    for (Index x : outgoing)
      if (opposite_[x] == kInvalid) pick = x;
    vertex_halfedge_[v] = pick;
  };
  reset(a, {he(f1, 1)});
  reset(b, {he(f2, 1)});
  reset(c, {he(f1, 0), he(f2, 2)});
  reset(d, {he(f2, 0), he(f1, 2)});
}

double mean_edge_length(const TriangleMesh& m) {
  double sum = 0;
  Index n = 0;
  for (Index h = 0; h < m.n_halfedges(); ++h)
    if (const Index o = m.opposite(h); o == kInvalid || h < o) {
      sum += (m.position(m.head(h)) - m.position(m.tail(h))).norm();
      ++n;
    }
  return n > 0 ? sum / n : 0.0;
}

double bounding_box_diagonal(const TriangleMesh& m) {
  if (m.n_vertices() == 0) return 0;
  Eigen::Vector3d lo = m.position(0), hi = lo;
  for (const Eigen::Vector3d& p : m.positions()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return (hi - lo).norm();
}

}  // namespace tailor::mesh
