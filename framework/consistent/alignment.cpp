// Similarity alignment of two surfaces (see alignment.h).
//
// Samples: stratified by area (sample k falls in the k-th of N equal slices
// of the cumulative face area, at a hashed offset and hashed barycentric
// coordinates), so they depend only on the mesh and k, and a transformed copy
// of a mesh gets the transformed samples. Distances from a sample to the other
// surface are point-to-triangle distances to the faces found through a
// kd-tree of face centroids (see SurfaceIndex), so the Chamfer distance of two
// meshings of one shape is their geometric difference, not the sample spacing.
#include "framework/consistent/alignment.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/Simple_cartesian.h>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "framework/core/error.h"

namespace tailor::consistent {
namespace {

using mesh::Index;
using Vec3 = Eigen::Vector3d;

constexpr int kMinSamples = 16;
constexpr int kMaxSamples = 10'000'000;
constexpr int kMaxRefine = 1000;
// Candidates whose Chamfer distances differ by less than this (in units of
// A's radius) are ties, ranked by the sample-to-sample distance.
constexpr double kTieTolerance = 1e-9;
// ICP stops when a step improves the Chamfer distance by less than this fraction.
constexpr double kRefineMinGain = 1e-3;
// Centroids whose faces (and their neighbours) are tried for a nearest point.
constexpr unsigned kNearestCentroids = 8;

// ---------------------------------------------------------------- sampling

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// A uniform number in [0, 1) from (k, stream).
double hashed_unit(std::uint64_t k, std::uint64_t stream) {
  const std::uint64_t h = splitmix64(splitmix64(k * 4 + stream) ^ 0x5a17a11f0c0ffeeull);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

struct Samples {
  std::vector<Vec3> points;
};

Samples sample_surface(const mesh::TriangleMesh& m, int n) {
  const auto& p = m.positions();
  const auto& tris = m.triangles();
  std::vector<double> cumulative(tris.size());
  double total = 0;
  for (std::size_t f = 0; f < tris.size(); ++f) {
    const auto& t = tris[f];
    total += 0.5 * (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).norm();
    cumulative[f] = total;
  }
  Samples s;
  s.points.reserve(n);
  for (int k = 0; k < n; ++k) {
    const double target = (k + hashed_unit(k, 0)) / n * total;
    auto it = std::upper_bound(cumulative.begin(), cumulative.end(), target);
    // Rounding may put the target at the total: take the last face of positive area.
    if (it == cumulative.end()) --it;
    while (it != cumulative.begin() && *it == *(it - 1)) --it;
    const Index f = static_cast<Index>(it - cumulative.begin());
    const double r = std::sqrt(hashed_unit(k, 1)), w = hashed_unit(k, 2);
    const auto& t = tris[f];
    s.points.push_back((1 - r) * p[t[0]] + r * (1 - w) * p[t[1]] + r * w * p[t[2]]);
  }
  return s;
}

// Closest point of triangle (a, b, c) to q (by the Voronoi regions of its
// vertices, edges and interior).
Vec3 closest_on_triangle(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, aq = q - a;
  const double d1 = ab.dot(aq), d2 = ac.dot(aq);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bq = q - b;
  const double d3 = ab.dot(bq), d4 = ac.dot(bq);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cq = q - c;
  const double d5 = ab.dot(cq), d6 = ac.dot(cq);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = va + vb + vc;
  if (!(denom > 0)) return a;  // degenerate triangle (its vertices are then handled above)
  return a + (vb / denom) * ab + (vc / denom) * ac;
}

// ------------------------------------------------------------- kd-tree index

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;

// Point id -> its point, for CGAL's Search_traits_adapter.
struct IdPointMap {
  using key_type = std::uint32_t;
  using value_type = Point;
  using reference = const Point&;
  using category = boost::lvalue_property_map_tag;
  const std::vector<Point>* points = nullptr;
  friend reference get(const IdPointMap& map, key_type k) { return (*map.points)[k]; }
};

using Traits =
    CGAL::Search_traits_adapter<std::uint32_t, IdPointMap, CGAL::Search_traits_3<Kernel>>;
using KnnSearch = CGAL::Orthogonal_k_neighbor_search<Traits>;
using KdTree = KnnSearch::Tree;

// A built kd-tree over points (ids 0..n-1). Not movable: the tree refers to
// the point vector.
class PointTree {
 public:
  explicit PointTree(const std::vector<Vec3>& points) {
    points_.reserve(points.size());
    for (const Vec3& p : points) points_.emplace_back(p.x(), p.y(), p.z());
    std::vector<std::uint32_t> ids(points_.size());
    for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::uint32_t>(i);
    tree_.emplace(ids.begin(), ids.end(), KdTree::Splitter(), Traits(IdPointMap{&points_}));
    tree_->build();  // now const queries are safe from several threads
  }
  PointTree(const PointTree&) = delete;
  PointTree& operator=(const PointTree&) = delete;

  const KdTree& tree() const { return *tree_; }
  IdPointMap map() const { return IdPointMap{&points_}; }

 private:
  std::vector<Point> points_;
  std::optional<KdTree> tree_;
};

struct Nearest {
  double distance = 0;
  Vec3 closest = Vec3::Zero();
};

// One surface: its samples, and point-to-surface distances through a kd-tree
// of its face centroids: the nearest point on the faces of the
// kNearestCentroids nearest centroids and on their edge neighbours. This is
// never below the true distance and equals it unless the nearest face is
// neither among nor next to those faces. On the test models (generated
// chains, fertility) every Chamfer distance agreed to 3 significant digits
// with an exact search (all faces whose centroid lies within the best
// distance plus the largest face radius), which cost 20 times as much.
class SurfaceIndex {
 public:
  SurfaceIndex(const mesh::TriangleMesh& m, int n_samples)
      : mesh_(m),
        samples_(sample_surface(m, n_samples)),
        centroids_(face_centroids(m)),
        sample_tree_(samples_.points) {}

  const Samples& samples() const { return samples_; }

  Nearest nearest_on_surface(const Vec3& q) const {
    const Point query(q.x(), q.y(), q.z());
    Nearest best;
    double best_sq = std::numeric_limits<double>::infinity();
    auto try_face = [&](Index f) {
      const auto& t = mesh_.triangle(f);
      const Vec3 c =
          closest_on_triangle(q, mesh_.position(t[0]), mesh_.position(t[1]), mesh_.position(t[2]));
      const double d = (c - q).squaredNorm();
      if (d < best_sq) {
        best_sq = d;
        best.closest = c;
      }
    };
    // The faces of the nearest centroids and their edge neighbours.
    const KnnSearch knn(centroids_.tree(), query, kNearestCentroids, 0.0, true,
                        KnnSearch::Distance(centroids_.map()));
    Index tried[4 * kNearestCentroids];
    int n_tried = 0;
    for (auto it = knn.begin(); it != knn.end(); ++it) {
      const Index f = static_cast<Index>(it->first);
      for (int k = -1; k < 3; ++k) {
        const Index g = k < 0 ? f : mesh_.opposite(3 * f + k);
        if (g == mesh::kInvalid) continue;
        const Index face = k < 0 ? f : mesh::TriangleMesh::face(g);
        if (std::find(tried, tried + n_tried, face) != tried + n_tried) continue;
        tried[n_tried++] = face;
        try_face(face);
      }
    }
    best.distance = std::sqrt(best_sq);
    return best;
  }

  double nearest_sample_distance(const Vec3& q) const {
    const KnnSearch search(sample_tree_.tree(), Point(q.x(), q.y(), q.z()), 1, 0.0, true,
                           KnnSearch::Distance(sample_tree_.map()));
    return std::sqrt(search.begin()->second);
  }

 private:
  static std::vector<Vec3> face_centroids(const mesh::TriangleMesh& m) {
    std::vector<Vec3> c;
    c.reserve(m.n_faces());
    for (const auto& t : m.triangles())
      c.push_back((m.position(t[0]) + m.position(t[1]) + m.position(t[2])) / 3.0);
    return c;
  }

  const mesh::TriangleMesh& mesh_;
  Samples samples_;
  PointTree centroids_;
  PointTree sample_tree_;
};

// ------------------------------------------------------------- evaluation

struct Evaluation {
  double chamfer = 0;  // in units of A's radius
  // ICP pairs (source in B's frame, target in A's frame).
  std::vector<Vec3> source, target;
};

// Runs f(i) for i in [0, n) in parallel and returns the results in order.
template <class T, class F>
std::vector<T> parallel_map(std::size_t n, F&& f) {
  std::vector<T> out(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 128),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) out[i] = f(i);
                    });
  return out;
}

