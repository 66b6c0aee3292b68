// Arc-length parameterization of closed polylines.
#include "framework/map/curve_map.h"

#include <algorithm>
#include <cmath>

namespace tailor::map {

double wrap01(double s) {
  s -= std::floor(s);
  return s >= 1 ? 0 : s;
}

CurveParameterization::CurveParameterization(std::vector<Eigen::Vector3d> points)
    : points_(std::move(points)) {
  const int n = size();
  t_.assign(n, 0);
  double acc = 0;
  for (int i = 0; i < n; ++i) {
    t_[i] = acc;
    acc += (points_[(i + 1) % n] - points_[i]).norm();
  }
  length_ = acc;
  if (length_ > 0)
    for (double& t : t_) t /= length_;
  else
    for (int i = 0; i < n; ++i) t_[i] = static_cast<double>(i) / n;
}

std::pair<int, double> CurveParameterization::locate(double s) const {
  s = wrap01(s);
  const int n = size();
  // Last vertex with t <= s.
  const int i = static_cast<int>(std::upper_bound(t_.begin(), t_.end(), s) - t_.begin()) - 1;
  const double t0 = t_[std::max(i, 0)];
  const double t1 = i + 1 < n ? t_[i + 1] : 1.0;
  const double lambda = t1 > t0 ? (s - t0) / (t1 - t0) : 0;
  return {std::max(i, 0), std::clamp(lambda, 0.0, 1.0)};
}

Eigen::Vector3d CurveParameterization::point(double s) const {
  const auto [i, lambda] = locate(s);
  const int n = size();
  return (1 - lambda) * points_[i] + lambda * points_[(i + 1) % n];
}

}  // namespace tailor::map
