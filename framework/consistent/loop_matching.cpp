// Loop matching between two aligned surfaces (see loop_matching.h).
#include "framework/consistent/loop_matching.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include "framework/consistent/assignment.h"
#include "framework/core/error.h"
#include "framework/mesh/polyline.h"

namespace tailor::consistent {
namespace {

using Vec3 = Eigen::Vector3d;
using Loop = std::vector<Vec3>;

// An area vector shorter than this times size^2 is too small to orient by.
constexpr double kTinyArea = 1e-3;
// Points of A's loop compared in the tangent fallback (evenly spaced by index).
constexpr std::size_t kTangentSamples = 256;

double loop_length(const Loop& loop) { return mesh::closed_polyline_length(loop); }

// `name` says which loop, e.g. "loop 3 of surface A".
void check_loop(const Loop& loop, const std::string& name) {
  if (loop.size() < 3)
    throw InvalidInput(fmt::format("{} has {} points, needs >= 3", name, loop.size()));
  for (const Vec3& p : loop)
    if (!p.allFinite()) throw InvalidInput(name + " has a non-finite point");
  if (!(loop_length(loop) > 0)) throw InvalidInput(name + " has zero length");
}

Vec3 centroid_of(const Loop& loop) { return mesh::closed_polyline_centroid(loop); }

Vec3 vector_area_of(const Loop& loop) { return mesh::closed_polyline_vector_area(loop); }

Vec3 tangent(const Loop& loop, std::size_t i) {
  const std::size_t n = loop.size();
  const Vec3 t = loop[(i + 1) % n] - loop[(i + n - 1) % n];
  const double len = t.norm();
  return len > 0 ? Vec3(t / len) : Vec3::Zero();
}

// Mean cosine between the tangents of a and of b at b's nearest point, over
// points of a evenly spaced by index.
double mean_tangent_agreement(const Loop& a, const Loop& b) {
  const std::size_t count = std::min(a.size(), kTangentSamples);
  double sum = 0;
  for (std::size_t s = 0; s < count; ++s) {
    const std::size_t i = s * a.size() / count;
    std::size_t nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < b.size(); ++j) {
      const double d = (b[j] - a[i]).squaredNorm();
      if (d < best) {
        best = d;
        nearest = j;
      }
    }
    sum += tangent(a, i).dot(tangent(b, nearest));
  }
  return sum / static_cast<double>(count);
}

}  // namespace

Eigen::Vector3d loop_centroid(const std::vector<Eigen::Vector3d>& loop) {
  check_loop(loop, "the loop");
  return centroid_of(loop);
}

Eigen::Vector3d loop_vector_area(const std::vector<Eigen::Vector3d>& loop) {
  check_loop(loop, "the loop");
  return vector_area_of(loop);
}

LoopMatch match_loops(const std::vector<std::vector<Eigen::Vector3d>>& loops_a,
                      const std::vector<std::vector<Eigen::Vector3d>>& loops_b,
                      double unit_length) {
  if (loops_a.size() != loops_b.size())
    throw InvalidInput(
        fmt::format("cannot match {} loops with {} loops", loops_a.size(), loops_b.size()));
  if (!(unit_length > 0) || !std::isfinite(unit_length))
    throw InvalidInput(fmt::format("unit length must be positive and finite, got {}", unit_length));
  for (std::size_t k = 0; k < loops_a.size(); ++k)
    check_loop(loops_a[k], fmt::format("loop {} of surface A", k));
  for (std::size_t k = 0; k < loops_b.size(); ++k)
    check_loop(loops_b[k], fmt::format("loop {} of surface B", k));

  const std::size_t n = loops_a.size();
  struct Summary {
    Vec3 centroid, area;
    double size;
  };
  auto summarize = [](const Loop& loop) {
    return Summary{centroid_of(loop), vector_area_of(loop),
                   loop_length(loop) / (2.0 * std::numbers::pi)};
  };
  std::vector<Summary> sa, sb;
  for (const Loop& l : loops_a) sa.push_back(summarize(l));
  for (const Loop& l : loops_b) sb.push_back(summarize(l));

  Eigen::MatrixXd cost(n, n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) cost(i, j) = (sa[i].centroid - sb[j].centroid).norm();

  LoopMatch match;
  match.b_of_a = optimal_assignment(cost);
  match.reversed.assign(n, false);
  match.centroid_distance.assign(n, 0.0);
  match.direction_agreement.assign(n, 0.0);
  match.used_tangents.assign(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const int j = match.b_of_a[i];
    const Summary& a = sa[i];
    const Summary& b = sb[j];
    const double na = a.area.norm(), nb = b.area.norm();
    double cosine;
    if (na >= kTinyArea * a.size * a.size && nb >= kTinyArea * b.size * b.size) {
      cosine = a.area.dot(b.area) / (na * nb);
    } else {
      cosine = mean_tangent_agreement(loops_a[i], loops_b[j]);
      match.used_tangents[i] = true;
    }
    match.reversed[i] = cosine < 0;
    match.direction_agreement[i] = std::min(1.0, std::abs(cosine));
    const double distance = cost(i, j);
    match.centroid_distance[i] = distance / unit_length;
    if (match.direction_agreement[i] < kMinDirectionAgreement) {
      match.warnings.push_back(fmt::format(
          "loops A{} and B{}: direction agreement {:.3f} < {} ({}): they go around different "
          "ways, orientation undecided",
          i, j, match.direction_agreement[i], kMinDirectionAgreement,
          match.used_tangents[i] ? "tangents" : "area vectors"));
    }
    const double size = std::max(a.size, b.size);
    if (distance > kMaxCentroidDistanceInSizes * size) {
      match.warnings.push_back(fmt::format(
          "loops A{} and B{}: centroids {:.4g} apart ({:.3g} radii), {:.3g} times the larger "
          "loop's size: probably not corresponding",
          i, j, distance, match.centroid_distance[i], distance / size));
    }
  }
  return match;
}

}  // namespace tailor::consistent
