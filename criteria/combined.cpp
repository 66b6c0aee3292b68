// The combined criterion (paper eq. (1)).
#include "criteria/combined.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "criteria/curvature.h"
#include "framework/core/error.h"

namespace tailor::criteria {

CombinedCriterion::CombinedCriterion(const CriterionOptions& options)
    : options_(options), plane_([&] {
        std::string why;
        if (!options.is_valid(&why)) throw InvalidInput("invalid criterion options: " + why);
        return options.symmetry_plane;
      }()) {}

std::vector<VertexField> CombinedCriterion::vertex_fields(const mesh::TriangleMesh& input) const {
  std::vector<VertexField> fields(input.n_vertices(), VertexField{1.0, 1.0});
  if (options_.alpha_m != 0) {
    const MinimaField r = minima_field(principal_curvatures(input).k_min, options_.field_floor);
    for (std::size_t v = 0; v < fields.size(); ++v) fields[v][kMinimaSlot] = r.r[v];
  }
  if (options_.alpha_s != 0) {
    const std::vector<double> d =
        symmetry_field(input, plane_.resolve(input), options_.field_floor);
    for (std::size_t v = 0; v < fields.size(); ++v) fields[v][kSymmetrySlot] = d[v];
  }
  return fields;
}

double CombinedCriterion::edge_weight(const Eigen::Vector3d& pa, const Eigen::Vector3d& pb,
                                      const VertexField& fa, const VertexField& fb) const {
  const double floor = options_.field_floor;
  double w = (pa - pb).norm();
  if (options_.alpha_m != 0) {
    const double m =
        0.5 * (clamp_field(fa[kMinimaSlot], floor) + clamp_field(fb[kMinimaSlot], floor));
    w *= options_.alpha_m == 1 ? m : std::pow(m, options_.alpha_m);
  }
  if (options_.alpha_s != 0) {
    const double s =
        0.5 * (clamp_field(fa[kSymmetrySlot], floor) + clamp_field(fb[kSymmetrySlot], floor));
    w *= options_.alpha_s == 1 ? s : std::pow(s, options_.alpha_s);
  }
  return w;
}

std::string CombinedCriterion::config_json() const {
  nlohmann::json j{{"name", name()}, {"options", options_.to_json()}, {"plane", nullptr}};
  if (options_.alpha_s != 0) j["plane"] = plane_.to_json();
  return j.dump();
}

}  // namespace tailor::criteria
