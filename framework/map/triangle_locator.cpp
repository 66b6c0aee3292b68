// CGAL AABB tree over the triangles, closest-point queries with the face.
#include "framework/map/triangle_locator.h"

#include <algorithm>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <Eigen/Geometry>

namespace tailor::map {

namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point to_cgal(const Eigen::Vector3d& p) { return Point(p.x(), p.y(), p.z()); }
}  // namespace

struct TriangleLocator::Tree {
  std::vector<Eigen::Vector3d> lifted;  // the 2-D case's positions at z = 0
  std::vector<Triangle> triangles;
  map::Tree tree;
};

Eigen::Vector3d clamped_barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, d = p - a;
  const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2);
  const double det = d11 * d22 - d12 * d12;
  if (!(det > 0)) {  // degenerate triangle: the nearest vertex
    const double da = (p - a).squaredNorm(), db = (p - b).squaredNorm(), dc = (p - c).squaredNorm();
    if (da <= db && da <= dc) return {1, 0, 0};
    return db <= dc ? Eigen::Vector3d(0, 1, 0) : Eigen::Vector3d(0, 0, 1);
  }
  const double r1 = d.dot(e1), r2 = d.dot(e2);
  Eigen::Vector3d w(0, (d22 * r1 - d12 * r2) / det, (d11 * r2 - d12 * r1) / det);
  w[0] = 1 - w[1] - w[2];
  for (int i = 0; i < 3; ++i) w[i] = std::max(0.0, w[i]);
  return w / w.sum();
}

TriangleLocator::TriangleLocator(const std::vector<Eigen::Vector3d>& positions,
                                 const std::vector<std::array<Index, 3>>& triangles)
    : positions_(&positions), triangles_(&triangles), tree_(std::make_unique<Tree>()) {
  tree_->triangles.reserve(triangles.size());
  for (const auto& t : triangles)
    tree_->triangles.emplace_back(to_cgal(positions[t[0]]), to_cgal(positions[t[1]]),
                                  to_cgal(positions[t[2]]));
  tree_->tree.insert(tree_->triangles.begin(), tree_->triangles.end());
  tree_->tree.build();
  tree_->tree.accelerate_distance_queries();
}

TriangleLocator::TriangleLocator(const std::vector<Eigen::Vector2d>& positions,
                                 const std::vector<std::array<Index, 3>>& triangles)
    : triangles_(&triangles), tree_(std::make_unique<Tree>()) {
  tree_->lifted.reserve(positions.size());
  for (const auto& p : positions) tree_->lifted.emplace_back(p.x(), p.y(), 0);
  positions_ = &tree_->lifted;
  tree_->triangles.reserve(triangles.size());
  for (const auto& t : triangles)
    tree_->triangles.emplace_back(to_cgal(tree_->lifted[t[0]]), to_cgal(tree_->lifted[t[1]]),
                                  to_cgal(tree_->lifted[t[2]]));
  tree_->tree.insert(tree_->triangles.begin(), tree_->triangles.end());
  tree_->tree.build();
  tree_->tree.accelerate_distance_queries();
}

TriangleLocator::~TriangleLocator() = default;
TriangleLocator::TriangleLocator(TriangleLocator&&) noexcept = default;
TriangleLocator& TriangleLocator::operator=(TriangleLocator&&) noexcept = default;

LocatedPoint TriangleLocator::closest(const Eigen::Vector3d& query) const {
  const auto [point, id] = tree_->tree.closest_point_and_primitive(to_cgal(query));
  const Index f = static_cast<Index>(id - tree_->triangles.cbegin());
  const auto& t = (*triangles_)[f];
  const Eigen::Vector3d p(point.x(), point.y(), point.z());
  LocatedPoint out;
  out.at.face = f;
  out.at.bary =
      clamped_barycentric(p, (*positions_)[t[0]], (*positions_)[t[1]], (*positions_)[t[2]]);
  out.point = position(out.at);
  out.distance = (query - out.point).norm();
  return out;
}

Eigen::Vector3d TriangleLocator::position(const SurfacePoint& p) const {
  const auto& t = (*triangles_)[p.face];
  return p.bary[0] * (*positions_)[t[0]] + p.bary[1] * (*positions_)[t[1]] +
         p.bary[2] * (*positions_)[t[2]];
}

}  // namespace tailor::map
