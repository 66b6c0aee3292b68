// The combined criterion, paper eq. (1): length times the minima-rule and
// symmetry terms raised to their importance exponents.
#pragma once

#include <string>
#include <vector>

#include "criteria/builtin.h"
#include "criteria/minima.h"
#include "criteria/symmetry.h"
#include "framework/core/criterion.h"

namespace tailor::criteria {

/// Weight of edge (a, b):
///   sigma = |p_a - p_b| * ((r_a + r_b) / 2)^alpha_m * ((d_a + d_b) / 2)^alpha_s
/// with r the minima field (slot kMinimaSlot) and d the symmetry field (slot
/// kSymmetrySlot). A term with alpha = 0 is skipped entirely (its field is
/// not computed, its slot holds 1), so alpha_m = alpha_s = 0 is exactly
/// `length`. Paper eq. (1) with sigma_l the Euclidean (not squared) length,
/// so that all criteria are length-like.
class CombinedCriterion final : public Criterion {
 public:
  /// \throw InvalidInput when !options.is_valid().
  explicit CombinedCriterion(const CriterionOptions& options = {});
  std::string name() const override { return "combined"; }
  /// {r, d} per vertex (1 in the slot of a disabled term).
  std::vector<VertexField> vertex_fields(const mesh::TriangleMesh& input) const override;
  /// Fields are clamped again to [field_floor, 1].
  double edge_weight(const Eigen::Vector3d& pa, const Eigen::Vector3d& pb, const VertexField& fa,
                     const VertexField& fb) const override;
  /// {"name", "options", "plane": the symmetry plane used (null when
  /// alpha_s = 0 or before vertex_fields() estimated it)}.
  std::string config_json() const override;

 private:
  CriterionOptions options_;
  SymmetryPlaneChoice plane_;
};

}  // namespace tailor::criteria
