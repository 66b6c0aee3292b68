// The minima-rule field (normalized minimal curvature).
#include "criteria/minima.h"

#include <algorithm>
#include <cmath>

#include "criteria/curvature.h"
#include "framework/core/error.h"

namespace tailor::criteria {

MinimaField minima_field(const std::vector<double>& k_min, double floor) {
  MinimaField f;
  const std::size_t n = k_min.size();
  f.r.assign(n, clamp_field(0.5, floor));
  if (n == 0) return f;
  double sum = 0, max_abs = 0;
  for (double k : k_min) {
    sum += k;
    max_abs = std::max(max_abs, std::abs(k));
  }
  f.mean = sum / static_cast<double>(n);
  double var = 0;
  for (double k : k_min) var += (k - f.mean) * (k - f.mean);
  f.stddev = std::sqrt(var / static_cast<double>(n));
  // A constant field (a sphere) has stddev 0 up to rounding: no preference.
  if (!(f.stddev > 1e-12 * max_abs) || !std::isfinite(f.stddev)) return f;
  for (std::size_t v = 0; v < n; ++v) {
    const double z = (k_min[v] - f.mean) / f.stddev;
    // The logistic maps R into (0, 1), monotone and smooth: z = -1, 0, 1
    // give 0.27, 0.5, 0.73; the floor 0.05 is reached at z = -2.94.
    f.r[v] = clamp_field(1.0 / (1.0 + std::exp(-z)), floor);
  }
  return f;
}

}  // namespace tailor::criteria
