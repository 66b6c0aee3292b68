// The field-based criteria: paper eq. (1), length times the minima-rule and
// symmetry terms raised to their importance exponents. `minima` (exponents
// 1, 0), `symmetry` (0, 1) and `combined` (alpha_m, alpha_s) are one class.
#pragma once

#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "criteria/builtin.h"
#include "criteria/minima.h"
#include "criteria/symmetry.h"
#include "framework/core/criterion.h"

namespace tailor::criteria {

/// Weight of edge (a, b):
///   sigma = |p_a - p_b| * ((r_a + r_b) / 2)^alpha_m * ((d_a + d_b) / 2)^alpha_s
/// with r the minima field and d the symmetry field, each clamped to
/// [field_floor, 1]. The layout is this criterion's: one value per enabled
/// term, r first (minima: {r}; symmetry: {d}; combined: {r, d}). A term with
/// alpha = 0 is skipped entirely (no field, no slot), so exponents (0, 0)
/// give exactly `length`. Paper eq. (1) with sigma_l the
/// Euclidean (not squared) length, so that all criteria are length-like.
class FieldCriterion : public Criterion {
 public:
  /// \throw InvalidInput when !options.is_valid().
  FieldCriterion(std::string name, double alpha_m, double alpha_s, const CriterionOptions& options);
  std::string name() const override { return name_; }
  int field_count() const override { return (alpha_m_ != 0) + (alpha_s_ != 0); }
  /// The enabled terms' fields per vertex: r (minima), then d (symmetry).
  VertexFields vertex_fields(const mesh::TriangleMesh& input) const override;
  double edge_weight(const Eigen::Vector3d& pa, const Eigen::Vector3d& pb, VertexField fa,
                     VertexField fb) const override;
  /// {"name", "options", "curvature": {"mean", "stddev"} of k_min (null when
  /// the minima term is off or before vertex_fields()), "plane": the symmetry
  /// plane used (null when the symmetry term is off or not yet estimated)}.
  std::string config_json() const override;

 private:
  std::string name_;
  double alpha_m_, alpha_s_;
  CriterionOptions options_;
  SymmetryPlaneChoice plane_;
  mutable std::mutex mutex_;
  mutable std::optional<MinimaField> curvature_stats_;  // mean/stddev only
};

/// The minima rule: exponents (1, 0).
class MinimaCriterion final : public FieldCriterion {
 public:
  explicit MinimaCriterion(const CriterionOptions& options = {})
      : FieldCriterion("minima", 1, 0, options) {}
};

/// Distance to the symmetry plane (given or estimated): exponents (0, 1).
class SymmetryCriterion final : public FieldCriterion {
 public:
  explicit SymmetryCriterion(const CriterionOptions& options = {})
      : FieldCriterion("symmetry", 0, 1, options) {}
};

/// Eq. (1) with the options' exponents alpha_m, alpha_s.
class CombinedCriterion final : public FieldCriterion {
 public:
  explicit CombinedCriterion(const CriterionOptions& options = {})
      : FieldCriterion("combined", options.alpha_m, options.alpha_s, options) {}
};

}  // namespace tailor::criteria
