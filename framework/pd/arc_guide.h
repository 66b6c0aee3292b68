// A guide for the connecting path of a homotopic-cycle trace (paper §2.3):
// the path another surface's decomposition took there, carried into this
// surface's frame. The class of the cycle Algorithm 1 traces for w_i o w_j
// is fixed by the path that connects w_i to w_j (the cycle bounds a
// neighbourhood of w_i, the path and w_j); the shortest path on each surface
// alone can take different routes around the other boundaries when two are
// about as long, and the surfaces' corresponding cycles then lie in
// different places (a map between them is then strongly distorted). Edges
// on the guide cost their weight, edges further away up to 1 + 4 strength times it, so
// the path follows the guide's route where one exists and still finds a
// path where the guide is off the surface. The same kind of guide made of
// the other surface's cycle steers the cycle's own search
// (trace_homotopic_cycle's cycle_guide), S-moves and the loop transfer.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

namespace tailor::pd {

struct ArcGuide {
  std::vector<Eigen::Vector3d> points;  // the polyline, from w_i's side to w_j's
  /// Distance within which an edge costs its plain weight scaled by at most
  /// 1 + strength (d / width)^2: about the alignment's error plus a few edges.
  double width = 0;
  /// How much dearer edges away from the guide get: 1 for plain lengths
  /// (factors up to 5); for a criterion whose weights per unit length vary
  /// by a factor of k (the minima rule's fields: about 20), k, so that a
  /// cheap crease off the guide does not outweigh it.
  double strength = 1;
  bool empty() const { return points.empty() || !(width > 0); }
};

/// Distance from points to a guide polyline, capped at 2 * width (a grid of
/// the polyline's samples, cell 2 * width: a query looks at 27 cells).
class GuideDistance {
 public:
  explicit GuideDistance(const ArcGuide& guide);
  /// min(distance to the polyline, 2 * width), within width / 4.
  double operator()(const Eigen::Vector3d& p) const;
  /// The edge-weight factor of a point: 1 + strength (d / width)^2, at most
  /// 1 + 4 strength.
  double factor(const Eigen::Vector3d& p) const;

 private:
  std::int64_t key(const Eigen::Vector3i& c) const;
  Eigen::Vector3i cell(const Eigen::Vector3d& p) const;
  double width_ = 1, cell_ = 2, strength_ = 1;
  std::vector<Eigen::Vector3d> samples_;
  std::unordered_map<std::int64_t, std::vector<int>> grid_;
};

/// A guide's factors at a mesh's vertices, each computed when first asked
/// for (a search that stops early reaches few vertices). An edge's factor is
/// the mean of its two ends'.
class VertexGuideFactors {
 public:
  /// Keeps `positions` by reference (it must outlive this).
  VertexGuideFactors(const ArcGuide& guide, const std::vector<Eigen::Vector3d>& positions)
      : near_(guide), positions_(&positions), factor_(positions.size(), 0.0) {}
  double at(std::size_t v) {
    if (factor_[v] == 0.0) factor_[v] = near_.factor((*positions_)[v]);  // factors are >= 1
    return factor_[v];
  }
  double edge(std::size_t a, std::size_t b) { return 0.5 * (at(a) + at(b)); }

 private:
  GuideDistance near_;
  const std::vector<Eigen::Vector3d>* positions_;
  std::vector<double> factor_;  // 0 = not computed yet
};

}  // namespace tailor::pd
