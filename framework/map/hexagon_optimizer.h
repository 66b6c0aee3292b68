// Hexagon corners by Ceres (the `optimized` layout): the twelve corner
// coordinates shared by a half-patch of surface A and its partner on B (and,
// with curved sides, the sides' twelve control-point coordinates) are chosen
// to minimize the conformal distortion of both flattenings at once.
//
// A flattening is W * points (harmonic.h), so each triangle's Jacobian is a
// fixed linear function of them: J = [g0.x, g1.x; g0.y, g1.y] with two
// m-vectors g0, g1 per triangle (m = 6 corners, or 12 with the controls)
// precomputed from W and the triangle's shape. The energy per triangle is the MIPS energy
// sigma1/sigma2 + sigma2/sigma1 - 2 = ((a - d)^2 + (b + c)^2) / det J,
// area-weighted and normalized per surface; it is scale-invariant and
// infinite at a fold, so it is a barrier: an evaluation with a folded
// triangle fails and Ceres rejects the step. Corners 0 and 1 stay fixed (the
// energy is invariant under similarities). One evaluation is one pass over
// the triangles with exact derivatives.
#pragma once

#include <string>

#include "framework/map/harmonic.h"

namespace tailor::map {

struct CornerOptimizerOptions {
  int max_iterations = 50;
  double function_tolerance = 1e-5;
  /// Triangles per surface in the objective (every k-th beyond this; 0 = all).
  int max_triangles = 1000;
  /// Also optimize the sides' control points (quadratic Bezier sides), not
  /// only the corners with straight sides.
  bool curved_sides = true;
};

struct CornerOptimization {
  HexagonShape shape;  // straight sides: controls at the midpoints
  int iterations = 0;
  double initial_cost = 0;  // Ceres cost (half the sum of squared residuals)
  double final_cost = 0;
  double seconds = 0;
  std::string termination;  // Ceres' termination type and message
};

/// \pre both flattenings are fold-free at `start`.
CornerOptimization optimize_corners(const HexagonPatch& a, const HexagonBasis& basis_a,
                                    const HexagonPatch& b, const HexagonBasis& basis_b,
                                    const HexagonShape& start,
                                    const CornerOptimizerOptions& options);

}  // namespace tailor::map
