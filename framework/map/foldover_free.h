// The foldover-free energy of a map of a triangle mesh onto a surface
// (Garanzha et al. 2021, "Foldover-free maps in 50 lines of code"), minimized
// jointly over a set of vertex images: per triangle
//   area * ((1 - theta) |J|^2 + theta (det^2 + 1)) / chi(det, eps),
//   chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2,
// with J the linear map from the source triangle to its image chord and det
// its signed area ratio against the target's normals at the corners. It is
// finite for flipped triangles and smooth through det = 0, so descending it
// while eps goes to zero unfolds fold clusters that no move of one vertex
// alone removes. The images move in their tangent planes (two unknowns per
// vertex, L-BFGS with exact gradients by automatic differentiation) and are
// projected back onto the target afterwards.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "framework/map/surface_normals.h"
#include "framework/map/triangle_locator.h"

namespace tailor::map {

/// The area term's weight theta, as in the paper.
inline constexpr double kFoldoverAreaWeight = 1.0 / 128;

/// A triangle's signed area ratio det: image chord (x0, x1, x2), target
/// lengths times `scale`, against the unit normal `n`, over the source
/// triangle with edges e1, e2 from its first corner.
template <class T>
T foldover_det(const Eigen::Matrix<T, 3, 1>& x0, const Eigen::Matrix<T, 3, 1>& x1,
               const Eigen::Matrix<T, 3, 1>& x2, const Eigen::Vector3d& e1,
               const Eigen::Vector3d& e2, const Eigen::Vector3d& n, double scale) {
  const Eigen::Matrix<T, 3, 1> i1 = (x1 - x0) * T(scale), i2 = (x2 - x0) * T(scale);
  return T(0.5) * i1.cross(i2).dot(n.cast<T>()) / T(0.5 * e1.cross(e2).norm());
}

/// One triangle's term with image corners x0, x1, x2; `n` is the unit target
/// normal it is signed against, `scale` multiplies target lengths.
template <class T>
T foldover_energy(const Eigen::Matrix<T, 3, 1>& x0, const Eigen::Matrix<T, 3, 1>& x1,
                  const Eigen::Matrix<T, 3, 1>& x2, const Eigen::Vector3d& e1,
                  const Eigen::Vector3d& e2, const Eigen::Vector3d& n, double scale, double eps) {
  using std::sqrt;
  const double s11 = e1.dot(e1), s12 = e1.dot(e2), s22 = e2.dot(e2);
  const double area_s = 0.5 * e1.cross(e2).norm();
  const Eigen::Matrix<T, 3, 1> i1 = (x1 - x0) * T(scale), i2 = (x2 - x0) * T(scale);
  const T det = foldover_det<T>(x0, x1, x2, e1, e2, n, scale);
  const T frob = (i1.dot(i1) * T(s22) - T(2) * i1.dot(i2) * T(s12) + i2.dot(i2) * T(s11)) /
                 T(s11 * s22 - s12 * s12);
  const T chi = T(0.5) * (det + sqrt(T(eps * eps) + det * det));
  return T(area_s) *
         (T(1 - kFoldoverAreaWeight) * frob + T(kFoldoverAreaWeight) * (det * det + T(1))) / chi;
}

struct FoldoverProblem {
  const mesh::TriangleMesh* source = nullptr;
  std::vector<Eigen::Vector3d>* image = nullptr;              // per source vertex, on the target
  std::vector<Index>* image_face = nullptr;                   // ... its target face
  std::vector<Eigen::Vector3d>* image_normal = nullptr;       // ... the target's unit normal there
  const std::vector<std::vector<Index>>* faces_at = nullptr;  // per source vertex: its faces
  const TriangleLocator* target = nullptr;
  const SurfaceNormals* normals = nullptr;
  double scale = 1;
};

/// Minimizes the summed energy of the triangles around `active` over the
/// images of `active` (the others stay), at most `iterations` L-BFGS steps,
/// then projects the moved images onto the target. Triangles with an
/// unmapped corner are left out. Returns the energy before (at `eps`).
double minimize_foldover_energy(const FoldoverProblem& problem, const std::vector<Index>& active,
                                double eps, int iterations);

}  // namespace tailor::map
