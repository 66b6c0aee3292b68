// SLIM on the composed map of a half-patch pair (see composed_refinement.h).
#include "framework/map/composed_refinement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <nlohmann/json.hpp>

#include "framework/map/triangle_locator.h"

namespace tailor::map {

bool ComposedOptions::is_valid(std::string* why) const {
  if (max_iterations < 0 || max_iterations > 10000) {
    if (why)
      *why = fmt::format("composed-map iterations must be in 0..10000, not {}", max_iterations);
    return false;
  }
  if (!(relative_tolerance >= 0 && relative_tolerance < 1)) {
    if (why) *why = "composed-map tolerance must be in [0, 1)";
    return false;
  }
  return true;
}

nlohmann::json ComposedRefinement::to_json() const {
  return {{"iterations", iterations},     {"initial_energy", initial_energy},
          {"final_energy", final_energy}, {"seconds", seconds},
          {"termination", termination},   {"coverage", coverage}};
}

namespace {

using mesh::Index;
using Tri = std::array<Index, 3>;

double cross2(const Eigen::Vector2d& u, const Eigen::Vector2d& w) {
  return u.x() * w.y() - u.y() * w.x();
}

// A's triangle in its own plane: the gradients of the three hat functions
// (J_u = sum_i u_i g_i^T) and the area.
struct SourceTriangle {
  std::array<Eigen::Vector2d, 3> g;
  double area = 0;
};

std::vector<SourceTriangle> source_triangles(const mesh::TriangleMesh& m) {
  std::vector<SourceTriangle> out(m.n_faces());
  for (Index f = 0; f < m.n_faces(); ++f) {
    const Tri& t = m.triangle(f);
    const Eigen::Vector3d e1 = m.position(t[1]) - m.position(t[0]);
    const Eigen::Vector3d e2 = m.position(t[2]) - m.position(t[0]);
    const double l = e1.norm(), cross = e1.cross(e2).norm();
    SourceTriangle& s = out[f];
    s.area = 0.5 * cross;
    if (!(l > 0 && cross > 0)) continue;  // degenerate on the surface: no weight
    Eigen::Matrix2d S;
    S << l, e1.dot(e2) / l, 0, cross / l;
    const Eigen::Matrix2d inv = S.inverse();
    s.g[1] = inv.row(0).transpose();
    s.g[2] = inv.row(1).transpose();
    s.g[0] = -(s.g[1] + s.g[2]);
  }
  return out;
}

// Where a domain point lies on B: its point of B's surface (scaled) and the
// derivative of that point along the domain (B's triangle there, 3 x 2).
struct OnTarget {
  Eigen::Vector3d point;
  Eigen::Matrix<double, 3, 2> derivative;
};

class Problem {
 public:
  Problem(const mesh::TriangleMesh& a, const mesh::TriangleMesh& b,
          const std::vector<Eigen::Vector2d>& uv_b, double scale, bool symmetric)
      : symmetric_(symmetric),
        a_(a),
        b_(b),
        uv_b_(uv_b),
        scale_(scale),
        source_(source_triangles(a)),
        locator_(uv_b, b.triangles()) {
    for (const SourceTriangle& s : source_) total_area_ += s.area;
    derivative_.resize(b.n_faces());
    for (Index f = 0; f < b.n_faces(); ++f) {
      const Tri& t = b.triangle(f);
      Eigen::Matrix2d Q;
      Q.col(0) = uv_b[t[1]] - uv_b[t[0]];
      Q.col(1) = uv_b[t[2]] - uv_b[t[0]];
      Eigen::Matrix<double, 3, 2> P;
      P.col(0) = scale * (b.position(t[1]) - b.position(t[0]));
      P.col(1) = scale * (b.position(t[2]) - b.position(t[0]));
      const double det = Q.determinant();
      derivative_[f] = det > 0 ? Eigen::Matrix<double, 3, 2>(P * Q.inverse())
                               : Eigen::Matrix<double, 3, 2>::Zero();
    }
  }

