// Sparse Laplace solves for the hexagon basis (Eigen).
#include "framework/map/harmonic.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

#include "framework/core/error.h"

namespace tailor::map {

std::string to_string(HarmonicWeights w) {
  return w == HarmonicWeights::Cotangent ? "cotangent" : "mean-value";
}

Eigen::MatrixXd harmonic_extension(const mesh::TriangleMesh& m, const std::vector<char>& fixed,
                                   const Eigen::MatrixXd& values, HarmonicWeights weights,
                                   double min_cotangent, const std::vector<double>* corner_offset) {
  const Index n = m.n_vertices();
  std::vector<Index> row(n, -1);
  Index n_free = 0;
  for (Index v = 0; v < n; ++v)
    if (!fixed[v]) row[v] = n_free++;

  // Directed weights w(i -> j), summed over the faces at edge {i, j}.
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n_free, values.cols());
  // Corner ci of face f sees vertex t[ci] at x + offset(ci): row i of w (x_j - x_i).
  auto offset = [&](Index f, int c) { return corner_offset ? (*corner_offset)[3 * f + c] : 0.0; };
  auto add = [&](Index f, int ci, int cj, double w) {
    const Index i = m.triangle(f)[ci], j = m.triangle(f)[cj];
    if (row[i] < 0) return;
    triplets.emplace_back(row[i], row[i], w);
    if (row[j] >= 0)
      triplets.emplace_back(row[i], row[j], -w);
    else
      rhs.row(row[i]) += w * values.row(j);
    if (const double d = offset(f, cj) - offset(f, ci); d != 0) rhs.row(row[i]).array() += w * d;
  };
  for (Index f = 0; f < m.n_faces(); ++f) {
    const auto& t = m.triangle(f);
    for (int c = 0; c < 3; ++c) {
      const int cj = (c + 1) % 3, ck = (c + 2) % 3;
      const Eigen::Vector3d &pi = m.position(t[c]), &pj = m.position(t[cj]),
                            &pk = m.position(t[ck]);
      const double angle = mesh::corner_angle(pi, pj, pk);
      if (weights == HarmonicWeights::Cotangent) {
        // The angle at i weighs the opposite edge {j, k}.
        const double w = std::max(0.5 / std::tan(std::max(angle, 1e-12)), min_cotangent);
        add(f, cj, ck, w);
        add(f, ck, cj, w);
      } else {
        const double h = std::tan(0.5 * angle);
        add(f, c, cj, h / std::max((pj - pi).norm(), 1e-300));
        add(f, c, ck, h / std::max((pk - pi).norm(), 1e-300));
      }
    }
  }
  Eigen::MatrixXd out = values;
  if (n_free == 0) return out;
  Eigen::SparseMatrix<double> A(n_free, n_free);
  A.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::MatrixXd x;
  if (weights == HarmonicWeights::Cotangent) {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
    if (solver.info() != Eigen::Success)
      throw AlgorithmError("harmonic flattening: the cotangent Laplacian cannot be factored");
    x = solver.solve(rhs);
  } else {
    A.makeCompressed();
    Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
    solver.analyzePattern(A);
    solver.factorize(A);
    if (solver.info() != Eigen::Success)
      throw AlgorithmError("harmonic flattening: the mean value system cannot be factored");
    x = solver.solve(rhs);
  }
  if (!x.allFinite()) throw AlgorithmError("harmonic flattening: the solve gave non-finite values");
  for (Index v = 0; v < n; ++v)
    if (row[v] >= 0) out.row(v) = x.row(row[v]);
  return out;
}