// Symmetric mean point-to-surface distance of the two sample sets.
Evaluation evaluate(const SurfaceIndex& a, const SurfaceIndex& b, const Similarity& b_to_a,
                    double radius_a, bool want_pairs) {
  const Similarity a_to_b = b_to_a.inverse();
  const auto& sa = a.samples().points;
  const auto& sb = b.samples().points;
  const std::size_t nb = sb.size(), na = sa.size();
  const std::vector<Nearest> res = parallel_map<Nearest>(nb + na, [&](std::size_t i) {
    return i < nb ? a.nearest_on_surface(b_to_a.apply(sb[i]))
                  : b.nearest_on_surface(a_to_b.apply(sa[i - nb]));
  });
  // Sums in a fixed order: the result does not depend on the thread count.
  double ab = 0, ba = 0;
  for (std::size_t i = 0; i < nb; ++i) ab += res[i].distance;
  for (std::size_t i = nb; i < nb + na; ++i) ba += res[i].distance;
  Evaluation e;
  e.chamfer = 0.5 * (ab / nb + b_to_a.scale * ba / na) / radius_a;  // B's units -> A's
  if (want_pairs) {
    e.source.reserve(nb + na);
    e.target.reserve(nb + na);
    for (std::size_t i = 0; i < nb; ++i) {
      e.source.push_back(sb[i]);
      e.target.push_back(res[i].closest);
    }
    for (std::size_t i = 0; i < na; ++i) {
      e.source.push_back(res[nb + i].closest);
      e.target.push_back(sa[i]);
    }
  }
  return e;
}

