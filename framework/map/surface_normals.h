// The normal of a triangle mesh at a point of its surface, for the flip test
// of maps onto it. A face's own normal is ambiguous near its edges: on a sharp
// crease (CAD meshes) an image vertex lands in either face, and an image
// triangle that lies along a crease's other side, or across a thin rim, is
// nearly orthogonal to its corners' faces, so the sign of its normal against
// theirs is noise. The normal here is the face's normal plus the face's
// corners' angle-weighted vertex normals interpolated at the point (both
// unit, then normalized): on a flat region it is the face normal; near a
// crease it turns toward the faces across it.
//
// Measured (`tailor map`, flipped A->B / B->A): anchor / anchor_dense
// 29 / 3 with face normals -> 4 / 1; genus3 / 3torus 79 / 8 -> 87 / 8. Of
// anchor's 29, 27 faced the same way as their source triangle and as the
// target at their centroid. Interpolated vertex normals alone (Phong) gave
// anchor 3 / 0 but turn the normal inside the large faces of a coarse
// polygonal target (CGAL's 19-vertex 3torus) past 90 degrees: 2418 flagged;
// face, edge or vertex normals chosen by where the point lies gave 17 / 0
// (the images lie near edges, not on them).
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::map {

class SurfaceNormals {
 public:
  /// Keeps `positions` and `triangles` by reference (they must outlive it).
  SurfaceNormals(const std::vector<Eigen::Vector3d>& positions,
                 const std::vector<std::array<mesh::Index, 3>>& triangles);
  /// The unit normal at `point` of `face` (the point's barycentric
  /// coordinates there, clamped); zero for a face < 0.
  Eigen::Vector3d at(mesh::Index face, const Eigen::Vector3d& point) const;

 private:
  const std::vector<Eigen::Vector3d>* positions_;
  const std::vector<std::array<mesh::Index, 3>>* triangles_;
  std::vector<Eigen::Vector3d> face_normal_;    // unit
  std::vector<Eigen::Vector3d> vertex_normal_;  // unit, angle-weighted
};

/// A triangle of images with (almost) no area: its normal has no direction.
bool image_degenerate(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// A triangle of images (a, b, c) is flipped when it is degenerate or faces
/// against `normal_sum`, the target's normals at its corners summed.
bool image_flipped(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   const Eigen::Vector3d& normal_sum);

}  // namespace tailor::map
