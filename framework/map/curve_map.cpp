// Arc-length parameterization of closed polylines.
#include "framework/map/curve_map.h"

#include <algorithm>
#include <cmath>

namespace tailor::map {

double wrap01(double s) {
  s -= std::floor(s);
  return s >= 1 ? 0 : s;
}

namespace {

// Piecewise-linear cyclic interpolation through sorted (x, y) anchors.
double interpolate(const std::vector<std::pair<double, double>>& anchors, double t, bool forward) {
  auto x = [&](std::size_t i) { return forward ? anchors[i].first : anchors[i].second; };
  auto y = [&](std::size_t i) { return forward ? anchors[i].second : anchors[i].first; };
  const std::size_t n = anchors.size();
  t = wrap01(t);
  if (n == 1) return wrap01(y(0) + (t - x(0)));
  // The anchor interval holding t (anchors sorted by x when forward; by y otherwise).
  std::size_t i = n - 1;
  for (std::size_t k = 0; k < n; ++k)
    if (x(k) <= t) i = k;
  if (t < x(0)) i = n - 1;
  const std::size_t j = (i + 1) % n;
  const double span_x = wrap01(x(j) - x(i)), span_y = wrap01(y(j) - y(i));
  const double f = span_x > 0 ? wrap01(t - x(i)) / span_x : 0;
  return wrap01(y(i) + f * span_y);
}

}  // namespace

CurveCorrespondence::CurveCorrespondence(std::vector<std::pair<double, double>> anchors)
    : anchors_(std::move(anchors)) {
  for (auto& [a, b] : anchors_) a = wrap01(a), b = wrap01(b);
  std::sort(anchors_.begin(), anchors_.end());
  by_b_ = anchors_;
  std::sort(by_b_.begin(), by_b_.end(),
            [](const auto& p, const auto& q) { return p.second < q.second; });
}

bool CurveCorrespondence::in_same_order(std::vector<std::pair<double, double>> anchors) {
  if (anchors.empty()) return false;
  for (auto& [a, b] : anchors) a = wrap01(a), b = wrap01(b);
  std::sort(anchors.begin(), anchors.end());
  const std::size_t n = anchors.size();
  if (n == 1) return true;
  double winding = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = anchors[i];
    const auto& q = anchors[(i + 1) % n];
    const double da = wrap01(q.first - p.first), db = wrap01(q.second - p.second);
    if (!(da > 1e-12) || !(db > 1e-12)) return false;
    winding += db;
  }
  return std::abs(winding - 1) < 1e-9;
}

double CurveCorrespondence::a_to_b(double t) const { return interpolate(anchors_, t, true); }

double CurveCorrespondence::b_to_a(double t) const { return interpolate(by_b_, t, false); }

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