// Symmetric mean sample-to-nearest-sample distance (the tie-break).
double sample_chamfer(const SurfaceIndex& a, const SurfaceIndex& b, const Similarity& b_to_a,
                      double radius_a) {
  const Similarity a_to_b = b_to_a.inverse();
  const auto& sa = a.samples().points;
  const auto& sb = b.samples().points;
  const std::size_t nb = sb.size(), na = sa.size();
  const std::vector<double> d = parallel_map<double>(nb + na, [&](std::size_t i) {
    return i < nb ? a.nearest_sample_distance(b_to_a.apply(sb[i]))
                  : b.nearest_sample_distance(a_to_b.apply(sa[i - nb]));
  });
  double ab = 0, ba = 0;
  for (std::size_t i = 0; i < nb; ++i) ab += d[i];
  for (std::size_t i = nb; i < nb + na; ++i) ba += d[i];
  return 0.5 * (ab / nb + b_to_a.scale * ba / na) / radius_a;
}

// The rigid motion (scale kept) minimising sum |s R x_i + t - y_i|^2.
Similarity fit_rigid(const std::vector<Vec3>& x, const std::vector<Vec3>& y, double scale) {
  Vec3 mx = Vec3::Zero(), my = Vec3::Zero();
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(x.size());
  my /= static_cast<double>(y.size());
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < x.size(); ++i) h += (x[i] - mx) * (y[i] - my).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) d(2, 2) = -1;
  Similarity t;
  t.rotation = svd.matrixV() * d * svd.matrixU().transpose();
  t.scale = scale;
  t.translation = my - scale * t.rotation * mx;
  return t;
}

}  // namespace

// ---------------------------------------------------------------- Similarity

Eigen::Vector3d Similarity::apply(const Eigen::Vector3d& p) const {
  return scale * (rotation * p) + translation;
}

