// Deterministic generator of closed, smooth-looking genus-G test surfaces: a
// chain of G tori along the x axis, consecutive tori joined by a short tube
// (their connected sum), meshed with well-shaped triangles in linear time.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::generate {

struct GenusSurfaceOptions {
  /// Number of handles, 1..64.
  int genus = 3;
  /// About this many vertices, 1000..2'000'000; the result is within a few
  /// percent of it (grids have integer sizes). Every
  /// handle needs a minimum resolution of about 165 vertices (a 20 x 8 torus
  /// grid plus its tube), so tiny targets with a large genus give more
  /// vertices: ~4K for genus 24 and ~10.6K for genus 64.
  std::int64_t target_vertices = 10000;
  /// A second shape of the same family, for cross-surface maps between
  /// surfaces that are alike but not congruent: the chain is bent in the
  /// x-y plane by this total angle (degrees, 0..180) ...
  double bend_degrees = 0;
  /// ... and its cross-section scaled linearly along it, from 1 - taper at
  /// one end to 1 + taper at the other (0 <= taper <= 0.5).
  double taper = 0;
  /// Major radius of every torus in units of its tube (minor) radius,
  /// 1.5..6. The default 3 gives slender rings with wide holes; below 2
  /// the tori are fat with small holes (the loop around a hole is then
  /// shorter than the tube's meridian), like the chunky triple tori of the
  /// literature (results/map_table1.py uses 1.8 for the paper's 3-torus).
  double major_radius = 3.0;

  /// True when the options can be used; otherwise false, and *why (when not
  /// null) explains the bad value.
  bool is_valid(std::string* why) const;
};

struct GeneratedSurface {
  std::vector<Eigen::Vector3d> positions;
  /// Counter-clockwise seen from outside.
  std::vector<std::array<mesh::Index, 3>> triangles;
};

/// A closed, connected, manifold, outward-oriented triangle mesh of exactly
/// genus options.genus (Euler characteristic 2 - 2G), free of
/// self-intersections, with about options.target_vertices vertices and
/// well-shaped triangles (minimum angles mostly 40-45 degrees, none below
/// about 25). Linear time; the output depends only on the options.
///
/// Construction: torus i (major radius R = options.major_radius, minor
/// radius 1, axis z) is centred at x = (i - (G-1)/2) * (2 R + 3.5) and meshed
/// by a conformal (u, w) grid, so its cells are near-square everywhere; each
/// quad is split into two triangles with a checkerboard diagonal. Where
/// neighbouring tori face each other (their outer equators) a round hole of
/// radius ~0.7 is cut for the tube that joins them (not the torus's own
/// central hole, of radius R - 1): the square rings of grid vertices around
/// it are warped into circles (blending back to the grid further out), and
/// the innermost rings are lifted towards the neighbour to form a
/// quarter-circle fillet of radius 0.3. The two mirror-image hole loops are
/// joined by a tube of quad rings whose cross-section is a circle at
/// mid-tube. Near holes and in tubes each quad takes the diagonal with the
/// larger minimum angle.
///
/// Bend and taper are a smooth deformation of space applied last (the chain
/// is straight and untapered by default): the mesh keeps its connectivity.
///
/// \throw tailor::InvalidInput when the options are invalid (message from
/// is_valid).
GeneratedSurface generate_genus_surface(const GenusSurfaceOptions& options);

}  // namespace tailor::generate
