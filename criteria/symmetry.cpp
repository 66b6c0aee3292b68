// Symmetry-plane estimation (PCA candidates, mirror scores on a CGAL AABB
// tree, mirror-ICP refinement) and the symmetry field.
#include "criteria/symmetry.h"

#include <algorithm>
#include <cmath>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "framework/core/error.h"

namespace tailor::criteria {
namespace {

using mesh::Index;
using mesh::TriangleMesh;

using Kernel = CGAL::Simple_cartesian<double>;
using CgalPoint = Kernel::Point_3;
using CgalTriangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<CgalTriangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Eigen::Vector3d reflect(const Eigen::Vector3d& p, const Eigen::Vector3d& c,
                        const Eigen::Vector3d& n) {
  return p - 2.0 * (p - c).dot(n) * n;
}

// Everything the mirror scores of one mesh share: the surface's AABB tree,
// the sample vertices, the area-weighted centroid, covariance and scale.
class MirrorScorer {
 public:
  MirrorScorer(const TriangleMesh& mesh, const SymmetryEstimateOptions& options) {
    const auto& p = mesh.positions();
    const Index nv = mesh.n_vertices();
    std::vector<double> vertex_area(nv, 0.0);
    double total_area = 0, edge_sum = 0;
    Eigen::Vector3d weighted_sum = Eigen::Vector3d::Zero();
    for (const auto& t : mesh.triangles()) {
      const double area = 0.5 * (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).norm();
      for (int i = 0; i < 3; ++i) edge_sum += (p[t[(i + 1) % 3]] - p[t[i]]).norm();
      if (!(area > 0) || !std::isfinite(area)) continue;  // degenerate: no surface
      total_area += area;
      weighted_sum += area * (p[t[0]] + p[t[1]] + p[t[2]]) / 3.0;
      for (Index v : t) vertex_area[v] += area / 3.0;
      triangles_.emplace_back(CgalPoint(p[t[0]].x(), p[t[0]].y(), p[t[0]].z()),
                              CgalPoint(p[t[1]].x(), p[t[1]].y(), p[t[1]].z()),
                              CgalPoint(p[t[2]].x(), p[t[2]].y(), p[t[2]].z()));
    }
    mean_edge_ = mesh.n_faces() > 0 ? edge_sum / (3.0 * mesh.n_faces()) : 0.0;
    // Without area (no faces, or all degenerate) every vertex weighs the same.
    const bool uniform = !(total_area > 0);
    double weight_sum = 0;
    if (uniform) {
      centroid_.setZero();
      for (const auto& q : p) centroid_ += q;
      if (nv > 0) centroid_ /= nv;
    } else {
      centroid_ = weighted_sum / total_area;
    }
    covariance_.setZero();
    for (Index v = 0; v < nv; ++v) {
      const double w = uniform ? 1.0 : vertex_area[v];
      const Eigen::Vector3d d = p[v] - centroid_;
      covariance_ += w * d * d.transpose();
      weight_sum += w;
    }
    if (weight_sum > 0) covariance_ /= weight_sum;
    scale_ = std::sqrt(covariance_.trace());
    if (!(scale_ > 0) || !std::isfinite(scale_)) scale_ = 1.0;

    const Index stride = std::max<Index>(1, (nv + options.max_samples - 1) / options.max_samples);
    for (Index v = 0; v < nv; v += stride) samples_.push_back(p[v]);
    if (!triangles_.empty()) {
      tree_.insert(triangles_.begin(), triangles_.end());
      tree_.build();
      tree_.accelerate_distance_queries();  // built now, so queries are const
    }
  }

  const Eigen::Vector3d& centroid() const { return centroid_; }
  const Eigen::Matrix3d& covariance() const { return covariance_; }
  double scale() const { return scale_; }
  double mean_edge() const { return mean_edge_; }

  // Closest point of each sample's mirror image on the surface.
  std::vector<Eigen::Vector3d> mirror_partners(const Eigen::Vector3d& c,
                                               const Eigen::Vector3d& n) const {
    std::vector<Eigen::Vector3d> q(samples_.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, samples_.size(), 64),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) {
                          const Eigen::Vector3d m = reflect(samples_[i], c, n);
                          if (triangles_.empty()) {
                            q[i] = m;
                            continue;
                          }
                          const CgalPoint x = tree_.closest_point(CgalPoint(m.x(), m.y(), m.z()));
                          q[i] = Eigen::Vector3d(x.x(), x.y(), x.z());
                        }
                      });
    return q;
  }

  double score(const Eigen::Vector3d& c, const Eigen::Vector3d& n) const {
    if (samples_.empty()) return 0.0;
    const std::vector<Eigen::Vector3d> q = mirror_partners(c, n);
    double sum = 0;  // summed in order: deterministic
    for (std::size_t i = 0; i < q.size(); ++i) sum += (reflect(samples_[i], c, n) - q[i]).norm();
    return sum / static_cast<double>(q.size()) / scale_;
  }

  // One mirror-ICP step: the plane that best maps each sample onto its
  // current partner. False when the pairs give no direction.
  bool refine(const Eigen::Vector3d& c, const Eigen::Vector3d& n, Eigen::Vector3d& c_out,
              Eigen::Vector3d& n_out) const {
    if (samples_.empty()) return false;
    const std::vector<Eigen::Vector3d> q = mirror_partners(c, n);
    Eigen::Vector3d direction = Eigen::Vector3d::Zero(), mid = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < q.size(); ++i) {
      const Eigen::Vector3d d = samples_[i] - q[i];
      direction += d.dot(n) >= 0 ? d : Eigen::Vector3d(-d);
      mid += 0.5 * (samples_[i] + q[i]);
    }
    const double len = direction.norm();
    if (!(len > 0) || !std::isfinite(len)) return false;
    n_out = direction / len;
    c_out = mid / static_cast<double>(q.size());
    return c_out.allFinite();
  }

 private:
  std::vector<CgalTriangle> triangles_;
  Tree tree_;
  std::vector<Eigen::Vector3d> samples_;
  Eigen::Vector3d centroid_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Zero();
  double scale_ = 1.0, mean_edge_ = 0.0;
};

