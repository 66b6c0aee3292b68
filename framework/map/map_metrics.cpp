// Per-triangle Jacobians of the map between source triangles and their images
// (an OpenMP loop over faces, reduced in face order: thread-count independent).
#include "framework/map/map_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "framework/map/surface_normals.h"

namespace tailor::map {

nlohmann::json MapMetrics::to_json() const {
  return {{"flipped_triangles", flipped},     {"degenerate_triangles", degenerate},
          {"unmapped_vertices", unmapped},    {"symmetric_dirichlet", symmetric_dirichlet},
          {"conformal_max", conformal_max},   {"conformal_p95", conformal_p95},
          {"conformal_mean", conformal_mean}, {"coverage", coverage}};
}

namespace {

double triangle_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

// The triangle in an orthonormal frame of its plane with normal n: 2x2 of edges.
Eigen::Matrix2d in_plane(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c, const Eigen::Vector3d& n) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d x = e1.normalized();
  const Eigen::Vector3d y = n.cross(x);
  Eigen::Matrix2d m;
  m << e1.dot(x), e2.dot(x), e1.dot(y), e2.dot(y);
  return m;
}

}  // namespace

double surface_area(const std::vector<Eigen::Vector3d>& p,
                    const std::vector<std::array<Index, 3>>& tris) {
  // Areas in parallel, summed in face order (the same sum for any thread count).
  const std::int64_t n_faces = static_cast<std::int64_t>(tris.size());
  std::vector<double> area(tris.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t f = 0; f < n_faces; ++f)
    area[f] = triangle_area(p[tris[f][0]], p[tris[f][1]], p[tris[f][2]]);
  double s = 0;
  for (double a : area) s += a;
  return s;
}

namespace {

// One source triangle's share of the metrics.
struct FaceMetric {
  enum Kind : unsigned char { Skipped, Degenerate, Flipped, Measured } kind = Skipped;
  double image_area = 0;  // counted whenever the image is finite
  double area = 0, dirichlet = 0, conformal = 0;
};

FaceMetric face_metric(const std::vector<Eigen::Vector3d>& sp, const std::array<Index, 3>& t,
                       const std::vector<Eigen::Vector3d>& image,
                       const std::vector<Index>& image_face, const SurfaceNormals& target_normals,
                       double scale) {
  FaceMetric r;
  const Eigen::Vector3d &a = image[t[0]], &b = image[t[1]], &c = image[t[2]];
  if (!a.allFinite() || !b.allFinite() || !c.allFinite()) return r;
  const Eigen::Vector3d cross = (b - a).cross(c - a);
  r.image_area = 0.5 * cross.norm();
  Eigen::Vector3d target_n = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) target_n += target_normals.at(image_face[t[i]], image[t[i]]);
  const double area_s = triangle_area(sp[t[0]], sp[t[1]], sp[t[2]]);
  if (!(area_s > 0)) return r;
  if (image_degenerate(a, b, c)) {
    r.kind = FaceMetric::Degenerate;
    return r;
  }
  if (image_flipped(a, b, c, target_n)) {
    r.kind = FaceMetric::Flipped;
    return r;
  }
  const Eigen::Vector3d ns = (sp[t[1]] - sp[t[0]]).cross(sp[t[2]] - sp[t[0]]).normalized();
  const Eigen::Matrix2d S = in_plane(sp[t[0]], sp[t[1]], sp[t[2]], ns);
  const Eigen::Matrix2d I = in_plane(a, b, c, cross.normalized()) * scale;
  const Eigen::Matrix2d J = I * S.inverse();
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(J);
  const double s1 = svd.singularValues()[0], s2 = svd.singularValues()[1];
  if (!(s2 > 0)) {
    r.kind = FaceMetric::Degenerate;
    return r;
  }
  r.kind = FaceMetric::Measured;
  r.area = area_s;
  r.dirichlet = s1 * s1 + s2 * s2 + 1 / (s1 * s1) + 1 / (s2 * s2);
  r.conformal = s1 / s2;
  return r;
}

