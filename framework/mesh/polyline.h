// Measures of closed polylines (loops given as point lists, the first point
// not repeated): length, length-weighted centroid and vector area. Shared by
// the cut system's guided loops and the matching of loops across surfaces.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tailor::mesh {

inline double closed_polyline_length(const std::vector<Eigen::Vector3d>& loop) {
  double length = 0;
  for (std::size_t i = 0; i < loop.size(); ++i)
    length += (loop[(i + 1) % loop.size()] - loop[i]).norm();
  return length;
}

/// Segment midpoints weighted by segment length; the origin for a loop of zero length.
inline Eigen::Vector3d closed_polyline_centroid(const std::vector<Eigen::Vector3d>& loop) {
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  double length = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Eigen::Vector3d& p = loop[i];
    const Eigen::Vector3d& q = loop[(i + 1) % loop.size()];
    const double l = (q - p).norm();
    weighted += l * 0.5 * (p + q);
    length += l;
  }
  return length > 0 ? Eigen::Vector3d(weighted / length) : Eigen::Vector3d::Zero();
}

/// 0.5 * sum (p_i - c) x (p_{i+1} - c): the axis the loop winds around (right-hand
/// rule), its norm the area of a planar loop. Independent of c for a closed
/// loop; taken about the centroid for accuracy.
inline Eigen::Vector3d closed_polyline_vector_area(const std::vector<Eigen::Vector3d>& loop) {
  const Eigen::Vector3d c = closed_polyline_centroid(loop);
  Eigen::Vector3d area = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < loop.size(); ++i)
    area += (loop[i] - c).cross(loop[(i + 1) % loop.size()] - c);
  return 0.5 * area;
}

}  // namespace tailor::mesh