HexagonBasis harmonic_basis(const HexagonPatch& hex, HarmonicWeights weights) {
  const mesh::TriangleMesh& m = hex.mesh;
  const Index n = m.n_vertices();
  // Boundary rows: arc-length position along each side.
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, 12);
  std::vector<char> on_boundary(n, 0);
  const std::array<double, 6> lengths = hex.side_lengths();
  for (int k = 0; k < 6; ++k) {
    const auto& side = hex.sides[k];
    double acc = 0;
    for (std::size_t i = 0; i + 1 < side.size();
         ++i) {  // the side's last vertex is the next corner
      // The fraction the caller fixed (B's boundary arcs follow the curve
      // maps; common_boundary.h gives both hexagons one polygon), else arc length.
      const Index v = side[i];
      const bool given = i > 0 && v < static_cast<Index>(hex.side_fraction.size()) &&
                         std::isfinite(hex.side_fraction[v]);
      const double s = given ? hex.side_fraction[v] : lengths[k] > 0 ? acc / lengths[k] : 0;
      P(side[i], k) = (1 - s) * (1 - s);
      P(side[i], 6 + k) = 2 * s * (1 - s);
      P(side[i], (k + 1) % 6) = s * s;
      on_boundary[side[i]] = 1;
      acc += m.edge_length(side[i], side[i + 1]);
    }
  }
  HexagonBasis basis;
  basis.weights = weights;
  basis.W = harmonic_extension(m, on_boundary, P, weights);
  return basis;
}

Eigen::MatrixXd straight_basis(const HexagonBasis& basis) {
  Eigen::MatrixXd S = basis.W.leftCols(6);
  for (int k = 0; k < 6; ++k) {
    S.col(k) += 0.5 * basis.W.col(6 + k);            // control k: midpoint of corners k, k+1
    S.col(k) += 0.5 * basis.W.col(6 + (k + 5) % 6);  // control k-1: midpoint of corners k-1, k
  }
  return S;
}

std::vector<Eigen::Vector2d> flatten(const HexagonBasis& basis, const Corners& corners) {
  return flatten(basis, straight_shape(corners));
}

std::vector<Eigen::Vector2d> flatten(const HexagonBasis& basis, const HexagonShape& shape) {
  Eigen::Matrix<double, 12, 2> C;
  for (int k = 0; k < 6; ++k) {
    C.row(k) = shape.corners[k].transpose();
    C.row(6 + k) = shape.controls[k].transpose();
  }
  const Eigen::MatrixXd uv = basis.W * C;
  std::vector<Eigen::Vector2d> out(uv.rows());
  for (Eigen::Index v = 0; v < uv.rows(); ++v) out[v] = uv.row(v).transpose();
  return out;
}

int count_flips(const mesh::TriangleMesh& m, const std::vector<Eigen::Vector2d>& uv) {
  int flips = 0;
  for (const auto& t : m.triangles()) {
    const Eigen::Vector2d a = uv[t[1]] - uv[t[0]], b = uv[t[2]] - uv[t[0]];
    const double area = a.x() * b.y() - a.y() * b.x();
    if (!(area > 0)) ++flips;
  }
  return flips;
}

std::vector<double> triangle_angle_distortion(const mesh::TriangleMesh& m,
                                              const std::vector<Eigen::Vector2d>& uv) {
  auto angle2 = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r) {
    const Eigen::Vector2d u = q - p, v = r - p;
    return std::atan2(std::abs(u.x() * v.y() - u.y() * v.x()), u.dot(v));
  };
  std::vector<double> out(m.n_faces(), 0);
  for (Index f = 0; f < m.n_faces(); ++f) {
    const auto& t = m.triangle(f);
    double sum = 0;
    for (int c = 0; c < 3; ++c) {
      const Index i = t[c], j = t[(c + 1) % 3], k = t[(c + 2) % 3];
      const double a = mesh::corner_angle(m.position(i), m.position(j), m.position(k));
      const double b = angle2(uv[i], uv[j], uv[k]);
      if (a > 0) sum += std::pow((a - b) / a, 2);
    }
    out[f] = sum / 3;
  }
  return out;
}

double angle_distortion(const mesh::TriangleMesh& m, const std::vector<Eigen::Vector2d>& uv) {
  if (m.n_faces() == 0) return 0;
  double sum = 0;
  for (double e : triangle_angle_distortion(m, uv)) sum += e;
  return sum / m.n_faces();
}

}  // namespace tailor::map