  // The face of B's flattening that holds `p`, walking from `start` across
  // the edge each step leaves (B's flattening is fold-free, so the walk
  // heads straight for p); the tree's closest point where the walk leaves
  // the domain or takes too long. Images move little between evaluations,
  // so the walk is a few steps from the face found last time.
  SurfacePoint locate(const Eigen::Vector2d& p, Index start) const {
    Index f = start;
    for (int step = 0; f != mesh::kInvalid && step < 64; ++step) {
      const Tri& t = b_.triangle(f);
      const Eigen::Vector2d &q0 = uv_b_[t[0]], &q1 = uv_b_[t[1]], &q2 = uv_b_[t[2]];
      const double area = cross2(q1 - q0, q2 - q0);
      if (!(area > 0)) break;
      const Eigen::Vector3d bary(cross2(q1 - p, q2 - p) / area, cross2(q2 - p, q0 - p) / area,
                                 cross2(q0 - p, q1 - p) / area);
      int worst = 0;
      for (int i = 1; i < 3; ++i)
        if (bary[i] < bary[worst]) worst = i;
      if (bary[worst] >= -1e-12) return {f, bary.cwiseMax(0.0) / bary.cwiseMax(0.0).sum()};
      // Leave across the edge opposite corner `worst`: halfedge (worst + 1) % 3.
      const Index h = b_.opposite(3 * f + (worst + 1) % 3);
      f = h == mesh::kInvalid ? mesh::kInvalid : mesh::TriangleMesh::face(h);
    }
    return locator_.closest(p).at;
  }

  // Every A vertex's point on B (the faces found are kept as the next start).
  std::vector<OnTarget> images(const std::vector<Eigen::Vector2d>& uv) const {
    std::vector<OnTarget> out(uv.size());
    if (last_face_.size() != uv.size()) {
      last_face_.resize(uv.size());
      for (std::size_t v = 0; v < uv.size(); ++v) last_face_[v] = locator_.closest(uv[v]).at.face;
    }
    for (std::size_t v = 0; v < uv.size(); ++v) {
      const SurfacePoint p = locate(uv[v], last_face_[v]);
      last_face_[v] = p.face;
      const Tri& s = b_.triangle(p.face);
      out[v].point = scale_ * (p.bary[0] * b_.position(s[0]) + p.bary[1] * b_.position(s[1]) +
                               p.bary[2] * b_.position(s[2]));
      out[v].derivative = derivative_[p.face];
    }
    return out;
  }

  // The chord map of A's triangle f onto B: its 3 x 2 Jacobian.
  Eigen::Matrix<double, 3, 2> jacobian(Index f, const std::vector<OnTarget>& on) const {
    const Tri& t = a_.triangle(f);
    Eigen::Matrix<double, 3, 2> J = Eigen::Matrix<double, 3, 2>::Zero();
    for (int i = 0; i < 3; ++i) J += on[t[i]].point * source_[f].g[i].transpose();
    return J;
  }

  // Mean symmetric Dirichlet energy of the chord map; +infinity at a fold of
  // uv (the domain) or a collapsed chord.
  double energy(const std::vector<Eigen::Vector2d>& uv) const {
    for (const Tri& t : a_.triangles())
      if (!(cross2(uv[t[1]] - uv[t[0]], uv[t[2]] - uv[t[0]]) > 0))
        return std::numeric_limits<double>::infinity();
    const std::vector<OnTarget> on = images(uv);
    double e = 0, measure = 0;
    for (Index f = 0; f < a_.n_faces(); ++f) {
      if (!(source_[f].area > 0)) continue;
      const Eigen::Matrix<double, 3, 2> J = jacobian(f, on);
      const Eigen::Matrix2d G = J.transpose() * J;
      const double det = G.determinant(), trace = G.trace();
      if (!(det > 1e-300)) return std::numeric_limits<double>::infinity();
      // Both directions: A's area weighs A -> B, the image's area (A's times
      // the area ratio sqrt(det)) weighs the inverse B -> A, whose symmetric
      // Dirichlet density is the same.
      const double w = symmetric_ ? 0.5 * source_[f].area * (1 + std::sqrt(det)) : source_[f].area;
      e += w * (trace + trace / det);
      measure += w;
    }
    return measure > 0 ? e / measure : 0;
  }

  // The summed area of A's chord images over B's area (both scaled): 1 for
  // a bijection of the half-patches up to the chord error, above 1 where the
  // images fold over or wrap (a zero flip count does not show that).
  double image_coverage(const std::vector<Eigen::Vector2d>& uv) const {
    const std::vector<OnTarget> on = images(uv);
    double image = 0;
    for (const Tri& t : a_.triangles())
      image +=
          0.5 * (on[t[1]].point - on[t[0]].point).cross(on[t[2]].point - on[t[0]].point).norm();
    double target = 0;
    for (const Tri& t : b_.triangles())
      target += 0.5 * scale_ * scale_ *
                (b_.position(t[1]) - b_.position(t[0]))
                    .cross(b_.position(t[2]) - b_.position(t[0]))
                    .norm();
    return target > 0 ? image / target : 0;
  }

