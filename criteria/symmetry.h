// The symmetry criterion (paper section 3.1): cuts are cheap near a mirror
// symmetry plane of the surface, given by the user or estimated (PCA
// candidates scored by a mirror distance, refined by mirror ICP).
#pragma once

#include <array>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "criteria/builtin.h"
#include "framework/core/criterion.h"

namespace tailor::criteria {

struct SymmetryPlane {
  /// A point on the plane, mesh units.
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  /// Unit normal.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  /// True when estimate_symmetry_plane() chose it, false when given.
  bool estimated = false;
  /// mirror_score() of the plane; NaN when not computed (given planes).
  double mirror_score = std::numeric_limits<double>::quiet_NaN();

  /// {"point": [3], "normal": [3], "source": "given"|"estimated",
  /// "mirror_score": number or null}.
  nlohmann::json to_json() const;
};

struct SymmetryEstimateOptions {
  /// Vertices used for mirror scores (every k-th vertex, in id order), >= 1.
  /// Default 1000: scores agree with 2000 samples to ~1e-3; a few ms each.
  int max_samples = 1000;
  /// Mirror-ICP refinement steps per candidate plane, >= 0 (0: PCA planes
  /// only). Default 8; each step costs one score. Refinement stops early once
  /// a step improves the score by less than 0.1%.
  int refine_iterations = 8;

  /// True when the options can be used; otherwise false, and *why (when not
  /// null) explains the bad value.
  bool is_valid(std::string* why) const;
};

/// How far the mesh is from being mirror-symmetric about the plane: the mean,
/// over sample vertices p, of the distance from p reflected in the plane to
/// the surface (closest point on any triangle), divided by the RMS distance
/// of the vertices to their area-weighted centroid. 0 for an exact symmetry;
/// dimensionless. 0 for meshes without a non-degenerate triangle.
/// \pre normal is a unit vector. Cost O(F log F + samples log F).
double mirror_score(const mesh::TriangleMesh& mesh, const Eigen::Vector3d& point,
                    const Eigen::Vector3d& normal, const SymmetryEstimateOptions& options = {});

/// Estimates a mirror-symmetry plane: the three planes through the
/// area-weighted centroid normal to the principal axes of the vertices'
/// (area-weighted) covariance are scored by mirror_score() and refined by
/// mirror ICP (reflect samples, pair each with its closest surface point,
/// take the mean pair direction as normal and the mean midpoint as point;
/// kept while the score decreases). The best score wins; candidates within
/// 0.1 mean edge lengths of it count as equally good (several exact
/// symmetries) and then the one across the largest principal axis is taken.
/// The normal's largest component is made positive. Deterministic.
/// An empty mesh gives the plane x = 0.
/// \throw InvalidInput for invalid options.
SymmetryPlane estimate_symmetry_plane(const mesh::TriangleMesh& mesh,
                                      const SymmetryEstimateOptions& options = {});

/// The symmetry field: d(v) = clamp(|(p_v - point) . normal| / max_u |(p_u -
/// point) . normal|, floor, 1); all 1 when every vertex is on the plane.
/// \pre normal is a unit vector, 0 < floor <= 1.
std::vector<double> symmetry_field(const mesh::TriangleMesh& mesh, const SymmetryPlane& plane,
                                   double floor);

/// The plane a criterion uses: the given one (normalized), or else the
/// estimate on the mesh passed to resolve(). Remembers the last plane
/// resolved, for config_json(); thread-safe.
class SymmetryPlaneChoice {
 public:
  /// \pre `given`, when set, is finite with a non-zero normal (checked by
  /// CriterionOptions::is_valid).
  explicit SymmetryPlaneChoice(const std::optional<std::array<double, 6>>& given);
  SymmetryPlane resolve(const mesh::TriangleMesh& mesh) const;
  /// The given plane, else the last estimate, else null (not yet estimated).
  nlohmann::json to_json() const;

 private:
  std::optional<SymmetryPlane> given_;
  mutable std::mutex mutex_;
  mutable std::optional<SymmetryPlane> last_;
};

/// The `symmetry` criterion itself is FieldCriterion with exponents (0, 1),
/// declared in criteria/combined.h.

}  // namespace tailor::criteria
