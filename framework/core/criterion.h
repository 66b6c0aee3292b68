// The Criterion plugin interface: positive edge weights used by every
// shortest-path trace, and the cost of a cycle / decomposition. Concrete
// criteria live in criteria/ (the framework only sees this interface).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::criteria {

using mesh::Index;

class Criterion {
 public:
  Criterion() = default;
  Criterion(const Criterion&) = delete;
  Criterion& operator=(const Criterion&) = delete;
  virtual ~Criterion() = default;

  /// Stable name used by the CLI and in logs.
  virtual std::string name() const = 0;
  /// Weight of the edge between two vertices, > 0. `base_a`/`base_b` are the
  /// vertices' ids in the (refined) input mesh, for per-vertex fields.
  virtual double edge_weight(const Eigen::Vector3d& pa, const Eigen::Vector3d& pb, Index base_a,
                             Index base_b) const = 0;
  /// Called when refinement splits base edge (a, b) at new base vertex m, so
  /// per-vertex fields can be interpolated. Default: nothing to do.
  virtual void on_edge_split(Index /*a*/, Index /*b*/, Index /*m*/) {}

  /// Cost of a closed cycle of base vertex ids: the sum of its edge weights.
  double cycle_cost(const std::vector<Eigen::Vector3d>& base_positions,
                    const std::vector<Index>& cycle) const;
};

}  // namespace tailor::criteria
