// LayeredMesh: cut levels sharing faces, with edge splits applied to all.
#include "framework/pd/layered_mesh.h"

#include <cassert>

#include "framework/core/profile.h"

namespace tailor::pd {

LayeredMesh::LayeredMesh(TriangleMesh base, const criteria::Criterion* criterion,
                         criteria::VertexFields fields)
    : criterion_(criterion), fields_(std::move(fields)) {
  levels_.push_back({std::move(base), {}});
}

Index LayeredMesh::to_base(int k, Index v) const {
  for (; k > 0; --k) v = levels_[k].to_parent[v];
  return v;
}

void LayeredMesh::push_cut(const std::vector<std::pair<Index, Index>>& edges) {
  CutResult c = cut_along_edges(top(), edges);
  levels_.push_back({std::move(c.mesh), std::move(c.to_parent)});
}

void LayeredMesh::cut_top(const std::vector<std::pair<Index, Index>>& edges) {
  assert(levels_.size() >= 2);
  CutResult c = cut_along_edges(top(), edges);
  // Compose maps: the new top's parent is the old top's parent.
  std::vector<Index> composed(c.to_parent.size());
  const auto& old = levels_.back().to_parent;
  for (std::size_t v = 0; v < composed.size(); ++v) composed[v] = old[c.to_parent[v]];
  levels_.back() = {std::move(c.mesh), std::move(composed)};
}

void LayeredMesh::pop() {
  assert(levels_.size() >= 2);
  levels_.pop_back();
}

Index LayeredMesh::split_edge(Index h, bool count) {
  split_log_.push_back(h);
  // Same halfedge id at every level (faces and corners are shared).
  Index created = mesh::kInvalid;
  Index below = mesh::kInvalid;
  for (std::size_t k = 0; k < levels_.size(); ++k) {
    TriangleMesh& m = levels_[k].mesh;
    const Index a = m.tail(h), b = m.head(h);
    const Index v = m.split_edge(h);
    if (k == 0) {
      if (!fields_.empty()) fields_.push_average(a, b);
    } else {
      levels_[k].to_parent.push_back(below);
    }
    below = v;
    created = v;
  }
  ++splits_;
  if (count) core::profile_count("refinement_splits");
  return created;
}

bool LayeredMesh::can_flip(Index h) const {
  for (const Level& l : levels_) {
    const TriangleMesh& m = l.mesh;
    const Index o = m.opposite(h);
    if (o == mesh::kInvalid) return false;
    const Index c = m.tail(TriangleMesh::prev(h)), d = m.tail(TriangleMesh::prev(o));
    if (c == d || m.find_edge(c, d) != mesh::kInvalid) return false;
  }
  return true;
}

void LayeredMesh::flip_edge(Index h) {
  assert(can_flip(h));
  for (Level& l : levels_) l.mesh.flip_edge(h);
  ++flips_;
  core::profile_count("refinement_flips");
}

}  // namespace tailor::pd
