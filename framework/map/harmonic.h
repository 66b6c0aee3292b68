// Harmonic flattening of a hexagonal disk onto a planar hexagon (paper
// §5.1). The boundary goes onto the hexagon's sides by arc length, corners
// onto corners, and the interior solves the discrete Laplace equation. Both
// are linear in the six corners, so a flattening is W * corners for a fixed
// n x 6 basis W: one sparse factorization per patch serves every layout, and
// the corner optimizer (hexagon_optimizer.h) works on W alone.
//
// Weights: cotangent (the discrete harmonic map) where it gives a fold-free
// flattening; otherwise mean value weights, which are positive, so by
// Floater's theorem the map onto a convex polygon is an embedding.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/map/hexagon.h"

namespace tailor::map {

enum class HarmonicWeights { Cotangent, MeanValue };
std::string to_string(HarmonicWeights w);

struct HexagonBasis {
  Eigen::MatrixXd W;  // n_vertices x 6: position of v = sum_k W(v, k) * corner_k
  HarmonicWeights weights = HarmonicWeights::Cotangent;
};

/// \throw AlgorithmError when the linear system cannot be solved.
HexagonBasis harmonic_basis(const HexagonPatch& hex, HarmonicWeights weights);

std::vector<Eigen::Vector2d> flatten(const HexagonBasis& basis, const Corners& corners);

/// Triangles with non-positive signed area in the flattening.
int count_flips(const mesh::TriangleMesh& mesh, const std::vector<Eigen::Vector2d>& uv);

/// The paper's angle distortion eps = 1/(3 N_f) sum_f sum_i ((a_i - a'_i) / a_i)^2
/// of the flattening (a: the surface's angles, a': the flattened ones).
double angle_distortion(const mesh::TriangleMesh& mesh, const std::vector<Eigen::Vector2d>& uv);

}  // namespace tailor::map