// Every source triangle's share, in parallel (OpenMP: a data-parallel loop
// over faces); callers reduce in face order, so results do not depend on the
// thread count. `target_area_out` (optional) receives the target's area.
std::vector<FaceMetric> per_face_metrics(const std::vector<Eigen::Vector3d>& sp,
                                         const std::vector<std::array<Index, 3>>& st,
                                         const std::vector<Eigen::Vector3d>& image,
                                         const std::vector<Index>& image_face,
                                         const std::vector<Eigen::Vector3d>& tp,
                                         const std::vector<std::array<Index, 3>>& tt,
                                         double* target_area_out = nullptr) {
  const double source_area = surface_area(sp, st), target_area = surface_area(tp, tt);
  if (target_area_out) *target_area_out = target_area;
  const SurfaceNormals target_normals(tp, tt);
  const double scale = target_area > 0 ? std::sqrt(source_area / target_area) : 1;
  const std::int64_t n_faces = static_cast<std::int64_t>(st.size());
  std::vector<FaceMetric> per_face(st.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t f = 0; f < n_faces; ++f)
    per_face[f] = face_metric(sp, st[f], image, image_face, target_normals, scale);
  return per_face;
}

}  // namespace

MapMetrics map_metrics(const std::vector<Eigen::Vector3d>& sp,
                       const std::vector<std::array<Index, 3>>& st,
                       const std::vector<Eigen::Vector3d>& image,
                       const std::vector<Index>& image_face, const std::vector<Eigen::Vector3d>& tp,
                       const std::vector<std::array<Index, 3>>& tt) {
  MapMetrics m;
  for (const auto& x : image)
    if (!x.allFinite()) ++m.unmapped;
  double target_area = 0;
  const std::vector<FaceMetric> per_face =
      per_face_metrics(sp, st, image, image_face, tp, tt, &target_area);
  double image_area = 0, weight = 0, sd = 0, conf = 0;
  std::vector<double> conformal;
  conformal.reserve(st.size());
  for (const FaceMetric& r : per_face) {
    image_area += r.image_area;
    switch (r.kind) {
      case FaceMetric::Skipped:
        break;
      case FaceMetric::Degenerate:
        ++m.degenerate;
        ++m.flipped;
        break;
      case FaceMetric::Flipped:
        ++m.flipped;
        break;
      case FaceMetric::Measured:
        sd += r.area * r.dirichlet;
        conf += r.area * r.conformal;
        weight += r.area;
        conformal.push_back(r.conformal);
        break;
    }
  }
  if (weight > 0) {
    m.symmetric_dirichlet = sd / weight;
    m.conformal_mean = conf / weight;
  }
  if (!conformal.empty()) {
    // Order statistics in linear time (a full sort was the loop's serial half).
    const auto k = conformal.begin() +
                   static_cast<std::ptrdiff_t>(0.95 * static_cast<double>(conformal.size() - 1));
    std::nth_element(conformal.begin(), k, conformal.end());
    m.conformal_p95 = *k;
    m.conformal_max = *std::max_element(k, conformal.end());
  }
  m.coverage = target_area > 0 ? image_area / target_area : 0;
  return m;
}

std::vector<double> face_distortion(const std::vector<Eigen::Vector3d>& sp,
                                    const std::vector<std::array<Index, 3>>& st,
                                    const std::vector<Eigen::Vector3d>& image,
                                    const std::vector<Index>& image_face,
                                    const std::vector<Eigen::Vector3d>& tp,
                                    const std::vector<std::array<Index, 3>>& tt) {
  const std::vector<FaceMetric> per_face = per_face_metrics(sp, st, image, image_face, tp, tt);
  std::vector<double> out(per_face.size());
  for (std::size_t f = 0; f < out.size(); ++f)
    out[f] = per_face[f].kind == FaceMetric::Measured  ? per_face[f].conformal
             : per_face[f].kind == FaceMetric::Skipped ? std::numeric_limits<double>::quiet_NaN()
                                                       : std::numeric_limits<double>::infinity();
  return out;
}

}  // namespace tailor::map