// Sign convention for reported normals: the largest component is positive.
Eigen::Vector3d canonical_normal(const Eigen::Vector3d& n) {
  Index i;
  n.cwiseAbs().maxCoeff(&i);
  return n[i] < 0 ? Eigen::Vector3d(-n) : n;
}

}  // namespace

nlohmann::json SymmetryPlane::to_json() const {
  nlohmann::json j{{"point", {point.x(), point.y(), point.z()}},
                   {"normal", {normal.x(), normal.y(), normal.z()}},
                   {"source", estimated ? "estimated" : "given"},
                   {"mirror_score", nullptr}};
  if (std::isfinite(mirror_score)) j["mirror_score"] = mirror_score;
  return j;
}

bool SymmetryEstimateOptions::is_valid(std::string* why) const {
  if (max_samples < 1) {
    if (why) *why = fmt::format("symmetry max_samples must be >= 1, got {}", max_samples);
    return false;
  }
  if (refine_iterations < 0) {
    if (why)
      *why = fmt::format("symmetry refine_iterations must be >= 0, got {}", refine_iterations);
    return false;
  }
  return true;
}

double mirror_score(const TriangleMesh& mesh, const Eigen::Vector3d& point,
                    const Eigen::Vector3d& normal, const SymmetryEstimateOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput(why);
  return MirrorScorer(mesh, options).score(point, normal);
}

SymmetryPlane estimate_symmetry_plane(const TriangleMesh& mesh,
                                      const SymmetryEstimateOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput(why);
  SymmetryPlane best;
  best.estimated = true;
  if (mesh.n_vertices() == 0) {
    best.mirror_score = 0;
    return best;
  }
  const MirrorScorer scorer(mesh, options);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scorer.covariance());
  struct Candidate {
    SymmetryPlane plane;
    double axis_variance;
  };
  std::vector<Candidate> candidates;
  for (int axis = 2; axis >= 0; --axis) {  // largest principal axis first
    SymmetryPlane plane;
    plane.estimated = true;
    plane.point = scorer.centroid();
    plane.normal = eig.eigenvectors().col(axis).normalized();
    plane.mirror_score = scorer.score(plane.point, plane.normal);
    for (int it = 0; it < options.refine_iterations; ++it) {
      Eigen::Vector3d c, n;
      if (!scorer.refine(plane.point, plane.normal, c, n)) break;
      const double s = scorer.score(c, n);
      if (!(s < plane.mirror_score)) break;  // ICP stalled or diverged
      const bool converged = plane.mirror_score - s < 1e-3 * plane.mirror_score;
      plane.point = c;
      plane.normal = n;
      plane.mirror_score = s;
      if (converged) break;
    }
    candidates.push_back({plane, eig.eigenvalues()(axis)});
  }
  double best_score = candidates.front().plane.mirror_score;
  for (const Candidate& c : candidates) best_score = std::min(best_score, c.plane.mirror_score);
  // Exact symmetries differ only by sampling noise, far below an edge length.
  const double tolerance = 0.1 * scorer.mean_edge() / scorer.scale();
  for (const Candidate& c : candidates) {  // by decreasing axis variance
    if (c.plane.mirror_score <= best_score + tolerance) {
      best = c.plane;
      break;
    }
  }
  best.normal = canonical_normal(best.normal);
  return best;
}

std::vector<double> symmetry_field(const TriangleMesh& mesh, const SymmetryPlane& plane,
                                   double floor) {
  const auto& p = mesh.positions();
  std::vector<double> d(p.size());
  double max_d = 0;
  for (std::size_t v = 0; v < p.size(); ++v) {
    d[v] = std::abs((p[v] - plane.point).dot(plane.normal));
    if (std::isfinite(d[v])) max_d = std::max(max_d, d[v]);
  }
  for (double& x : d) x = max_d > 0 ? clamp_field(x / max_d, floor) : 1.0;
  return d;
}

SymmetryPlaneChoice::SymmetryPlaneChoice(const std::optional<std::array<double, 6>>& given) {
  if (!given) return;
  const auto& g = *given;
  SymmetryPlane plane;
  plane.point = Eigen::Vector3d(g[0], g[1], g[2]);
  // stableNormalized: no overflow for huge components (checked by CriterionOptions::is_valid).
  // (then normalized again: denormal components keep few bits, the first pass is only ~unit).
  plane.normal = Eigen::Vector3d(g[3], g[4], g[5]).stableNormalized().normalized();
  given_ = plane;
}

SymmetryPlane SymmetryPlaneChoice::resolve(const TriangleMesh& mesh) const {
  if (given_) return *given_;
  SymmetryPlane plane = estimate_symmetry_plane(mesh);
  std::lock_guard lock(mutex_);
  last_ = plane;
  return plane;
}

nlohmann::json SymmetryPlaneChoice::to_json() const {
  if (given_) return given_->to_json();
  std::lock_guard lock(mutex_);
  return last_ ? last_->to_json() : nlohmann::json(nullptr);
}

}  // namespace tailor::criteria
