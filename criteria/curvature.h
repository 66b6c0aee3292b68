// Per-vertex normals and principal curvatures of a triangle mesh, by
// least-squares fitting of a quadratic height field (in chord-stretched
// tangent coordinates) over each vertex's k-ring in its normal frame. Used by
// the minima-rule criterion.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::criteria {

struct CurvatureOptions {
  /// Size of the fitting neighbourhood in edge rings around the vertex,
  /// 1..4. Default 2 (about 18 points inside, enough for the 5-parameter
  /// fit even on boundaries; 1 ring is noisier).
  int rings = 2;

  /// True when the options can be used; otherwise false, and *why (when not
  /// null) explains the bad value.
  bool is_valid(std::string* why) const;
};

struct PrincipalCurvatures {
  /// Per vertex, k_min <= k_max, in 1/(mesh length unit). Positive where the
  /// surface is convex for its orientation (sphere: 1/R), negative where it
  /// is concave (inner side of a saddle, creases). 0 at degenerate vertices.
  std::vector<double> k_min, k_max;
  /// Vertices fitted without the linear (tilt) terms: fewer than 6 usable
  /// neighbours or an ill-conditioned full fit.
  mesh::Index n_reduced = 0;
  /// Vertices given 0: zero normal, fewer than 3 usable neighbours, a
  /// collinear neighbourhood or a non-finite fit.
  mesh::Index n_degenerate = 0;
};

/// Area-weighted vertex normals (sum of the adjacent faces' cross products,
/// normalized); the zero vector where that sum vanishes. Faces are
/// counter-clockwise seen from outside, so normals point outward. O(V + F).
std::vector<Eigen::Vector3d> vertex_normals(const mesh::TriangleMesh& mesh);

/// Principal curvatures of every vertex. With n the vertex normal and (t1,
/// t2) a tangent frame, each neighbour u of the options.rings-ring whose
/// normal is on the same side (n_u . n > 0) gives d = p_u - p_v, tangent
/// coordinates (x, y) = (d . t1, d . t2) and height h = d . n. Fitted by
/// least squares: h = a X^2 + b X Y + c Y^2 + e x + f y with (X, Y) = (x, y)
/// |d| / |(x, y)| (the tangent direction, stretched to the chord length; e =
/// f = 0 when fewer than 6 points). The stretch makes the fit exact on
/// spheres and circular normal sections (h = kappa |d|^2 / 2 there), which
/// removes the O(h^2) bias of a plain quadric fit (25x smaller errors on the
/// tests' surfaces). k_min, k_max are minus the eigenvalues of the shape
/// operator I^-1 II of the graph at the origin (minus: for outward n a
/// convex surface bends away from n). Boundary vertices use the neighbours
/// they have. Never NaN.
/// Cost O(V * ring size^2), parallel over vertices (TBB).
/// \pre a consistently oriented mesh. \throw InvalidInput for invalid options.
PrincipalCurvatures principal_curvatures(const mesh::TriangleMesh& mesh,
                                         const CurvatureOptions& options = {});

}  // namespace tailor::criteria
