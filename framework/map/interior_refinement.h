// Lower-distortion interiors for flattenings onto a fixed boundary. A
// harmonic flattening of a patch with a protrusion (a leg, a finger, a horn)
// squeezes the protrusion's area exponentially: on cow / horse a leg's
// triangles flattened to 1e-11 of their share, so A's leg and B's leg land on
// tiny, unrelated spots of the common hexagon and their composed map tears
// (flipped triangles, round trips of several percent). This moves the
// interior vertices of a fold-free flattening to lower its symmetric
// Dirichlet energy sum_t A_t (|J_t|^2 + |J_t^-1|^2) (the surface scaled to
// the flattening's area) by SLIM with the fold-free line search of Smith &
// Schaefer (composed_refinement.h: the composed map onto the plane): the
// energy is infinite at a fold and no step reaches one, so the result is an
// embedding whenever the start is.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::map {

/// How a half-patch's interior vertices are placed on its hexagon.
enum class FlatteningInterior {
  Harmonic,            // the harmonic map (paper §5.1)
  SymmetricDirichlet,  // the harmonic map, then refine_interior()
  /// symmetric-dirichlet for every half-patch when a harmonic one squeezes a
  /// triangle below kAutoSqueeze (area_squeeze()), else harmonic.
  Auto,
};
FlatteningInterior parse_flattening_interior(const std::string& name);  // \throw InvalidInput
std::string to_string(FlatteningInterior interior);
inline constexpr std::array<FlatteningInterior, 3> kAllFlatteningInteriors = {
    FlatteningInterior::Harmonic, FlatteningInterior::SymmetricDirichlet, FlatteningInterior::Auto};

/// Below this area_squeeze() a harmonic half-patch squeezes a protrusion:
/// auto refines the whole map's interiors, harmonic warns.
inline constexpr double kAutoSqueeze = 1e-5;

struct InteriorOptions {
  int max_iterations = 100;
  double function_tolerance = 1e-4;
};

struct InteriorRefinement {
  int iterations = 0;
  /// Area-weighted mean symmetric Dirichlet energy (4 = isometric up to scale).
  double initial_energy = 0, final_energy = 0;
  double seconds = 0;
  std::string termination;  // Ceres' termination type and message
  nlohmann::json to_json() const;
};

/// \param mesh the patch (a disk), \param uv its flattening, fold-free; the
///        boundary vertices stay where they are, the others move (updated).
/// \pre every triangle of `uv` is counter-clockwise.
InteriorRefinement refine_interior(const mesh::TriangleMesh& mesh, std::vector<Eigen::Vector2d>& uv,
                                   const InteriorOptions& options = {});

/// The smallest ratio, over the triangles, of a triangle's share of the
/// flattening's area to its share of the surface's area: 1 for a map that
/// keeps area proportions, exponentially small where a harmonic map squeezes
/// a protrusion (cow / horse legs: 5e-12 and 1e-7). 0 if a triangle folds.
double area_squeeze(const mesh::TriangleMesh& mesh, const std::vector<Eigen::Vector2d>& uv);

/// The area-weighted mean symmetric Dirichlet energy of a flattening (the
/// surface scaled to the flattening's area); +infinity if a triangle folds.
double flattening_symmetric_dirichlet(const mesh::TriangleMesh& mesh,
                                      const std::vector<Eigen::Vector2d>& uv);

}  // namespace tailor::map
