// The minima-rule criterion (paper section 3.1): cuts are cheap along
// concave regions, i.e. where the minimal principal curvature is strongly
// negative. Field and weight formulas below and in docs/criteria.md.
#pragma once

#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "criteria/builtin.h"
#include "framework/core/criterion.h"

namespace tailor::criteria {

/// Slot of VertexField holding the minima-rule field r (all geometric
/// criteria share this layout; an unused slot holds 1).
inline constexpr int kMinimaSlot = 0;

struct MinimaField {
  /// Per vertex, in [floor, 1): r = clamp(1 / (1 + exp(-z)), floor, 1) with
  /// z = (k_min - mean) / stddev.
  std::vector<double> r;
  /// Mean and (population) standard deviation of k_min over all vertices,
  /// 1/(mesh length unit). When stddev is 0 (or tiny against the
  /// curvature's magnitude), z = 0 and r = 1/2 everywhere.
  double mean = 0, stddev = 0;
};

/// Normalizes minimal curvatures into the minima-rule field (formula at
/// MinimaField::r). \pre 0 < floor <= 1.
MinimaField minima_field(const std::vector<double>& k_min, double floor);

/// Weight of edge (a, b): |p_a - p_b| * (r_a + r_b) / 2, with r from
/// minima_field(principal_curvatures(mesh).k_min, options.field_floor). A
/// length-like quantity, at most the length, at least field_floor times it.
class MinimaCriterion final : public Criterion {
 public:
  /// \throw InvalidInput when !options.is_valid().
  explicit MinimaCriterion(const CriterionOptions& options = {});
  std::string name() const override { return "minima"; }
  /// {r, 1} per vertex.
  std::vector<VertexField> vertex_fields(const mesh::TriangleMesh& input) const override;
  /// Fields are clamped again to [field_floor, 1], so missing (zero) fields
  /// still give positive weights.
  double edge_weight(const Eigen::Vector3d& pa, const Eigen::Vector3d& pb, const VertexField& fa,
                     const VertexField& fb) const override;
  /// {"name", "options", "curvature": {"mean", "stddev"} of k_min on the mesh
  /// of the last vertex_fields() call, or null before}.
  std::string config_json() const override;

 private:
  CriterionOptions options_;
  mutable std::mutex mutex_;
  mutable std::optional<MinimaField> last_;  // only mean/stddev kept
};

}  // namespace tailor::criteria
