// Symmetric Dirichlet minimization of a flattening's interior (Ceres).
#include "framework/map/interior_refinement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "framework/core/error.h"
#include "framework/map/composed_refinement.h"
#include "framework/map/map_metrics.h"

namespace tailor::map {

FlatteningInterior parse_flattening_interior(const std::string& name) {
  for (FlatteningInterior i : kAllFlatteningInteriors)
    if (to_string(i) == name) return i;
  throw InvalidInput(fmt::format(
      "unknown flattening interior '{}' (choose auto, harmonic or symmetric-dirichlet)", name));
}

std::string to_string(FlatteningInterior interior) {
  switch (interior) {
    case FlatteningInterior::Harmonic:
      return "harmonic";
    case FlatteningInterior::SymmetricDirichlet:
      return "symmetric-dirichlet";
    case FlatteningInterior::Auto:
      return "auto";
  }
  return "?";
}

nlohmann::json InteriorRefinement::to_json() const {
  return {{"iterations", iterations},
          {"initial_energy", initial_energy},
          {"final_energy", final_energy},
          {"seconds", seconds},
          {"termination", termination}};
}

namespace {

// A triangle's rest shape: the inverse of its edge matrix in its own plane
// (scaled), and its area there.
struct RestTriangle {
  Eigen::Matrix2d inverse;
  double area = 0;
};

std::vector<RestTriangle> rest_triangles(const mesh::TriangleMesh& m, double scale) {
  std::vector<RestTriangle> out(m.n_faces());
  for (mesh::Index f = 0; f < m.n_faces(); ++f) {
    const auto& t = m.triangle(f);
    const Eigen::Vector3d e1 = scale * (m.position(t[1]) - m.position(t[0]));
    const Eigen::Vector3d e2 = scale * (m.position(t[2]) - m.position(t[0]));
    const double l = e1.norm(), cross = e1.cross(e2).norm();
    Eigen::Matrix2d r;
    r << l, e1.dot(e2) / (l > 0 ? l : 1), 0, cross / (l > 0 ? l : 1);
    out[f].area = 0.5 * cross;
    out[f].inverse = out[f].area > 0 ? Eigen::Matrix2d(r.inverse()) : Eigen::Matrix2d::Zero();
  }
  return out;
}

// Signed area of a flattened triangle (positive counter-clockwise).
double signed_area(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, w = c - a;
  return 0.5 * (u.x() * w.y() - u.y() * w.x());
}

double uv_area(const mesh::TriangleMesh& m, const std::vector<Eigen::Vector2d>& uv) {
  double s = 0;
  for (const auto& t : m.triangles()) s += signed_area(uv[t[0]], uv[t[1]], uv[t[2]]);
  return s;
}

bool folds(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return !(signed_area(a, b, c) > 0);
}

double scale_to(const mesh::TriangleMesh& m, const std::vector<Eigen::Vector2d>& uv) {
  const double surface = surface_area(m.positions(), m.triangles());
  const double flat = uv_area(m, uv);
  return surface > 0 && flat > 0 ? std::sqrt(flat / surface) : 1.0;
}

double mean_energy(const std::vector<RestTriangle>& rest, const mesh::TriangleMesh& m,
                   const std::vector<Eigen::Vector2d>& uv) {
  double sum = 0, area = 0;
  for (mesh::Index f = 0; f < m.n_faces(); ++f) {
    const auto& t = m.triangle(f);
    if (!(rest[f].area > 0)) {
      if (folds(uv[t[0]], uv[t[1]], uv[t[2]])) return std::numeric_limits<double>::infinity();
      continue;
    }
    // J = [p1 - p0, p2 - p0] * rest^-1; energy A (|J|^2 + |J^-1|^2), |J^-1|^2 = |J|^2 / det^2.
    Eigen::Matrix2d E;
    E.col(0) = uv[t[1]] - uv[t[0]];
    E.col(1) = uv[t[2]] - uv[t[0]];
    const Eigen::Matrix2d J = E * rest[f].inverse;
    const double det = J.determinant();
    if (!(det > 0)) return std::numeric_limits<double>::infinity();
    const double frob = J.squaredNorm();
    sum += rest[f].area * (frob + frob / (det * det));
    area += rest[f].area;
  }
  return area > 0 ? sum / area : 0;
}

}  // namespace

double flattening_symmetric_dirichlet(const mesh::TriangleMesh& m,
                                      const std::vector<Eigen::Vector2d>& uv) {
  return mean_energy(rest_triangles(m, scale_to(m, uv)), m, uv);
}

InteriorRefinement refine_interior(const mesh::TriangleMesh& m, std::vector<Eigen::Vector2d>& uv,
                                   const InteriorOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  InteriorRefinement out;
  const std::vector<RestTriangle> rest = rest_triangles(m, scale_to(m, uv));
  out.initial_energy = mean_energy(rest, m, uv);
  out.final_energy = out.initial_energy;
  if (!std::isfinite(out.initial_energy)) {
    out.termination = "not run: the start folds";
    return out;
  }
  // The flattening's own energy is the composed map's onto the plane: the
  // start's flattening as a flat mesh, whose points are their own (u, v)
  // (scaled to the surface's area). SLIM with the fold-free line search
  // (composed_refinement.h), which stays an embedding at every step.
  std::vector<Eigen::Vector3d> flat(uv.size());
  for (std::size_t v = 0; v < uv.size(); ++v) flat[v] = Eigen::Vector3d(uv[v].x(), uv[v].y(), 0);
  const mesh::TriangleMesh plane(std::move(flat), m.triangles(), m.opposite_table());
  const std::vector<Eigen::Vector2d> start = uv;
  ComposedOptions composed;
  composed.max_iterations = options.max_iterations;
  composed.relative_tolerance = options.function_tolerance;
  composed.symmetric = false;
  std::vector<Eigen::Vector2d> x = uv;
  const ComposedRefinement r = refine_composed(m, x, plane, start, 1 / scale_to(m, uv), composed);
  out.iterations = r.iterations;
  out.termination = r.termination;
  const double energy = mean_energy(rest, m, x);
  if (energy < out.initial_energy) {  // finite, hence fold-free
    uv = std::move(x);
    out.final_energy = energy;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

double area_squeeze(const mesh::TriangleMesh& m, const std::vector<Eigen::Vector2d>& uv) {
  if (!(uv_area(m, uv) > 0)) return 0;
  // The surface's triangles scaled to the flattening's area: their areas are
  // the shares the flattening would keep.
  const std::vector<RestTriangle> rest = rest_triangles(m, scale_to(m, uv));
  double squeeze = 1;
  for (mesh::Index f = 0; f < m.n_faces(); ++f) {
    const auto& t = m.triangle(f);
    const double flat = signed_area(uv[t[0]], uv[t[1]], uv[t[2]]);
    if (!(flat > 0)) return 0;
    if (rest[f].area > 0) squeeze = std::min(squeeze, flat / rest[f].area);
  }
  return squeeze;
}

}  // namespace tailor::map