  // One SLIM proposal (Rabinovich et al. 2017) for the chord map: closest
  // rotations and weights per triangle, then the weighted least-squares step
  // with each vertex's point on B linearized along the domain (its
  // triangle's derivative), a Gauss-Newton step on the proxy.
  std::vector<Eigen::Vector2d> proposal(const std::vector<Eigen::Vector2d>& uv,
                                        const std::vector<Index>& free_id, Index n_free) const {
    const std::vector<OnTarget> on = images(uv);
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(static_cast<std::size_t>(a_.n_faces()) * 36);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * n_free);
    for (Index f = 0; f < a_.n_faces(); ++f) {
      const SourceTriangle& st = source_[f];
      if (!(st.area > 0)) continue;
      const Tri& t = a_.triangle(f);
      const Eigen::Matrix<double, 3, 2> J = jacobian(f, on);
      // The symmetric weight of energy(), frozen for this step.
      const double weight =
          symmetric_
              ? 0.5 * st.area * (1 + std::sqrt(std::max((J.transpose() * J).determinant(), 0.0)))
              : st.area;
      const Eigen::JacobiSVD<Eigen::Matrix<double, 3, 2>> svd(
          J, Eigen::ComputeFullU | Eigen::ComputeFullV);
      const Eigen::Matrix<double, 3, 2> U = svd.matrixU().leftCols<2>();
      const Eigen::Matrix2d V = svd.matrixV();
      const Eigen::Vector2d sigma = svd.singularValues();
      Eigen::Vector2d w;
      for (int i = 0; i < 2; ++i) {
        const double x = std::max(sigma(i), 1e-12);
        w(i) = std::abs(x - 1) < 1e-8 ? 2.0 : std::sqrt((x - std::pow(x, -3)) / (x - 1));
      }
      const Eigen::Matrix<double, 3, 2> R = U * V.transpose();
      const Eigen::Matrix2d W = V * w.asDiagonal() * V.transpose();
      // Residual (J + sum_i M_i du_i g_i^T - R) W, entry (r, c):
      // sum_{i,k} M_i(r, k) (g_i^T W)(c) du_i^k + ((J - R) W)(r, c).
      const Eigen::Matrix<double, 3, 2> base = (J - R) * W;
      std::array<Eigen::Vector2d, 3> gw;
      for (int i = 0; i < 3; ++i) gw[i] = W.transpose() * st.g[i];
      std::array<Index, 6> var;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 2; ++k) {
          const Index id = free_id[t[i]];
          var[2 * i + k] = id < 0 ? -1 : 2 * id + k;
        }
      // The triangle's 6 x 6 block of the normal equations and its right side.
      Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 2; ++c) {
          Eigen::Matrix<double, 6, 1> coef;
          for (int i = 0; i < 3; ++i)
            for (int k = 0; k < 2; ++k) coef(2 * i + k) = on[t[i]].derivative(r, k) * gw[i](c);
          H.noalias() += coef * coef.transpose();
          g -= base(r, c) * coef;
        }
      for (int x = 0; x < 6; ++x) {
        if (var[x] < 0) continue;
        rhs(var[x]) += weight * g(x);
        for (int y = 0; y < 6; ++y)
          if (var[y] >= 0) triplets.emplace_back(var[x], var[y], weight * H(x, y));
      }
    }
    // A small Tikhonov term keeps the system definite where a vertex's
    // derivative vanishes (it lies on a collapsed triangle of B).
    for (Index i = 0; i < 2 * n_free; ++i) triplets.emplace_back(i, i, 1e-12 * total_area_);
    Eigen::SparseMatrix<double> N(2 * n_free, 2 * n_free);
    N.setFromTriplets(triplets.begin(), triplets.end());
    // The pattern is the same every step (explicit zeros are kept): its
    // ordering and symbolic factorization are computed once.
    if (!analyzed_) {
      solver_.analyzePattern(N);
      analyzed_ = true;
    }
    solver_.factorize(N);
    std::vector<Eigen::Vector2d> out = uv;
    if (solver_.info() != Eigen::Success) return out;
    const Eigen::VectorXd x = solver_.solve(rhs);
    if (solver_.info() != Eigen::Success || !x.allFinite()) return out;
    for (std::size_t v = 0; v < uv.size(); ++v)
      if (free_id[v] >= 0)
        out[v] = uv[v] + Eigen::Vector2d(x(2 * free_id[v]), x(2 * free_id[v] + 1));
    return out;
  }

 private:
  bool symmetric_ = true;
  const mesh::TriangleMesh& a_;
  const mesh::TriangleMesh& b_;
  const std::vector<Eigen::Vector2d>& uv_b_;
  double scale_ = 1;
  mutable std::vector<Index> last_face_;  // per A vertex: its face of B last found
  mutable Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
  mutable bool analyzed_ = false;
  std::vector<SourceTriangle> source_;
  std::vector<Eigen::Matrix<double, 3, 2>> derivative_;  // per B face
  TriangleLocator locator_;
  double total_area_ = 0;
};

