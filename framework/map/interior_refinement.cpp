// Symmetric Dirichlet minimization of a flattening's interior (Ceres).
#include "framework/map/interior_refinement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <ceres/ceres.h>
#include <fmt/format.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "framework/core/error.h"
#include "framework/map/ceres_run.h"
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

// The squares of one triangle's energy: sqrt(A) times the entries of J and of
// J^-1 = adj(J) / det J; infeasible at a fold.
struct SymmetricDirichletResidual {
  RestTriangle rest;
  template <class T>
  bool operator()(const T* p0, const T* p1, const T* p2, T* r) const {
    const T a0 = p1[0] - p0[0], a1 = p2[0] - p0[0], b0 = p1[1] - p0[1], b1 = p2[1] - p0[1];
    const Eigen::Matrix2d& q = rest.inverse;
    // J = [p1 - p0, p2 - p0] * rest^-1
    const T j00 = a0 * q(0, 0) + a1 * q(1, 0), j01 = a0 * q(0, 1) + a1 * q(1, 1);
    const T j10 = b0 * q(0, 0) + b1 * q(1, 0), j11 = b0 * q(0, 1) + b1 * q(1, 1);
    const T det = j00 * j11 - j01 * j10;
    if (!(det > T(0))) return false;
    const double w = std::sqrt(rest.area);
    r[0] = w * j00, r[1] = w * j01, r[2] = w * j10, r[3] = w * j11;
    const T s = T(w) / det;
    r[4] = s * j11, r[5] = -s * j01, r[6] = -s * j10, r[7] = s * j00;
    return true;
  }
};

// A triangle of no area on the surface (no energy): only kept from folding.
struct FoldGuard {
  template <class T>
  bool operator()(const T* p0, const T* p1, const T* p2, T* r) const {
    const T det = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
    r[0] = T(0);
    return det > T(0);
  }
};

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
    double r[8];
    const SymmetricDirichletResidual cost{rest[f]};
    if (!cost(uv[t[0]].data(), uv[t[1]].data(), uv[t[2]].data(), r))
      return std::numeric_limits<double>::infinity();
    double e = 0;
    for (double x : r) e += x * x;
    sum += e;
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
  std::vector<Eigen::Vector2d> x = uv;
  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  for (mesh::Index f = 0; f < m.n_faces(); ++f) {
    const auto& t = m.triangle(f);
    if (!(rest[f].area > 0)) {
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<FoldGuard, 1, 2, 2, 2>(new FoldGuard), nullptr,
          x[t[0]].data(), x[t[1]].data(), x[t[2]].data());
      continue;
    }
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<SymmetricDirichletResidual, 8, 2, 2, 2>(
            new SymmetricDirichletResidual{rest[f]}),
        nullptr, x[t[0]].data(), x[t[1]].data(), x[t[2]].data());
  }
  int free = 0;
  for (mesh::Index v = 0; v < m.n_vertices(); ++v) {
    if (!problem.HasParameterBlock(x[v].data())) continue;
    if (m.is_boundary_vertex(v))
      problem.SetParameterBlockConstant(x[v].data());
    else
      ++free;
  }
  if (free == 0) {
    out.termination = "not run: no interior vertex";
    return out;
  }
  const CeresRun run = solve_quietly(problem, ceres::SPARSE_NORMAL_CHOLESKY, options.max_iterations,
                                     options.function_tolerance);
  out.iterations = run.iterations;
  out.termination = run.termination;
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
