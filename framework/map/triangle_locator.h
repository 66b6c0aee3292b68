// Nearest-point queries on a set of triangles (CGAL AABB tree): the point of
// a triangle mesh closest to a query, with its face and barycentric
// coordinates. Used in 3-D (projecting onto a surface, converting a point of
// one triangulation of a surface into another's faces) and in 2-D (point
// location in a flattened patch: triangles in the plane z = 0, where the
// closest point of a query inside the patch is the query itself).
#pragma once

#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::map {

using mesh::Index;

/// A point on a triangle: face id and barycentric coordinates (sum 1).
struct SurfacePoint {
  Index face = mesh::kInvalid;
  Eigen::Vector3d bary = Eigen::Vector3d::Zero();
  bool valid() const { return face != mesh::kInvalid; }
};

struct LocatedPoint {
  SurfacePoint at;
  Eigen::Vector3d point;  // the closest point itself
  double distance = 0;    // from the query to `point`
};

/// Barycentric coordinates of p's projection onto the plane of (a, b, c),
/// clamped into the triangle (so they are >= 0 and sum to 1).
Eigen::Vector3d clamped_barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c);

class TriangleLocator {
 public:
  /// Indexes the triangles (kept by reference: `positions` and `triangles`
  /// must outlive the locator).
  TriangleLocator(const std::vector<Eigen::Vector3d>& positions,
                  const std::vector<std::array<Index, 3>>& triangles);
  /// 2-D: positions (x, y) as the plane z = 0 (copied).
  TriangleLocator(const std::vector<Eigen::Vector2d>& positions,
                  const std::vector<std::array<Index, 3>>& triangles);
  ~TriangleLocator();
  TriangleLocator(TriangleLocator&&) noexcept;
  TriangleLocator& operator=(TriangleLocator&&) noexcept;

  LocatedPoint closest(const Eigen::Vector3d& query) const;
  LocatedPoint closest(const Eigen::Vector2d& query) const {
    return closest(Eigen::Vector3d(query.x(), query.y(), 0));
  }
  /// The position of a surface point of these triangles.
  Eigen::Vector3d position(const SurfacePoint& p) const;

 private:
  struct Tree;
  const std::vector<Eigen::Vector3d>* positions_;
  const std::vector<std::array<Index, 3>>* triangles_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace tailor::map
