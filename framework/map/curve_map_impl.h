// Template part of curve_map.h: the offset search.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

namespace tailor::map {

template <class Transform>
double best_curve_offset(const CurveParameterization& a, const CurveParameterization& b,
                         const Transform& b_to_a, int samples) {
  std::vector<Eigen::Vector3d> pa(samples), pb(samples);
  for (int i = 0; i < samples; ++i) {
    const double s = static_cast<double>(i) / samples;
    pa[i] = a.point(s);
    pb[i] = b_to_a(b.point(s));
  }
  auto cost = [&](int shift) {
    double c = 0;
    for (int i = 0; i < samples; ++i) c += (pa[i] - pb[(i + shift) % samples]).squaredNorm();
    return c;
  };
  int best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int j = 0; j < samples; ++j)
    if (const double c = cost(j); c < best_cost) best_cost = c, best = j;
  // Sub-sample refinement: the vertex of the parabola through the neighbours.
  const double cm = cost((best + samples - 1) % samples), cp = cost((best + 1) % samples);
  const double denom = cm - 2 * best_cost + cp;
  double frac = denom > 0 ? 0.5 * (cm - cp) / denom : 0;
  frac = std::max(-0.5, std::min(0.5, frac));
  return wrap01((best + frac) / samples);
}

}  // namespace tailor::map
