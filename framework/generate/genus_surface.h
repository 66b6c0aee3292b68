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
  /// About this many vertices, 1000..2'000'000. The result is within a few
  /// percent of it, except that every handle needs a minimum resolution of
  /// about 140 vertices (a 16 x 8 torus grid plus its tube), so tiny targets
  /// with a large genus give more vertices (e.g. ~3.4K for genus 24).
  std::int64_t target_vertices = 10000;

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
/// genus options.genus (Euler characteristic 2 - 2G) with about
/// options.target_vertices vertices and near-isotropic triangles (minimum
/// angles mostly near 45 degrees). The output depends only on the options.
///
/// Construction: torus i (major radius 3, minor radius 1, axis z) is centred
/// at x = (i - (G-1)/2) * 9.25 and meshed by a conformal (u, w) grid, so its
/// cells are near-square everywhere; each quad is split into two triangles
/// with a checkerboard diagonal. Consecutive tori lose a 2k x 2k block of
/// cells where their outer equators face each other, and the two square hole
/// loops (mirror images) are joined by rings of quads whose cross-section
/// blends from the square loop to a circle at mid-tube and back.
///
/// \throw tailor::InvalidInput when the options are invalid (message from
/// is_valid).
GeneratedSurface generate_genus_surface(const GenusSurfaceOptions& options);

}  // namespace tailor::generate
