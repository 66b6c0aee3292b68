// A stack of meshes, each the one below cut open along some edges: level 0 is
// the (refined) input mesh, level 1 the input cut along the decomposition's
// cycles, level 2 a region cut further along temporary paths. All levels keep
// the same faces and corner order, so one halfedge id names the same edge at
// every level and an edge split is applied to all levels at once.
#pragma once

#include <vector>

#include "framework/core/criterion.h"
#include "framework/pd/cut_mesh.h"

namespace tailor::pd {

class LayeredMesh {
 public:
  /// `fields` holds the criterion's per-vertex fields of `base` (may be
  /// empty); splits append the average of the endpoints' fields.
  LayeredMesh(TriangleMesh base, const criteria::Criterion* criterion,
              criteria::VertexFields fields = {});

  int n_levels() const { return static_cast<int>(levels_.size()); }
  const TriangleMesh& level(int k) const { return levels_[k].mesh; }
  const TriangleMesh& top() const { return levels_.back().mesh; }
  const TriangleMesh& base() const { return levels_.front().mesh; }
  /// Vertex of level k-1 that vertex v of level k comes from (k >= 1).
  Index to_parent(int k, Index v) const { return levels_[k].to_parent[v]; }
  /// Base vertex of vertex v of level k.
  Index to_base(int k, Index v) const;

  /// Pushes the top level cut along the given edges (top-level vertex pairs).
  void push_cut(const std::vector<std::pair<Index, Index>>& edges);
  /// Replaces the top level by itself cut along the given edges.
  void cut_top(const std::vector<std::pair<Index, Index>>& edges);
  void pop();

  /// Splits the interior edge of top-level halfedge h at every level.
  /// Returns the new top-level vertex. Every split is logged (split_log()).
  /// `count` false: not counted in the profile (a split replayed from a
  /// region's own mesh, counted there).
  Index split_edge(Index h, bool count = true);
  /// Flips the interior edge of top-level halfedge h at every level (faces
  /// keep their slots at every level; see TriangleMesh::flip_edge). Flips are
  /// not in split_log(): a mesh that flipped must not be replayed elsewhere.
  /// \pre can_flip(h).
  void flip_edge(Index h);
  /// Whether flipping h keeps every level manifold: the two opposite
  /// vertices differ and are not joined by an edge yet, at every level.
  bool can_flip(Index h) const;
  int flips() const { return flips_; }
  /// The halfedge of every split so far, in order (faces and corners are
  /// shared by the levels, so one id names the edge at every level).
  const std::vector<Index>& split_log() const { return split_log_; }

  /// Splits every interior edge of the top level whose two endpoints are
  /// boundary vertices or satisfy `is_wall` (top-level ids), except edges
  /// for which `is_wall_edge` holds, so that the walls become a full
  /// subcomplex: afterwards the non-wall vertices span a subcomplex
  /// homotopy-equivalent to the surface minus the walls. Only edges whose
  /// faces satisfy `in_region(face)` are split (regions that are finished
  /// need no room). Returns the number of splits.
  template <class IsWall, class IsWallEdge, class InRegion>
  int make_walls_full(IsWall&& is_wall, IsWallEdge&& is_wall_edge, InRegion&& in_region);

  /// Edge weight of top-level edge (a, b) under the criterion.
  double weight(int k, Index a, Index b) const {
    const TriangleMesh& m = levels_[k].mesh;
    return criterion_->edge_weight(
        m.position(a), m.position(b),
        fields_.empty() ? criteria::VertexField{} : fields_[to_base(k, a)],
        fields_.empty() ? criteria::VertexField{} : fields_[to_base(k, b)]);
  }
  const criteria::Criterion& criterion() const { return *criterion_; }
  /// Per-vertex fields of the base level (empty when the criterion has none).
  const criteria::VertexFields& fields() const { return fields_; }
  int splits() const { return splits_; }

 private:
  struct Level {
    TriangleMesh mesh;
    std::vector<Index> to_parent;
  };
  std::vector<Level> levels_;
  const criteria::Criterion* criterion_;
  criteria::VertexFields fields_;
  int splits_ = 0;
  int flips_ = 0;
  std::vector<Index> split_log_;
};

template <class IsWall, class IsWallEdge, class InRegion>
int LayeredMesh::make_walls_full(IsWall&& is_wall, IsWallEdge&& is_wall_edge,
                                 InRegion&& in_region) {
  const TriangleMesh& m = top();
  auto wall = [&](Index v) { return m.is_boundary_vertex(v) || is_wall(v); };
  std::vector<std::pair<Index, Index>> to_split;
  for (Index h = 0; h < m.n_halfedges(); ++h) {
    const Index o = m.opposite(h);
    if (o == mesh::kInvalid || o < h) continue;
    const Index a = m.tail(h), b = m.head(h);
    if (wall(a) && wall(b) && !is_wall_edge(a, b) && in_region(TriangleMesh::face(h)))
      to_split.emplace_back(a, b);
  }
  // Splits create only edges with a non-wall endpoint, so one pass suffices.
  for (const auto& [a, b] : to_split) {
    const Index h = top().find_edge(a, b);
    if (h != mesh::kInvalid) split_edge(h);
  }
  return static_cast<int>(to_split.size());
}

}  // namespace tailor::pd
