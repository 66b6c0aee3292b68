// The Criterion plugin interface: positive edge weights used by every
// shortest-path trace, and the cost of a cycle / decomposition. Concrete
// criteria live in criteria/ (the framework only sees this interface).
//
// Per-vertex fields (curvature, distance to a symmetry plane, ...) are
// computed once on the input mesh by vertex_fields(); the mesh state owns
// them and appends the average of the two endpoints whenever refinement
// splits an edge. Criteria therefore stay immutable and can be shared by
// parallel move evaluations.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::criteria {

using mesh::Index;
/// Values a criterion keeps per vertex (meaning defined by the criterion).
using VertexField = std::array<double, 2>;

class Criterion {
 public:
  Criterion() = default;
  Criterion(const Criterion&) = delete;
  Criterion& operator=(const Criterion&) = delete;
  virtual ~Criterion() = default;

  /// Stable name used by the CLI and in logs.
  virtual std::string name() const = 0;
  /// Per-vertex fields of the input mesh; empty when the criterion needs none.
  virtual std::vector<VertexField> vertex_fields(const mesh::TriangleMesh& /*input*/) const {
    return {};
  }
  /// Weight of the edge between two vertices, > 0. fa, fb are the vertices'
  /// fields (zero when the criterion has none).
  virtual double edge_weight(const Eigen::Vector3d& pa, const Eigen::Vector3d& pb,
                             const VertexField& fa, const VertexField& fb) const = 0;
  /// Optional cost of the patches themselves (shape, area balance,
  /// flattening distortion, ...), added to the sum of cycle costs to give a
  /// decomposition's total cost. `face_patch` is each face's pants index.
  /// Default: 0 (cycle costs only).
  virtual double patch_cost(const std::vector<Eigen::Vector3d>& /*positions*/,
                            const std::vector<std::array<Index, 3>>& /*triangles*/,
                            const std::vector<int>& /*face_patch*/, int /*n_patches*/) const {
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
  double cycle_cost(const std::vector<Eigen::Vector3d>& positions,
                    const std::vector<VertexField>& fields, const std::vector<Index>& cycle) const;
  /// Weight of edge (a, b) of a mesh with the given fields (possibly empty).
  double weight(const std::vector<Eigen::Vector3d>& positions,
                const std::vector<VertexField>& fields, Index a, Index b) const {
    static const VertexField zero{};
    return edge_weight(positions[a], positions[b], fields.empty() ? zero : fields[a],
                       fields.empty() ? zero : fields[b]);
  }
};

}  // namespace tailor::criteria
