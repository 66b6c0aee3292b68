// Built-in criteria (length, length2), the options shared by the geometric
// criteria (minima rule, symmetry, combined; paper section 3.1) and the
// registry that builds any built-in criterion by name.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/core/criterion.h"
#include "framework/core/plugin_options.h"

namespace tailor::criteria {

/// Euclidean edge length.
class LengthCriterion final : public Criterion {
 public:
  std::string name() const override { return "length"; }
  double edge_weight(const Eigen::Vector3d& pa, const Eigen::Vector3d& pb, VertexField,
                     VertexField) const override {
    return (pa - pb).norm();
  }
};

/// Squared edge length (the paper's sigma_l).
class SquaredLengthCriterion final : public Criterion {
 public:
  std::string name() const override { return "length2"; }
  double edge_weight(const Eigen::Vector3d& pa, const Eigen::Vector3d& pb, VertexField,
                     VertexField) const override {
    return (pa - pb).squaredNorm();
  }
};

/// Options of the field criteria (minima, symmetry, combined; each declares
/// the ones it reads in its registration, criteria/combined.cpp); see
/// docs/criteria.md for the formulas.
struct CriterionOptions {
  /// Exponent of the minima-rule term in `combined` (paper eq. (1)); >= 0,
  /// 0 disables the term. Dimensionless. Default 1. `minima` itself always
  /// uses exponent 1.
  double alpha_m = 1.0;
  /// Exponent of the symmetry term in `combined`; >= 0, 0 disables the term.
  /// Dimensionless. Default 1. `symmetry` itself always uses exponent 1.
  double alpha_s = 1.0;
  /// Symmetry plane as {px, py, pz, nx, ny, nz}: a point on the plane (mesh
  /// units) and a normal (any non-zero length; normalized on use). Default
  /// none: the plane is estimated from the mesh (criteria/symmetry.h) and
  /// reported by config_json().
  std::optional<std::array<double, 6>> symmetry_plane;
  /// Lower clamp of the normalized fields r (minima) and d (symmetry), which
  /// otherwise lie in (0, 1]; keeps every weight positive. In (0, 1].
  /// Dimensionless. Default 0.05: the cheapest edge costs 1/20 of its length.
  /// Together with the exponents it must satisfy
  /// field_floor^(alpha_m + alpha_s) >= 1e-200 (no underflow to 0).
  double field_floor = 0.05;

  /// True when the options can be used; otherwise false, and *why (when not
  /// null) explains the bad value in one line.
  bool is_valid(std::string* why) const;
  /// Reads the object written by to_json(); missing keys keep their
  /// defaults, "symmetry_plane" may be null. Values are not range-checked
  /// here (see is_valid).
  /// \throw InvalidInput when `j` is not an object, has an unknown key or a
  /// value of the wrong type.
  static CriterionOptions from_json(const nlohmann::json& j);
  /// {"alpha_m", "alpha_s", "symmetry_plane" (array of 6 or null), "field_floor"}.
  nlohmann::json to_json() const;
  /// The options a plugin declared (the others keep their defaults).
  /// \throw InvalidInput when the result is not is_valid().
  static CriterionOptions from_plugin(const core::PluginOptions& o);
};

/// The specs of the field criteria's options (their defaults, bounds and help).
core::OptionSpec alpha_m_spec();
core::OptionSpec alpha_s_spec();
core::OptionSpec symmetry_plane_spec();
core::OptionSpec field_floor_spec();

/// x clamped to [floor, 1] (NaN gives floor): the normalized fields' range.
inline double clamp_field(double x, double floor) {
  if (!(x >= floor)) return floor;
  return x > 1.0 ? 1.0 : x;
}

/// Builds a registered criterion by name with its options (a JSON object of
/// the keys it declares; missing keys take their defaults).
/// \throw InvalidInput for unknown names or invalid options (one-line message).
std::unique_ptr<Criterion> make_criterion(const std::string& name,
                                          const nlohmann::json& options = nlohmann::json::object());
/// The same from the field criteria's struct: the keys `name` declares.
std::unique_ptr<Criterion> make_criterion(const std::string& name, const CriterionOptions& options);
/// The options criterion `name` declares. \throw InvalidInput for unknown names.
const std::vector<core::OptionSpec>& criterion_option_specs(const std::string& name);
/// Names of the built-in criteria.
std::vector<std::string> criterion_names();

}  // namespace tailor::criteria
