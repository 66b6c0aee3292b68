// Harmonic flattening of a hexagonal disk onto a planar hexagon (paper
// §5.1). The boundary goes onto the hexagon's sides by arc length, corners
// onto corners, and the interior solves the discrete Laplace equation. Both
// are linear in the six corners and the sides' six control points (straight
// sides: the midpoints), so a flattening is W * points for a fixed n x 12
// basis W: one sparse factorization per patch serves every layout, and the
// corner optimizer (hexagon_optimizer.h) works on W alone.
//
// Weights: cotangent (the discrete harmonic map) where it gives a fold-free
// flattening; otherwise mean value weights, which are positive, so by
// Floater's theorem the map onto a convex polygon is an embedding.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/map/hexagon.h"

namespace tailor::map {

enum class HarmonicWeights { Cotangent, MeanValue };
std::string to_string(HarmonicWeights w);

struct HexagonBasis {
  /// n_vertices x 12: position of v = sum_k W(v, k) * corner_k + W(v, 6 + k) * control_k.
  Eigen::MatrixXd W;
  HarmonicWeights weights = HarmonicWeights::Cotangent;
};

/// The harmonic extension of `values` (n x k, rows of the `fixed` vertices
/// used): every other vertex's row is the weighted mean of its neighbours'
/// (so a free boundary vertex gets natural boundary conditions). Cotangent
/// weights below `min_cotangent` are raised to it (default: none; a small
/// positive value keeps the system definite on obtuse meshes). With a
/// `corner_offset` (per corner 3 f + c), face f sees its corner c's vertex
/// at x + offset in every column: a function with a jump (a period) across
/// a cut, solved on the uncut mesh. The fixed rows are returned as given.
/// \throw AlgorithmError when the linear system cannot be solved.
Eigen::MatrixXd harmonic_extension(const mesh::TriangleMesh& mesh, const std::vector<char>& fixed,
                                   const Eigen::MatrixXd& values, HarmonicWeights weights,
                                   double min_cotangent = -std::numeric_limits<double>::infinity(),
                                   const std::vector<double>* corner_offset = nullptr);

/// \throw AlgorithmError when the linear system cannot be solved.
HexagonBasis harmonic_basis(const HexagonPatch& hex, HarmonicWeights weights);

std::vector<Eigen::Vector2d> flatten(const HexagonBasis& basis, const HexagonShape& shape);
/// Straight sides (controls at the midpoints).
std::vector<Eigen::Vector2d> flatten(const HexagonBasis& basis, const Corners& corners);
/// The basis for straight sides only: n x 6, over the corners.
Eigen::MatrixXd straight_basis(const HexagonBasis& basis);

/// Triangles with non-positive signed area in the flattening.
int count_flips(const mesh::TriangleMesh& mesh, const std::vector<Eigen::Vector2d>& uv);

/// The paper's angle distortion eps = 1/(3 N_f) sum_f sum_i ((a_i - a'_i) / a_i)^2
/// of the flattening (a: the surface's angles, a': the flattened ones).
double angle_distortion(const mesh::TriangleMesh& mesh, const std::vector<Eigen::Vector2d>& uv);
/// Per triangle its term of eps: the mean over its corners of ((a - a') / a)^2.
std::vector<double> triangle_angle_distortion(const mesh::TriangleMesh& mesh,
                                              const std::vector<Eigen::Vector2d>& uv);

}  // namespace tailor::map
