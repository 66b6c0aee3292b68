// The 1-D maps between corresponding curves (paper §5, step 1 of the map):
// every cycle and original boundary is parameterized by normalized arc
// length, and curve k of surface A corresponds to curve k of B by
// t_B = t_A + offset_k (mod 1). Both pants that share a cycle see the same
// map, so the composed cross-surface map is continuous across cycles. The
// offset (where B's curve "starts") is the rotation that best matches the two
// curves after the surfaces' alignment, found over uniform samples.
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

namespace tailor::map {

/// Arc-length parameterization of a closed polyline.
class CurveParameterization {
 public:
  CurveParameterization() = default;
  explicit CurveParameterization(std::vector<Eigen::Vector3d> points);

  double length() const { return length_; }
  int size() const { return static_cast<int>(points_.size()); }
  /// Parameter of vertex i in [0, 1); vertex 0 is at 0.
  double param(int i) const { return t_[i]; }
  /// The segment (vertex i to i + 1, cyclically) holding parameter s (taken
  /// mod 1) and the fraction along it.
  std::pair<int, double> locate(double s) const;
  Eigen::Vector3d point(double s) const;

 private:
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> t_;
  double length_ = 0;
};

/// Wraps into [0, 1).
double wrap01(double s);

/// The map between corresponding curves in normalized arc length: piecewise
/// linear between matched anchor points (t_A, t_B), cyclically; with one
/// anchor it is the rotation t_B = t_A + (t_B0 - t_A0).
class CurveCorrespondence {
 public:
  CurveCorrespondence() : anchors_{{0.0, 0.0}}, by_b_{{0.0, 0.0}} {}
  /// \pre anchors non-empty and in the same cyclic order on both curves
  /// (see in_same_order), no two at the same parameter.
  explicit CurveCorrespondence(std::vector<std::pair<double, double>> anchors);
  static CurveCorrespondence rotation(double offset) {
    return CurveCorrespondence({{0.0, offset}});
  }
  /// True when sorting by t_A gives t_B in cyclic order, winding once, with
  /// distinct parameters on both curves.
  static bool in_same_order(std::vector<std::pair<double, double>> anchors);

  double a_to_b(double t) const;
  double b_to_a(double t) const;
  const std::vector<std::pair<double, double>>& anchors() const { return anchors_; }

 private:
  std::vector<std::pair<double, double>> anchors_;  // sorted by t_A
  std::vector<std::pair<double, double>> by_b_;     // the same, sorted by t_B
};

/// The offset of B's curve against A's (B's point at t + offset corresponds
/// to A's at t) minimizing the summed squared distance of `samples` uniform
/// samples, with B's points mapped by `b_to_a` first (any callable).
template <class Transform>
double best_curve_offset(const CurveParameterization& a, const CurveParameterization& b,
                         const Transform& b_to_a, int samples = 512);

}  // namespace tailor::map

#include "framework/map/curve_map_impl.h"