// Smallest positive root of a s^2 + b s + c (c > 0: positive at s = 0), or +inf.
double first_positive_root(double a, double b, double c) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double scale = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (scale == 0) return inf;
  if (std::abs(a) <= 1e-14 * scale) {
    return b < 0 ? -c / b : inf;
  }
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return inf;
  const double sq = std::sqrt(disc);
  // Stable roots.
  const double q = -0.5 * (b + (b >= 0 ? sq : -sq));
  double r1 = q / a, r2 = q != 0 ? c / q : inf;
  if (r1 > r2) std::swap(r1, r2);
  if (r1 > 0) return r1;
  if (r2 > 0) return r2;
  return inf;
}

}  // namespace

double max_fold_free_step(const std::vector<Tri>& triangles, const std::vector<Eigen::Vector2d>& uv,
                          const std::vector<Eigen::Vector2d>& d, double t_max) {
  double t = t_max;
  for (const Tri& f : triangles) {
    const Eigen::Vector2d e1 = uv[f[1]] - uv[f[0]], e2 = uv[f[2]] - uv[f[0]];
    const Eigen::Vector2d d1 = d[f[1]] - d[f[0]], d2 = d[f[2]] - d[f[0]];
    // area(s) = cross(e1 + s d1, e2 + s d2) = a s^2 + b s + c
    const double a = cross2(d1, d2), b = cross2(e1, d2) + cross2(d1, e2), c = cross2(e1, e2);
    if (!(c > 0)) return 0;
    t = std::min(t, first_positive_root(a, b, c));
  }
  return t;
}

double composed_symmetric_dirichlet(const mesh::TriangleMesh& mesh_a,
                                    const std::vector<Eigen::Vector2d>& uv_a,
                                    const mesh::TriangleMesh& mesh_b,
                                    const std::vector<Eigen::Vector2d>& uv_b, double scale) {
  return Problem(mesh_a, mesh_b, uv_b, scale, true).energy(uv_a);
}

ComposedRefinement refine_composed(const mesh::TriangleMesh& mesh_a,
                                   std::vector<Eigen::Vector2d>& uv_a,
                                   const mesh::TriangleMesh& mesh_b,
                                   const std::vector<Eigen::Vector2d>& uv_b, double scale,
                                   const ComposedOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  ComposedRefinement out;
  const Problem problem(mesh_a, mesh_b, uv_b, scale, options.symmetric);
  double energy = problem.energy(uv_a);
  out.initial_energy = out.final_energy = energy;
  auto finish = [&](std::string why) {
    out.termination = std::move(why);
    out.final_energy = energy;
    out.coverage = problem.image_coverage(uv_a);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  };
  if (!std::isfinite(energy)) return finish("not run: the start folds");
  std::vector<Index> free_id(mesh_a.n_vertices(), -1);
  Index n_free = 0;
  for (Index v = 0; v < mesh_a.n_vertices(); ++v)
    if (!mesh_a.is_boundary_vertex(v)) free_id[v] = n_free++;
  if (n_free == 0) return finish("not run: no interior vertex");
  std::vector<Eigen::Vector2d> direction(uv_a.size()), trial(uv_a.size());
  for (int it = 0; it < options.max_iterations; ++it) {
    const std::vector<Eigen::Vector2d> target = problem.proposal(uv_a, free_id, n_free);
    for (std::size_t v = 0; v < uv_a.size(); ++v) direction[v] = target[v] - uv_a[v];
    // Never reach a fold: 0.9 of the first root of any triangle's area.
    double step = std::min(1.0, 0.9 * max_fold_free_step(mesh_a.triangles(), uv_a, direction, 2.0));
    double trial_energy = std::numeric_limits<double>::infinity();
    for (int halvings = 0; halvings < 30 && step > 0; ++halvings, step *= 0.5) {
      for (std::size_t v = 0; v < uv_a.size(); ++v) trial[v] = uv_a[v] + step * direction[v];
      trial_energy = problem.energy(trial);
      if (trial_energy < energy) break;
    }
    out.iterations = it + 1;
    if (!(trial_energy < energy)) return finish("no descent");
    const double decrease = (energy - trial_energy) / energy;
    uv_a.swap(trial);
    energy = trial_energy;
    if (decrease < options.relative_tolerance) return finish("converged");
  }
  return finish("iteration limit");
}

}  // namespace tailor::map
