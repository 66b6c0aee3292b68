// The field-based criteria (see combined.h).
#include "criteria/combined.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "criteria/curvature.h"
#include "criteria/registry.h"
#include "framework/core/error.h"

namespace tailor::criteria {

TAILOR_REGISTER_CRITERION(
        .name = "minima", .description = "cycles along concave creases (minima rule)", .rank = 2,
        .options = {field_floor_spec()}, .make = [](const core::PluginOptions& o) {
          return std::make_unique<MinimaCriterion>(CriterionOptions::from_plugin(o));
        });
TAILOR_REGISTER_CRITERION(
        .name = "symmetry", .description = "cycles near the symmetry plane", .rank = 3,
        .options = {symmetry_plane_spec(), field_floor_spec()},
        .make = [](const core::PluginOptions& o) {
          return std::make_unique<SymmetryCriterion>(CriterionOptions::from_plugin(o));
        });
TAILOR_REGISTER_CRITERION(
        .name = "combined", .description = "length x minima^alpha_m x symmetry^alpha_s (eq. 1)",
        .rank = 4,
        .options = {alpha_m_spec(), alpha_s_spec(), symmetry_plane_spec(), field_floor_spec()},
        .make = [](const core::PluginOptions& o) {
          return std::make_unique<CombinedCriterion>(CriterionOptions::from_plugin(o));
        });
namespace {

// ((fa + fb) / 2)^alpha of one slot, fields clamped so weights stay positive
// (a caller without fields gets the floor).
double term(VertexField fa, VertexField fb, std::size_t slot, double alpha, double floor) {
  const double a = slot < fa.size() ? fa[slot] : 0.0, b = slot < fb.size() ? fb[slot] : 0.0;
  const double m = 0.5 * (clamp_field(a, floor) + clamp_field(b, floor));
  return alpha == 1 ? m : std::pow(m, alpha);
}

}  // namespace

FieldCriterion::FieldCriterion(std::string name, double alpha_m, double alpha_s,
                               const CriterionOptions& options)
    : name_(std::move(name)), alpha_m_(alpha_m), alpha_s_(alpha_s), options_(options), plane_([&] {
        std::string why;
        if (!options.is_valid(&why)) throw InvalidInput("invalid criterion options: " + why);
        return options.symmetry_plane;
      }()) {}

VertexFields FieldCriterion::vertex_fields(const mesh::TriangleMesh& input) const {
  VertexFields fields(field_count(), input.n_vertices(), 1.0);
  const int symmetry_slot = alpha_m_ != 0 ? 1 : 0;
  if (alpha_m_ != 0) {
    MinimaField r = minima_field(principal_curvatures(input).k_min, options_.field_floor);
    for (std::size_t v = 0; v < fields.size(); ++v) fields.at(v, 0) = r.r[v];
    r.r.clear();
    std::lock_guard lock(mutex_);
    curvature_stats_ = std::move(r);
  }
  if (alpha_s_ != 0) {
    const std::vector<double> d =
        symmetry_field(input, plane_.resolve(input), options_.field_floor);
    for (std::size_t v = 0; v < fields.size(); ++v) fields.at(v, symmetry_slot) = d[v];
  }
  return fields;
}

double FieldCriterion::edge_weight(const Eigen::Vector3d& pa, const Eigen::Vector3d& pb,
                                   VertexField fa, VertexField fb) const {
  double w = (pa - pb).norm();
  if (alpha_m_ != 0) w *= term(fa, fb, 0, alpha_m_, options_.field_floor);
  if (alpha_s_ != 0) w *= term(fa, fb, alpha_m_ != 0 ? 1 : 0, alpha_s_, options_.field_floor);
  return w;
}

std::string FieldCriterion::config_json() const {
  nlohmann::json j{
      {"name", name_}, {"options", options_.to_json()}, {"curvature", nullptr}, {"plane", nullptr}};
  {
    std::lock_guard lock(mutex_);
    if (curvature_stats_)
      j["curvature"] = {{"mean", curvature_stats_->mean}, {"stddev", curvature_stats_->stddev}};
  }
  if (alpha_s_ != 0) j["plane"] = plane_.to_json();
  return j.dump();
}

}  // namespace tailor::criteria
