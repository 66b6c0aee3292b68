// Principal curvatures by quadratic height-field fitting over vertex k-rings
// (see curvature.h for the method and the sign convention).
#include "criteria/curvature.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "framework/core/error.h"

namespace tailor::criteria {
namespace {

using mesh::Index;
using mesh::TriangleMesh;

// Relative eigenvalue threshold of the fit's normal matrix. Coordinates are
// scaled to a unit mean radius, so a well-spread neighbourhood has
// eigenvalues of order 1; a (nearly) collinear one has one close to 0.
constexpr double kConditionLimit = 1e-9;

// Collects the vertices within `rings` edge rings of v (v itself first) into
// `ring`. Rings are small, so membership is a linear search.
void collect_rings(const TriangleMesh& mesh, Index v, int rings, std::vector<Index>& ring) {
  ring.clear();
  ring.push_back(v);
  std::size_t begin = 0;
  for (int r = 0; r < rings; ++r) {
    const std::size_t end = ring.size();
    for (std::size_t i = begin; i < end; ++i) {
      mesh.for_each_neighbor(ring[i], [&](Index u) {
        if (std::find(ring.begin(), ring.end(), u) == ring.end()) ring.push_back(u);
      });
    }
    if (ring.size() == end) break;  // the component is exhausted
    begin = end;
  }
}

// A neighbour in v's normal frame: tangent coordinates x, y, height h, and
// the chord-length stretch |d| / sqrt(x^2 + y^2) (see vertex_curvature).
struct LocalPoint {
  double x, y, h, stretch;
};

// Least-squares fit of h = c0 X^2 + c1 X Y + c2 Y^2 [+ c3 x + c4 y] with
// (X, Y) = stretch (x, y). False when the normal equations are
// ill-conditioned.
template <int N>
bool fit_quadric(const std::vector<LocalPoint>& points, Eigen::Matrix<double, N, 1>& coef) {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  Mat normal = Mat::Zero();
  Vec rhs = Vec::Zero();
  for (const LocalPoint& p : points) {
    const double X = p.stretch * p.x, Y = p.stretch * p.y;
    Vec row;
    row(0) = X * X;
    row(1) = X * Y;
    row(2) = Y * Y;
    if constexpr (N == 5) {
      row(3) = p.x;
      row(4) = p.y;
    }
    normal.noalias() += row * row.transpose();
    rhs.noalias() += row * p.h;
  }
  const Eigen::SelfAdjointEigenSolver<Mat> eig(normal);
  if (eig.info() != Eigen::Success) return false;
  const Vec lambda = eig.eigenvalues();  // ascending
  if (!(lambda(N - 1) > 0) || !(lambda(0) > kConditionLimit * lambda(N - 1))) return false;
  coef = eig.eigenvectors() *
         ((eig.eigenvectors().transpose() * rhs).array() / lambda.array()).matrix();
  return coef.allFinite();
}

enum class FitKind { Full, Reduced, Degenerate };

struct VertexCurvature {
  double k_min = 0, k_max = 0;
  FitKind kind = FitKind::Degenerate;
};

// Principal curvatures of the graph h(x, y) = a x^2 + b x y + c y^2 + d x + e y
// at the origin, with the sign flipped so that a graph bending away from +h
// (convex for an outward +h) is positive.
VertexCurvature graph_curvatures(double a, double b, double c, double d, double e) {
  // First fundamental form E, F, G; second L, M, N w.r.t. the upward unit
  // normal (-d, -e, 1) / w.
  const double E = 1 + d * d, F = d * e, G = 1 + e * e;
  const double w2 = 1 + d * d + e * e;  // = E G - F^2
  const double w = std::sqrt(w2);
  const double L = 2 * a / w, M = b / w, N = 2 * c / w;
  const double mean = (E * N + G * L - 2 * F * M) / (2 * w2);
  const double gauss = (L * N - M * M) / w2;
  const double root = std::sqrt(std::max(mean * mean - gauss, 0.0));
  VertexCurvature k;
  k.k_min = -(mean + root);
  k.k_max = -(mean - root);
  return k;
}

VertexCurvature vertex_curvature(const TriangleMesh& mesh,
                                 const std::vector<Eigen::Vector3d>& normals, Index v, int rings,
                                 std::vector<Index>& ring, std::vector<LocalPoint>& local) {
  const Eigen::Vector3d& n = normals[v];
  if (n.squaredNorm() == 0) return {};
  const Eigen::Vector3d t1 = n.unitOrthogonal();
  const Eigen::Vector3d t2 = n.cross(t1);
  collect_rings(mesh, v, rings, ring);
  local.clear();
  double radius2 = 0;
  const Eigen::Vector3d& pv = mesh.position(v);
  for (std::size_t i = 1; i < ring.size(); ++i) {
    const Index u = ring[i];
    // A neighbour whose normal faces away lies on a fold (thin parts of a
    // coarse mesh); it is not on the height field over v's tangent plane.
    if (!(normals[u].dot(n) > 0)) continue;
    const Eigen::Vector3d d = mesh.position(u) - pv;
    const double x = d.dot(t1), y = d.dot(t2), rho2 = x * x + y * y;
    // The stretch |d| / |(x, y)| puts the sample at chord distance |d| along
    // its tangent direction: for a circular normal section of curvature
    // kappa, h = kappa |d|^2 / 2 exactly, while h = kappa rho^2 / 2 only holds
    // to second order. Nearly above v (a fold or a spike): no sample.
    if (!(rho2 > 1e-4 * d.squaredNorm()) || !std::isfinite(rho2)) continue;
    local.push_back({x, y, d.dot(n), std::sqrt(d.squaredNorm() / rho2)});
    radius2 += rho2;
  }
  if (local.size() < 3 || !(radius2 > 0)) return {};
  // Scale to a unit mean radius so the normal equations are well-conditioned
  // whatever the mesh units: with (X, Y, H) = (x, y, h) / s the fitted
  // coefficients are a s, b s, c s, d, e.
  const double s = std::sqrt(radius2 / static_cast<double>(local.size()));
  for (LocalPoint& q : local) {
    q.x /= s;
    q.y /= s;
    q.h /= s;
  }
  VertexCurvature k;
  if (local.size() >= 6) {
    Eigen::Matrix<double, 5, 1> c;
    if (fit_quadric<5>(local, c)) {
      k = graph_curvatures(c(0) / s, c(1) / s, c(2) / s, c(3), c(4));
      k.kind = FitKind::Full;
    }
  }
  if (k.kind == FitKind::Degenerate) {
    Eigen::Matrix<double, 3, 1> c;
    if (fit_quadric<3>(local, c)) {
      k = graph_curvatures(c(0) / s, c(1) / s, c(2) / s, 0, 0);
      k.kind = FitKind::Reduced;
    }
  }
  if (k.kind == FitKind::Degenerate || !std::isfinite(k.k_min) || !std::isfinite(k.k_max))
    return {};
  return k;
}

}  // namespace

bool CurvatureOptions::is_valid(std::string* why) const {
  if (rings < 1 || rings > 4) {
    if (why) *why = fmt::format("curvature rings must be in 1..4, got {}", rings);
    return false;
  }
  return true;
}

std::vector<Eigen::Vector3d> vertex_normals(const TriangleMesh& mesh) {
  const auto& p = mesh.positions();
  const auto& tris = mesh.triangles();
  const long long nf = static_cast<long long>(tris.size());
  // Per-face area vectors, a data-parallel loop (OpenMP). The cross
  // product's length is twice the area: area weighting for free.
  std::vector<Eigen::Vector3d> face(tris.size());
#pragma omp parallel for schedule(static)
  for (long long f = 0; f < nf; ++f) {
    const auto& t = tris[f];
    face[f] = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
  }
  // Accumulated in face order on one thread, so the sums (and everything
  // computed from the normals) are the same for any thread count.
  std::vector<Eigen::Vector3d> normals(mesh.n_vertices(), Eigen::Vector3d::Zero());
  for (long long f = 0; f < nf; ++f) {
    if (!face[f].allFinite()) continue;
    for (Index v : tris[f]) normals[v] += face[f];
  }
  const long long nv = static_cast<long long>(normals.size());
#pragma omp parallel for schedule(static)
  for (long long v = 0; v < nv; ++v) {
    Eigen::Vector3d& n = normals[v];
    const double len = n.norm();
    if (len > 0 && std::isfinite(len))
      n /= len;
    else
      n.setZero();
  }
  return normals;
}

PrincipalCurvatures principal_curvatures(const TriangleMesh& mesh,
                                         const CurvatureOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput(why);
  const Index nv = mesh.n_vertices();
  const std::vector<Eigen::Vector3d> normals = vertex_normals(mesh);
  PrincipalCurvatures out;
  out.k_min.assign(nv, 0.0);
  out.k_max.assign(nv, 0.0);
  std::vector<FitKind> kinds(nv, FitKind::Degenerate);
  // A data-parallel loop over vertices (OpenMP, as the project uses it):
  // every vertex's fit is independent, so results do not depend on threads.
#pragma omp parallel
  {
    std::vector<Index> ring;
    std::vector<LocalPoint> local;
#pragma omp for schedule(dynamic, 256)
    for (long long i = 0; i < static_cast<long long>(nv); ++i) {
      const Index v = static_cast<Index>(i);
      const VertexCurvature k = vertex_curvature(mesh, normals, v, options.rings, ring, local);
      out.k_min[v] = k.k_min;
      out.k_max[v] = k.k_max;
      kinds[v] = k.kind;
    }
  }
  for (FitKind kind : kinds) {
    if (kind == FitKind::Reduced) ++out.n_reduced;
    if (kind == FitKind::Degenerate) ++out.n_degenerate;
  }
  return out;
}

}  // namespace tailor::criteria
