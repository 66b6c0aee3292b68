// Curve-map rotations minimizing the seams' twist errors (see flow_offsets.h).
#include "framework/map/flow_offsets.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tailor::map {

namespace {
double wrapped(double x) { return x - std::round(x); }
double wrap01(double t) { return t - std::floor(t); }
// The grid of each curve's rotation (fractions of the curve) and the sweeps.
constexpr int kGrid = 512;
constexpr int kSweeps = 4;
}  // namespace

void LoopFlow::sort_by_t() {
  std::vector<std::size_t> order(t.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return t[a] < t[b]; });
  std::vector<double> t2, p2;
  for (std::size_t i : order) {
    t2.push_back(wrap01(t[i]));
    p2.push_back(psi[i]);
  }
  t = std::move(t2);
  psi = std::move(p2);
}

double LoopFlow::at(double s) const {
  const std::size_t n = t.size();
  if (n == 1) return psi[0];
  s = wrap01(s);
  // The sample at or before s, cyclically.
  std::size_t i = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), s) - t.begin());
  i = i == 0 ? n - 1 : i - 1;
  const std::size_t j = (i + 1) % n;
  double span = t[j] - t[i];
  double along = s - t[i];
  if (span <= 0) span += 1;
  if (along < 0) along += 1;
  const double lambda = span > 0 ? std::clamp(along / span, 0.0, 1.0) : 0.0;
  return psi[i] + lambda * wrapped(psi[j] - psi[i]);
}

namespace {
// Seam s's squared errors over its two flows with rotations `delta`.
double seam_energy(const FlowTerms& p, int s, const std::vector<double>& delta) {
  double e = 0;
  for (int which = 0; which < 2; ++which) {
    const int f = which == 0 ? s : (s + 2) % 3;
    if (!p.solved[f]) continue;
    double value[2] = {0, 0};
    for (int end = 0; end < 2; ++end) {
      const int slot = end == 0 ? s : (s + 1) % 3;
      const LoopFlow& loop = p.flow[f][slot];
      if (!loop.empty()) value[end] = loop.at(p.end_t[s][end] + delta[p.curve[slot]]);
    }
    const double wanted = which == 0 ? p.wanted[s].own : p.wanted[s].previous;
    const double err = wrapped(value[1] - value[0] - wanted);
    e += err * err;
  }
  return e;
}
}  // namespace

double flow_twist_energy(const std::vector<FlowTerms>& pants, const std::vector<double>& delta) {
  double e = 0;
  for (const FlowTerms& p : pants)
    for (int s = 0; s < 3; ++s) e += seam_energy(p, s, delta);
  return e;
}

std::vector<double> flow_offsets(const std::vector<FlowTerms>& pants, int n_curves) {
  std::vector<double> delta(n_curves, 0.0);
  // Per curve the (pants, seam) terms that depend on it.
  std::vector<std::vector<std::pair<int, int>>> terms(n_curves);
  for (int p = 0; p < static_cast<int>(pants.size()); ++p)
    for (int s = 0; s < 3; ++s)
      for (int slot : {s, (s + 1) % 3}) {
        const int k = pants[p].curve[slot];
        if (k < 0 || k >= n_curves) continue;
        if (terms[k].empty() || terms[k].back() != std::pair{p, s}) terms[k].push_back({p, s});
      }
  auto energy_of = [&](int k) {
    double e = 0;
    for (const auto& [p, s] : terms[k]) e += seam_energy(pants[p], s, delta);
    return e;
  };
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    bool moved = false;
    for (int k = 0; k < n_curves; ++k) {
      if (terms[k].empty()) continue;
      const double start = delta[k];
      double best = start, best_e = energy_of(k);
      for (int g = 0; g < kGrid; ++g) {
        // Small rotations first, so ties keep the alignment's choice.
        const double d = start + wrapped(static_cast<double>(g) / kGrid);
        delta[k] = d;
        const double e = energy_of(k);
        if (e < best_e - 1e-12) {
          best_e = e;
          best = d;
        }
      }
      delta[k] = best;
      moved = moved || best != start;
    }
    if (!moved) break;
  }
  for (double& d : delta) d = wrapped(d);
  return delta;
}

}  // namespace tailor::map