Similarity Similarity::inverse() const {
  Similarity inv;
  inv.rotation = rotation.transpose();
  inv.scale = 1.0 / scale;
  inv.translation = -(inv.scale * (inv.rotation * translation));
  return inv;
}

Similarity Similarity::after(const Similarity& first) const {
  Similarity c;
  c.rotation = rotation * first.rotation;
  c.scale = scale * first.scale;
  c.translation = scale * (rotation * first.translation) + translation;
  return c;
}

bool AlignmentOptions::is_valid(std::string* why) const {
  std::string reason;
  if (chamfer_samples < kMinSamples || chamfer_samples > kMaxSamples) {
    reason = fmt::format("chamfer_samples must be between {} and {}, got {}", kMinSamples,
                         kMaxSamples, chamfer_samples);
  } else if (refine_iterations < 0 || refine_iterations > kMaxRefine) {
    reason = fmt::format("refine_iterations must be between 0 and {}, got {}", kMaxRefine,
                         refine_iterations);
  }
  if (reason.empty()) return true;
  if (why) *why = std::move(reason);
  return false;
}

std::string AlignmentResult::brief_report() const {
  const Eigen::AngleAxisd aa(b_to_a.rotation);
  const Vec3& t = b_to_a.translation;
  return fmt::format(
      "scale {:.6g}, rotation {:.4g} deg about ({:.4f}, {:.4f}, {:.4f}), translation ({:.6g}, "
      "{:.6g}, {:.6g}); chamfer {:.3g} (unrefined {:.3g}, {} ICP steps; runner-up {:.3g} of {} "
      "candidates); axis gap {:.3g}",
      b_to_a.scale, aa.angle() * 180.0 / std::numbers::pi, aa.axis().x(), aa.axis().y(),
      aa.axis().z(), t.x(), t.y(), t.z(), chamfer, unrefined_chamfer, refine_steps,
      runner_up_chamfer, candidates, axis_gap);
}

