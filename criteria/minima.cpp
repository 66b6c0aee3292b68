// The minima-rule field (normalized minimal curvature) and criterion.
#include "criteria/minima.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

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

MinimaCriterion::MinimaCriterion(const CriterionOptions& options) : options_(options) {
  std::string why;
  if (!options_.is_valid(&why)) throw InvalidInput("invalid criterion options: " + why);
}

std::vector<VertexField> MinimaCriterion::vertex_fields(const mesh::TriangleMesh& input) const {
  MinimaField f = minima_field(principal_curvatures(input).k_min, options_.field_floor);
  std::vector<VertexField> fields(f.r.size());
  for (std::size_t v = 0; v < fields.size(); ++v) {
    fields[v][kMinimaSlot] = f.r[v];
    fields[v][1 - kMinimaSlot] = 1.0;
  }
  f.r.clear();
  std::lock_guard lock(mutex_);
  last_ = std::move(f);
  return fields;
}

double MinimaCriterion::edge_weight(const Eigen::Vector3d& pa, const Eigen::Vector3d& pb,
                                    const VertexField& fa, const VertexField& fb) const {
  const double floor = options_.field_floor;
  return (pa - pb).norm() *
         (0.5 * (clamp_field(fa[kMinimaSlot], floor) + clamp_field(fb[kMinimaSlot], floor)));
}

std::string MinimaCriterion::config_json() const {
  nlohmann::json j{{"name", name()}, {"options", options_.to_json()}, {"curvature", nullptr}};
  std::lock_guard lock(mutex_);
  if (last_) j["curvature"] = {{"mean", last_->mean}, {"stddev", last_->stddev}};
  return j.dump();
}

}  // namespace tailor::criteria
