// Ceres least squares over the twelve corner coordinates (see the header).
#include "framework/map/hexagon_optimizer.h"

#include <chrono>
#include <cmath>

#include <ceres/ceres.h>
#include <fmt/format.h>
#include <Eigen/Geometry>

namespace tailor::map {

namespace {

// Per triangle: weight and the two gradient vectors of the Jacobian's rows.
struct TriangleTerm {
  double weight;
  Eigen::Matrix<double, 6, 1> g0, g1;
};

std::vector<TriangleTerm> triangle_terms(const HexagonPatch& hex, const HexagonBasis& basis) {
  const mesh::TriangleMesh& m = hex.mesh;
  double total_area = 0;
  std::vector<double> areas(m.n_faces());
  for (Index f = 0; f < m.n_faces(); ++f) {
    const auto& t = m.triangle(f);
    areas[f] =
        0.5 *
        (m.position(t[1]) - m.position(t[0])).cross(m.position(t[2]) - m.position(t[0])).norm();
    total_area += areas[f];
  }
  std::vector<TriangleTerm> terms;
  terms.reserve(m.n_faces());
  for (Index f = 0; f < m.n_faces(); ++f) {
    const auto& t = m.triangle(f);
    const Eigen::Vector3d e1 = m.position(t[1]) - m.position(t[0]);
    const Eigen::Vector3d e2 = m.position(t[2]) - m.position(t[0]);
    const double l1 = e1.norm();
    if (!(l1 > 0) || !(areas[f] > 0)) continue;  // a degenerate triangle carries no angle
    const Eigen::Vector3d x = e1 / l1;
    // Reference frame: p1 = (l1, 0), p2 = (e2.x, |e2 x x|).
    Eigen::Matrix2d R;
    R << l1, e2.dot(x), 0, 2 * areas[f] / l1;
    const Eigen::Matrix2d Ri = R.inverse();
    const Eigen::Matrix<double, 6, 1> d1 = (basis.W.row(t[1]) - basis.W.row(t[0])).transpose();
    const Eigen::Matrix<double, 6, 1> d2 = (basis.W.row(t[2]) - basis.W.row(t[0])).transpose();
    terms.push_back({std::sqrt(areas[f] / total_area), Ri(0, 0) * d1 + Ri(1, 0) * d2,
                     Ri(0, 1) * d1 + Ri(1, 1) * d2});
  }
  return terms;
}

// Every k-th term (weights scaled to keep the sum), so that one evaluation
// costs at most `limit` triangles per surface. Eight free coordinates are
// well determined by a few thousand triangles; the caller checks the full
// flattening for folds afterwards.
std::vector<TriangleTerm> sampled(std::vector<TriangleTerm> terms, int limit) {
  if (limit <= 0 || static_cast<int>(terms.size()) <= limit) return terms;
  const std::size_t k = (terms.size() + limit - 1) / limit;
  std::vector<TriangleTerm> out;
  for (std::size_t i = 0; i < terms.size(); i += k) {
    out.push_back(terms[i]);
    out.back().weight *= std::sqrt(static_cast<double>(k));
  }
  return out;
}

class MipsCost final : public ceres::CostFunction {
 public:
  explicit MipsCost(std::vector<TriangleTerm> terms) : terms_(std::move(terms)) {
    set_num_residuals(2 * static_cast<int>(terms_.size()));
    mutable_parameter_block_sizes()->push_back(12);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    Eigen::Matrix<double, 6, 1> cx, cy;
    for (int k = 0; k < 6; ++k) cx[k] = parameters[0][2 * k], cy[k] = parameters[0][2 * k + 1];
    for (std::size_t f = 0; f < terms_.size(); ++f) {
      const TriangleTerm& t = terms_[f];
      const double a = t.g0.dot(cx), b = t.g1.dot(cx), c = t.g0.dot(cy), d = t.g1.dot(cy);
      const double det = a * d - b * c;
      if (!(det > 0)) return false;  // a fold: infeasible, Ceres shrinks the step
      const double s = t.weight / std::sqrt(det);
      const double p = a - d, q = b + c;
      residuals[2 * f] = s * p;
      residuals[2 * f + 1] = s * q;
      if (jacobians && jacobians[0]) {
        double* j0 = jacobians[0] + 2 * f * 12;
        double* j1 = j0 + 12;
        const double half_over_det = 0.5 / det;
        for (int k = 0; k < 6; ++k) {
          // d det / d cx_k = d g0_k - c g1_k ; d det / d cy_k = a g1_k - b g0_k
          const double ddx = d * t.g0[k] - c * t.g1[k], ddy = a * t.g1[k] - b * t.g0[k];
          // r = s * p with s = w det^-1/2: dr = s (dp - p ddet / (2 det))
          j0[2 * k] = s * (t.g0[k] - p * half_over_det * ddx);
          j0[2 * k + 1] = s * (-t.g1[k] - p * half_over_det * ddy);
          j1[2 * k] = s * (t.g1[k] - q * half_over_det * ddx);
          j1[2 * k + 1] = s * (t.g0[k] - q * half_over_det * ddy);
        }
      }
    }
    return true;
  }

 private:
  std::vector<TriangleTerm> terms_;
};

}  // namespace

CornerOptimization optimize_corners(const HexagonPatch& a, const HexagonBasis& basis_a,
                                    const HexagonPatch& b, const HexagonBasis& basis_b,
                                    const Corners& start, const CornerOptimizerOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<TriangleTerm> terms = sampled(triangle_terms(a, basis_a), options.max_triangles);
  for (const TriangleTerm& t : sampled(triangle_terms(b, basis_b), options.max_triangles))
    terms.push_back(t);
  double corners[12];
  for (int k = 0; k < 6; ++k) corners[2 * k] = start[k].x(), corners[2 * k + 1] = start[k].y();

  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  problem.AddResidualBlock(new MipsCost(std::move(terms)), nullptr, corners);
  problem.SetManifold(corners, new ceres::SubsetManifold(12, {0, 1, 2, 3}));
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.num_threads = 1;  // half-patches run in parallel already
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  CornerOptimization out;
  for (int k = 0; k < 6; ++k) out.corners[k] = {corners[2 * k], corners[2 * k + 1]};
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.termination = fmt::format("{}: {}", ceres::TerminationTypeToString(summary.termination_type),
                                summary.message);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace tailor::map