std::array<Eigen::Matrix3d, 24> axis_rotations() {
  std::array<Eigen::Matrix3d, 24> out;
  int k = 0;
  std::array<int, 3> perm = {0, 1, 2};
  do {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d p = Eigen::Matrix3d::Zero();
      for (int r = 0; r < 3; ++r) p(r, perm[r]) = (signs >> r) & 1 ? -1.0 : 1.0;
      if (p.determinant() > 0) out[k++] = p;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return out;
}

SurfaceFrame surface_frame(const mesh::TriangleMesh& m) {
  if (m.n_faces() == 0) throw InvalidInput("cannot align a surface without faces");
  for (const Vec3& p : m.positions())
    if (!p.allFinite()) throw InvalidInput("cannot align a surface with non-finite positions");
  const auto& p = m.positions();
  SurfaceFrame fr;
  Vec3 weighted = Vec3::Zero();
  for (const auto& t : m.triangles()) {
    const double a = 0.5 * (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).norm();
    fr.area += a;
    weighted += a / 3.0 * (p[t[0]] + p[t[1]] + p[t[2]]);
  }
  if (!(fr.area > 0) || !std::isfinite(fr.area))
    throw InvalidInput("cannot align a surface of zero area");
  fr.centroid = weighted / fr.area;
  // Exact second moment: over a triangle with corners q_i (about the
  // centroid), integral of q q^T dA = area / 12 * (sum q_i q_i^T + s s^T), s = sum q_i.
  Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
  for (const auto& t : m.triangles()) {
    const Vec3 q0 = p[t[0]] - fr.centroid, q1 = p[t[1]] - fr.centroid, q2 = p[t[2]] - fr.centroid;
    const double a = 0.5 * (q1 - q0).cross(q2 - q0).norm();
    const Vec3 s = q0 + q1 + q2;
    moment += a / 12.0 *
              (q0 * q0.transpose() + q1 * q1.transpose() + q2 * q2.transpose() + s * s.transpose());
  }
  const Eigen::Matrix3d covariance = moment / fr.area;
  fr.rms_radius = std::sqrt(covariance.trace());
  if (!(fr.rms_radius > 0)) throw InvalidInput("cannot align a surface of zero extent");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
  fr.axes = eig.eigenvectors();
  fr.variances = eig.eigenvalues();
  if (fr.axes.determinant() < 0) fr.axes.col(2) = -fr.axes.col(2);
  return fr;
}

AlignmentResult align_surfaces(const mesh::TriangleMesh& a, const mesh::TriangleMesh& b,
                               const AlignmentOptions& options, const PointHints& hints) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("invalid alignment options: " + why);
  const SurfaceFrame fa = surface_frame(a), fb = surface_frame(b);
  const SurfaceIndex index_a(a, options.chamfer_samples), index_b(b, options.chamfer_samples);

  AlignmentResult result;
  result.radius_a = fa.rms_radius;
  result.radius_b = fb.rms_radius;
  const Vec3& la = fa.variances;
  result.axis_gap = std::min(la[1] - la[0], la[2] - la[1]) / la[2];

  const double scale = fa.rms_radius / fb.rms_radius;
  const auto rotations = axis_rotations();
  result.candidates = static_cast<int>(rotations.size());
  std::vector<Similarity> maps;
  std::vector<double> chamfer;
  for (const Eigen::Matrix3d& p : rotations) {
    Similarity t;
    t.rotation = fa.axes * p * fb.axes.transpose();
    t.scale = scale;
    t.translation = fa.centroid - scale * (t.rotation * fb.centroid);
    maps.push_back(t);
    chamfer.push_back(evaluate(index_a, index_b, t, fa.rms_radius, false).chamfer);
  }
  int best = static_cast<int>(std::min_element(chamfer.begin(), chamfer.end()) - chamfer.begin());
  // Ties (an exactly symmetric surface): the candidate whose samples coincide best.
  const double lowest = chamfer[best];
  double best_samples = std::numeric_limits<double>::infinity();
  for (int k = 0; k < result.candidates; ++k) {
    if (chamfer[k] > lowest + kTieTolerance) continue;
    const double s = sample_chamfer(index_a, index_b, maps[k], fa.rms_radius);
    if (s < best_samples) {
      best_samples = s;
      best = k;
    }
  }
  // Corresponding points: Chamfer plus their RMS distance decides.
  auto hint_rms = [&](const Similarity& t) {
    double sum = 0;
    for (const auto& [pa, pb] : hints) sum += (t.apply(pb) - pa).squaredNorm();
    return std::sqrt(sum / static_cast<double>(hints.size())) / fa.rms_radius;
  };
  if (!hints.empty()) {
    double best_score = chamfer[best] + hint_rms(maps[best]);
    for (int k = 0; k < result.candidates; ++k)
      if (const double score = chamfer[k] + hint_rms(maps[k]); score < best_score - kTieTolerance) {
        best_score = score;
        best = k;
      }
  }
  result.runner_up_chamfer = std::numeric_limits<double>::infinity();
  for (int k = 0; k < result.candidates; ++k)
    if (k != best) result.runner_up_chamfer = std::min(result.runner_up_chamfer, chamfer[k]);

  Similarity current = maps[best];
  result.unrefined_chamfer = chamfer[best];
  Evaluation cur_eval = evaluate(index_a, index_b, current, fa.rms_radius, true);
  for (int it = 0; it < options.refine_iterations; ++it) {
    const Similarity next = fit_rigid(cur_eval.source, cur_eval.target, scale);
    Evaluation next_eval = evaluate(index_a, index_b, next, fa.rms_radius, true);
    if (!(next_eval.chamfer < cur_eval.chamfer)) break;
    const double gain = cur_eval.chamfer - next_eval.chamfer;
    current = next;
    cur_eval = std::move(next_eval);
    ++result.refine_steps;
    if (gain < kRefineMinGain * cur_eval.chamfer) break;
  }
  result.b_to_a = current;
  result.chamfer = cur_eval.chamfer;
  if (!hints.empty()) result.hint_rms = hint_rms(current);
  return result;
}

}  // namespace tailor::consistent
