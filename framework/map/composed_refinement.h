// Lowers the distortion of the *composed* map of a half-patch pair inside the
// set of bijections. Both hexagons are embedded in one planar domain (A by
// uv_a, B by uv_b); the map A -> B is uv_b^-1 o uv_a, a bijection of the
// half-patches as long as both are embeddings with the same boundary. This
// moves A's interior vertices in the domain, B's embedding fixed, to lower
// the symmetric Dirichlet energy of the map as the outputs carry it: each A
// vertex goes to the point of B at its domain position, and each A triangle
// to the chord triangle of its corners' images (the energy the map's metrics
// report), weighted by A's area and by the image's, so that both A -> B and
// its inverse B -> A (the same density) count. The minimizer is SLIM (Rabinovich et al. 2017: per
// triangle the closest rotation and weights, then a global sparse least-squares step, here with
// each vertex's image linearized along the domain through the B triangle it lies in) with the
// flip-preventing line search of Smith & Schaefer 2015: a step never reaches the first root of any
// A triangle's signed area in the domain, then backtracks until the energy falls. A's flattening
// therefore stays an embedding of the domain at every step, and the composed map a bijection,
// whatever the two shapes are.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::map {

struct ComposedOptions {
  int max_iterations = 30;
  /// Stop when an iteration lowers the energy by less than this fraction.
  double relative_tolerance = 1e-3;
  /// Weigh each triangle by the mean of its area and its image's (both
  /// directions count); false: by its area alone (A -> B only).
  bool symmetric = true;
  bool is_valid(std::string* why) const;
};

struct ComposedRefinement {
  int iterations = 0;
  /// Mean symmetric Dirichlet energy of A's triangles mapped onto B (B
  /// scaled by `scale`; 4 = isometric), each weighted by the mean of its
  /// area and its image's, before and after.
  double initial_energy = 0, final_energy = 0;
  double seconds = 0;
  std::string termination;  // "converged", "iteration limit", "no descent", "not run: ..."
  /// At the end: the summed area of A's chord images over B's half-patch's
  /// area (both scaled): 1 for a bijection up to the chord error, above 1
  /// where images fold over or wrap around a tube.
  double coverage = 0;
  nlohmann::json to_json() const;
};

/// The area-weighted mean symmetric Dirichlet energy of the composed map
/// (arguments as refine_composed); +infinity if a triangle of uv_a folds.
double composed_symmetric_dirichlet(const mesh::TriangleMesh& mesh_a,
                                    const std::vector<Eigen::Vector2d>& uv_a,
                                    const mesh::TriangleMesh& mesh_b,
                                    const std::vector<Eigen::Vector2d>& uv_b, double scale);

/// \param mesh_a, uv_a A's hexagon and its embedding in the domain (moved:
///        every vertex but the boundary's)
/// \param mesh_b, uv_b B's hexagon and its embedding (fixed)
/// \param scale B's lengths are multiplied by it (sqrt(area A / area B) of
///        the whole surfaces, as the map's metrics do)
/// \pre uv_a and uv_b are fold-free (every triangle counter-clockwise).
/// On return uv_a is fold-free and its energy not higher than at the start.
ComposedRefinement refine_composed(const mesh::TriangleMesh& mesh_a,
                                   std::vector<Eigen::Vector2d>& uv_a,
                                   const mesh::TriangleMesh& mesh_b,
                                   const std::vector<Eigen::Vector2d>& uv_b, double scale,
                                   const ComposedOptions& options = {});

/// Largest step t in [0, t_max] such that every triangle of uv + s d stays
/// counter-clockwise for all s in [0, t) (the first positive root of each
/// triangle's signed area as a quadratic in s; Smith & Schaefer 2015).
double max_fold_free_step(const std::vector<std::array<mesh::Index, 3>>& triangles,
                          const std::vector<Eigen::Vector2d>& uv,
                          const std::vector<Eigen::Vector2d>& direction, double t_max);

}  // namespace tailor::map
