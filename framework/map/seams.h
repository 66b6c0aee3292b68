// The three seams that slice a pants into two hexagons (paper §5.1): seam s
// joins boundary slot s to slot s + 1 (mod 3), the three are vertex-disjoint
// and touch the boundaries only at their ends. On surface A they are
// shortest paths between the boundaries (each avoiding the earlier ones);
// on surface B they are shortest paths between prescribed ends, the images
// of A's ends under the curve maps, so the hexagons of A and B correspond.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/map/pants_patch.h"
#include "framework/pd/arc_guide.h"

namespace tailor::map {

/// Seam s as local vertices from its end on slot s to its end on slot s + 1.
using Seams = std::array<std::vector<Index>, 3>;

/// Shortest path (edge lengths) from any source to any target whose inner
/// vertices are interior vertices of the mesh and not blocked; steps onto an
/// inner vertex next to the boundary cost `near_boundary_cost` times their
/// length; with a `guide`, every step also pays its factor (arc_guide.h).
/// Empty when there is none.
std::vector<Index> shortest_interior_path(const mesh::TriangleMesh& mesh,
                                          const std::vector<Index>& sources,
                                          const std::vector<char>& is_target,
                                          const std::vector<char>& blocked,
                                          double near_boundary_cost = 1.0,
                                          const pd::GuideDistance* guide = nullptr);

/// The metric surface A's free seams are shortest in.
enum class SeamMetric {
  /// The surface's own edge lengths.
  Surface,
  /// The paper's (§5.1): a harmonic flattening of the pants onto the unit
  /// disk, its longest boundary on the circle by arc length (the other two
  /// free, natural boundary conditions), and shortest paths there.
  Disk,
};
SeamMetric parse_seam_metric(const std::string& name);  // "surface" | "disk"; \throw InvalidInput
std::string to_string(SeamMetric metric);

/// The pants' harmonic flattening onto the unit disk (SeamMetric::Disk):
/// per local vertex its position. \throw AlgorithmError when the cotangent
/// system cannot be solved.
std::vector<Eigen::Vector2d> disk_flattening(const PantsPatch& pants);

/// Seams of a pants chosen freely; with SeamMetric::Disk by the same
/// procedure in the disk flattening's metric. \throw AlgorithmError when none
/// exist (the pants is too thin for three disjoint paths at this resolution).
Seams free_seams(const PantsPatch& pants, SeamMetric metric = SeamMetric::Surface);

/// Seams between given ends: ends[s] = {vertex on slot s, vertex on slot s+1}.
/// With `guides` (one per seam, empty ones ignored), seam s follows guide s:
/// the other surface's seam carried into this one's frame, so that the two
/// surfaces' seams run alike, not merely between corresponding ends.
/// \throw AlgorithmError when none exist.
Seams seams_between(const PantsPatch& pants, const std::array<std::array<Index, 2>, 3>& ends,
                    const std::array<pd::ArcGuide, 3>* guides = nullptr);

}  // namespace tailor::map
