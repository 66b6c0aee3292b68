// The Criterion plugin interface: positive edge weights used by every
// shortest-path trace, and the cost of a cycle / decomposition. Concrete
// criteria live in criteria/ (the framework only sees this interface).
//
// Per-vertex fields (curvature, distance to a symmetry plane, ...) are
// computed once on the input mesh by vertex_fields(); the mesh state owns
// them and appends the average of the two endpoints whenever refinement
// splits an edge. Criteria therefore stay immutable and can be shared by
// parallel move evaluations. The layout is the criterion's own: it says how
// many values a vertex has (field_count()) and what each one means.
#pragma once

#include <array>
#include <cassert>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/core/cow_array.h"
#include "framework/mesh/triangle_mesh.h"

namespace tailor::criteria {

using mesh::Index;
/// One vertex's field values (count and meaning defined by the criterion;
/// empty when it has none).
using VertexField = std::span<const double>;

/// A criterion's per-vertex values: count() numbers per vertex, stored flat
/// (vertex v's are values()[v * count() .. v * count() + count())).
class VertexFields {
 public:
  VertexFields() = default;
  /// n vertices of `count` values each, all `value`.
  VertexFields(int count, std::size_t n, double value = 0.0)
      : count_(count), values_(static_cast<std::size_t>(count) * n, value) {}
  int count() const { return count_; }
  /// Vertices held (0 when the criterion has no fields).
  std::size_t size() const { return count_ > 0 ? values_.size() / count_ : 0; }
  bool empty() const { return size() == 0; }
  VertexField operator[](std::size_t v) const {
    assert(v < size());
    return {values_.data() + v * count_, static_cast<std::size_t>(count_)};
  }
  double& at(std::size_t v, int k) { return values_[v * count_ + k]; }
  /// Appends the average of vertices a and b (an edge split's new vertex).
  void push_average(std::size_t a, std::size_t b) {
    for (int k = 0; k < count_; ++k)
      values_.push_back(0.5 * (values_[a * count_ + k] + values_[b * count_ + k]));
  }
  /// Appends vertex v of `other` (same count).
  void push_from(const VertexFields& other, std::size_t v) {
    assert(other.count_ == count_);
    values_.insert(values_.end(), other.values_.begin() + v * count_,
                   other.values_.begin() + (v + 1) * count_);
  }
  /// The same count, no vertices (to fill with push_from).
  VertexFields empty_like() const {
    VertexFields f;
    f.count_ = count_;
    return f;
  }
  const std::vector<double>& values() const { return values_; }
  std::size_t bytes() const { return values_.size() * sizeof(double); }
  bool operator==(const VertexFields&) const = default;

 private:
  int count_ = 0;
  std::vector<double> values_;
};

class Criterion {
 public:
  Criterion() = default;
  Criterion(const Criterion&) = delete;
  Criterion& operator=(const Criterion&) = delete;
  virtual ~Criterion() = default;

  /// Stable name used by the CLI and in logs.
  virtual std::string name() const = 0;
  /// Values per vertex of the fields below (0: none).
  virtual int field_count() const { return 0; }
  /// Per-vertex fields of the input mesh, field_count() values per vertex;
  /// empty when the criterion needs none.
  virtual VertexFields vertex_fields(const mesh::TriangleMesh& /*input*/) const { return {}; }
  /// Weight of the edge between two vertices, > 0. fa, fb are the vertices'
  /// fields (empty when the criterion has none or a caller passes none: the
  /// weight must still be positive).
  virtual double edge_weight(const Eigen::Vector3d& pa, const Eigen::Vector3d& pb, VertexField fa,
                             VertexField fb) const = 0;
  /// Optional cost of the patches themselves (shape, area balance,
  /// flattening distortion, ...), added to the sum of cycle costs to give a
  /// decomposition's total cost. `face_patch` is each face's pants index.
  /// Default: 0 (cycle costs only).
  /// (The arrays are a decomposition's copy-on-write ones, core/cow_array.h.)
  virtual double patch_cost(const core::CowArray<Eigen::Vector3d>& /*positions*/,
                            const core::CowArray<std::array<Index, 3>>& /*triangles*/,
                            const core::CowArray<int>& /*face_patch*/, int /*n_patches*/) const {
    return 0;
  }
  /// Whether a move's change of the total cost depends only on the region it
  /// replaces (the pants around its cycle): true for cycle costs and for patch
  /// costs that are sums of per-pants terms. The search then carries a move's
  /// result over to the next state when that state changed other pants
  /// (incremental search). A criterion whose patch cost couples all pants
  /// (e.g. the spread of their areas) must return false.
  virtual bool moves_are_local() const { return true; }
  /// The configuration as JSON text (for logs); default: just the name.
  virtual std::string config_json() const { return "{\"name\": \"" + name() + "\"}"; }

  /// Cost of a closed cycle: the sum of its edge weights. `fields` may be
  /// empty (no fields) or hold one entry per position.
  /// `Positions`: any array of Eigen::Vector3d indexed by vertex.
  template <class Positions>
  double cycle_cost(const Positions& positions, const VertexFields& fields,
                    const std::vector<Index>& cycle) const {
    double cost = 0;
    for (std::size_t i = 0; i < cycle.size(); ++i)
      cost += weight(positions, fields, cycle[i], cycle[(i + 1) % cycle.size()]);
    return cost;
  }
  /// Weight of edge (a, b) of a mesh with the given fields (possibly empty).
  template <class Positions>
  double weight(const Positions& positions, const VertexFields& fields, Index a, Index b) const {
    return edge_weight(positions[a], positions[b], fields.empty() ? VertexField{} : fields[a],
                       fields.empty() ? VertexField{} : fields[b]);
  }
};

}  // namespace tailor::criteria
