// Matching of loops (closed polylines given as point lists) between two
// aligned surfaces: which loop of B corresponds to which loop of A, and
// whether it runs the same way, with warnings where the geometric heuristic
// cannot decide.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace tailor::consistent {

/// A warning is given when a matched pair's direction_agreement is below this.
inline constexpr double kMinDirectionAgreement = 0.5;
/// A warning is given when a matched pair's centroids are further apart than
/// this many times the larger loop's size (length / 2 pi, the radius of a
/// circle of that length).
inline constexpr double kMaxCentroidDistanceInSizes = 2.0;

struct LoopMatch {
  /// For each loop of A, the matched loop of B.
  std::vector<int> b_of_a;
  /// B's loop must be traversed backwards to run the same way as A's.
  std::vector<bool> reversed;
  /// Distance between the centroids after alignment, in units of `unit_length`
  /// (A's RMS radius).
  std::vector<double> centroid_distance;
  /// |cos| between the loops' area vectors: near 0 = the loops go around
  /// different ways (e.g. meridian vs longitude), the heuristic cannot decide.
  /// When an area vector is tiny (a figure-eight or flat zig-zag loop) it is
  /// instead |mean cos| of the tangents at nearest points.
  std::vector<double> direction_agreement;
  /// For each loop of A: true when the orientation came from the tangent
  /// fallback rather than the area vectors.
  std::vector<bool> used_tangents;
  /// One line per doubtful pair, naming both loops.
  std::vector<std::string> warnings;
};

/// Length-weighted centroid of a closed polyline (segment midpoints weighted
/// by segment length). \throw InvalidInput for < 3 points or zero length.
Eigen::Vector3d loop_centroid(const std::vector<Eigen::Vector3d>& loop);

/// Vector area 0.5 * sum (p_i - c) x (p_{i+1} - c) about the centroid c: its
/// direction is the axis the loop winds around (right-hand rule), its norm the
/// area of a planar loop.
Eigen::Vector3d loop_vector_area(const std::vector<Eigen::Vector3d>& loop);

/// loops_b must already be mapped into A's frame (apply b_to_a). Cost of
/// matching = distance between the loops' centroids; optimal assignment (ties
/// towards the lowest index); orientation by the sign of the dot product of
/// the loops' vector areas, falling back to the mean tangent agreement at
/// nearest points when an area vector is tiny (|area| < 1e-3 size^2). Adds a
/// warning line for each matched pair whose direction_agreement <
/// kMinDirectionAgreement or whose centroid distance exceeds
/// kMaxCentroidDistanceInSizes times the loops' sizes.
/// \throw InvalidInput when the counts differ, a loop has < 3 points or zero
/// length, a point is not finite, or unit_length is not positive and finite.
LoopMatch match_loops(const std::vector<std::vector<Eigen::Vector3d>>& loops_a,
                      const std::vector<std::vector<Eigen::Vector3d>>& loops_b, double unit_length);

}  // namespace tailor::consistent
