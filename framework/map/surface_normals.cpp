// Face normals turned toward the interpolated angle-weighted vertex normals.
#include "framework/map/surface_normals.h"

#include <cmath>

#include <Eigen/Geometry>

#include "framework/map/triangle_locator.h"

namespace tailor::map {

namespace {

Eigen::Vector3d unit_or_zero(const Eigen::Vector3d& n) {
  const double l = n.norm();
  return l > 0 ? Eigen::Vector3d(n / l) : Eigen::Vector3d::Zero();
}

}  // namespace

SurfaceNormals::SurfaceNormals(const std::vector<Eigen::Vector3d>& p,
                               const std::vector<std::array<mesh::Index, 3>>& tris)
    : positions_(&p),
      triangles_(&tris),
      face_normal_(tris.size()),
      vertex_normal_(p.size(), Eigen::Vector3d::Zero()) {
  // Serial: faces scatter into shared vertices (a fixed sum order).
  for (std::size_t f = 0; f < tris.size(); ++f) {
    const auto& t = tris[f];
    face_normal_[f] = unit_or_zero((p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]));
    for (int k = 0; k < 3; ++k) {
      vertex_normal_[t[k]] +=
          mesh::corner_angle(p[t[k]], p[t[(k + 1) % 3]], p[t[(k + 2) % 3]]) * face_normal_[f];
    }
  }
  for (auto& n : vertex_normal_) n = unit_or_zero(n);
}

Eigen::Vector3d SurfaceNormals::at(mesh::Index face, const Eigen::Vector3d& point) const {
  if (face < 0) return Eigen::Vector3d::Zero();
  const auto& t = (*triangles_)[face];
  const auto& p = *positions_;
  const Eigen::Vector3d w = clamped_barycentric(point, p[t[0]], p[t[1]], p[t[2]]);
  const Eigen::Vector3d smooth =
      w[0] * vertex_normal_[t[0]] + w[1] * vertex_normal_[t[1]] + w[2] * vertex_normal_[t[2]];
  return unit_or_zero(face_normal_[face] + unit_or_zero(smooth));
}

bool image_degenerate(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      const Eigen::Vector3d& c) {
  return !((b - a).cross(c - a).norm() > 1e-14 * (b - a).squaredNorm() + 1e-300);
}

bool image_flipped(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   const Eigen::Vector3d& normal_sum) {
  return image_degenerate(a, b, c) || (b - a).cross(c - a).dot(normal_sum) <= 0;
}

}  // namespace tailor::map
