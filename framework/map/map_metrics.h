// Quality of a map between two triangle meshes given by the images of the
// source's vertices on the target (paper §5.1 eps is per flattening, in
// harmonic.h; these are the measures of the final surface-to-surface map):
// flipped and degenerate triangles, symmetric Dirichlet energy, conformal
// distortion, area coverage, unmapped vertices.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "framework/map/triangle_locator.h"

namespace tailor::map {

struct MapMetrics {
  /// Image triangles facing against the target's surface (its normals at
  /// their corners, see surface_normals.h), degenerate ones included.
  int flipped = 0;
  int degenerate = 0;  // image triangles of zero area (counted in flipped too)
  int unmapped = 0;    // source vertices without an image
  /// Area-weighted mean symmetric Dirichlet energy |J|^2 + |J^-1|^2 over the
  /// unflipped triangles, with the target scaled to the source's area (4 =
  /// isometric).
  double symmetric_dirichlet = 0;
  double conformal_max = 0;  // sigma1 / sigma2, 1 = conformal
  double conformal_p95 = 0;
  double conformal_mean = 0;  // area-weighted
  /// Summed area of the image triangles over the target's area (1 for a
  /// bijection, up to the chord error on curved parts).
  double coverage = 0;
  nlohmann::json to_json() const;
};

/// \param image per source vertex its position on the target (NaN = unmapped)
/// \param image_face per source vertex the target face it lies on
MapMetrics map_metrics(const std::vector<Eigen::Vector3d>& source_positions,
                       const std::vector<std::array<Index, 3>>& source_triangles,
                       const std::vector<Eigen::Vector3d>& image,
                       const std::vector<Index>& image_face,
                       const std::vector<Eigen::Vector3d>& target_positions,
                       const std::vector<std::array<Index, 3>>& target_triangles);

/// Per source triangle its conformal distortion sigma1 / sigma2 (1 =
/// conformal) under the map, +infinity where its image is flipped or
/// degenerate, NaN where a corner is unmapped (arguments as map_metrics).
std::vector<double> face_distortion(const std::vector<Eigen::Vector3d>& source_positions,
                                    const std::vector<std::array<Index, 3>>& source_triangles,
                                    const std::vector<Eigen::Vector3d>& image,
                                    const std::vector<Index>& image_face,
                                    const std::vector<Eigen::Vector3d>& target_positions,
                                    const std::vector<std::array<Index, 3>>& target_triangles);

/// Summed area of the triangles.
double surface_area(const std::vector<Eigen::Vector3d>& positions,
                    const std::vector<std::array<Index, 3>>& triangles);

}  // namespace tailor::map
