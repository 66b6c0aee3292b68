// Ceres least squares over the twelve corner coordinates (see the header).
#include "framework/map/hexagon_optimizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>

#include <ceres/ceres.h>
#include <Eigen/Geometry>

#include "framework/map/ceres_run.h"

namespace tailor::map {

namespace {

// Per triangle: weight and the two gradient vectors of the Jacobian's rows.
struct TriangleTerm {
  double weight;
  Eigen::VectorXd g0, g1;
};

std::vector<TriangleTerm> triangle_terms(const HexagonPatch& hex, const Eigen::MatrixXd& W) {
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
    const Eigen::VectorXd d1 = (W.row(t[1]) - W.row(t[0])).transpose();
    const Eigen::VectorXd d2 = (W.row(t[2]) - W.row(t[0])).transpose();
    terms.push_back({std::sqrt(areas[f] / total_area), Ri(0, 0) * d1 + Ri(1, 0) * d2,
                     Ri(0, 1) * d1 + Ri(1, 1) * d2});
  }
  return terms;
}

// At most `limit` terms per surface (0 = all): the quarter of the limit
// whose triangles are the most distorted at the start (where a fold would
// come first), and every k-th of the others with its weight scaled to keep
// the sum. Eight to twenty free coordinates are well determined by a few
// thousand triangles; the caller checks the full flattening for folds.
std::vector<TriangleTerm> sampled(std::vector<TriangleTerm> terms, int limit,
                                  const std::vector<double>& start) {
  if (limit <= 0 || static_cast<int>(terms.size()) <= limit) return terms;
  const int m = static_cast<int>(start.size()) / 2;
  std::vector<std::pair<double, std::size_t>> mips(terms.size());
  for (std::size_t f = 0; f < terms.size(); ++f) {
    double a = 0, b = 0, c = 0, d = 0;
    for (int k = 0; k < m; ++k) {
      a += terms[f].g0[k] * start[2 * k], b += terms[f].g1[k] * start[2 * k];
      c += terms[f].g0[k] * start[2 * k + 1], d += terms[f].g1[k] * start[2 * k + 1];
    }
    const double det = a * d - b * c;
    mips[f] = {det > 0 ? (a * a + b * b + c * c + d * d) / det : 1e300, f};
  }
  const std::size_t risky = static_cast<std::size_t>(limit) / 4;
  std::nth_element(mips.begin(), mips.begin() + risky, mips.end(), std::greater<>());
  std::vector<char> keep(terms.size(), 0);
  std::vector<TriangleTerm> out;
  for (std::size_t i = 0; i < risky; ++i)
    keep[mips[i].second] = 1, out.push_back(terms[mips[i].second]);
  const std::size_t rest = terms.size() - risky, slots = static_cast<std::size_t>(limit) - risky;
  const std::size_t k = (rest + slots - 1) / slots;
  std::size_t seen = 0;
  for (std::size_t f = 0; f < terms.size(); ++f) {
    if (keep[f]) continue;
    if (seen++ % k != 0) continue;
    out.push_back(terms[f]);
    out.back().weight *= std::sqrt(static_cast<double>(k));
  }
  return out;
}

class MipsCost final : public ceres::CostFunction {
 public:
  MipsCost(std::vector<TriangleTerm> terms, int points) : terms_(std::move(terms)), m_(points) {
    set_num_residuals(2 * static_cast<int>(terms_.size()));
    mutable_parameter_block_sizes()->push_back(2 * m_);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    Eigen::VectorXd cx(m_), cy(m_);
    for (int k = 0; k < m_; ++k) cx[k] = parameters[0][2 * k], cy[k] = parameters[0][2 * k + 1];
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
        double* j0 = jacobians[0] + 2 * f * 2 * m_;
        double* j1 = j0 + 2 * m_;
        const double half_over_det = 0.5 / det;
        for (int k = 0; k < m_; ++k) {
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
  int m_;  // points (6 corners, or 6 corners and 6 controls)
};

}  // namespace

CornerOptimization optimize_corners(const HexagonPatch& a, const HexagonBasis& basis_a,
                                    const HexagonPatch& b, const HexagonBasis& basis_b,
                                    const HexagonShape& start,
                                    const CornerOptimizerOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool curved = options.curved_sides;
  const int m = curved ? 12 : 6;
  const Eigen::MatrixXd Wa = curved ? basis_a.W : straight_basis(basis_a);
  const Eigen::MatrixXd Wb = curved ? basis_b.W : straight_basis(basis_b);
  std::vector<double> points(2 * m);
  for (int k = 0; k < 6; ++k) {
    points[2 * k] = start.corners[k].x(), points[2 * k + 1] = start.corners[k].y();
    if (curved)
      points[12 + 2 * k] = start.controls[k].x(), points[12 + 2 * k + 1] = start.controls[k].y();
  }
  std::vector<TriangleTerm> terms = sampled(triangle_terms(a, Wa), options.max_triangles, points);
  for (const TriangleTerm& t : sampled(triangle_terms(b, Wb), options.max_triangles, points))
    terms.push_back(t);

  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  problem.AddResidualBlock(new MipsCost(std::move(terms), m), nullptr, points.data());
  problem.SetManifold(points.data(), new ceres::SubsetManifold(2 * m, {0, 1, 2, 3}));
  const CeresRun run = solve_quietly(problem, ceres::DENSE_NORMAL_CHOLESKY, options.max_iterations,
                                     options.function_tolerance);

  CornerOptimization out;
  Corners corners;
  for (int k = 0; k < 6; ++k) corners[k] = {points[2 * k], points[2 * k + 1]};
  out.shape = straight_shape(corners);
  if (curved)
    for (int k = 0; k < 6; ++k)
      out.shape.controls[k] = {points[12 + 2 * k], points[12 + 2 * k + 1]};
  out.iterations = run.iterations;
  out.initial_cost = run.initial_cost;
  out.final_cost = run.final_cost;
  out.termination = run.termination;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace tailor::map
