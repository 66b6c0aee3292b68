// The three seams that slice a pants into two hexagons (paper §5.1): seam s
// joins boundary slot s to slot s + 1 (mod 3), the three are vertex-disjoint
// and touch the boundaries only at their ends. They keep to the pants'
// middle: seam 0 along the middle streamline of the flow from boundary 0 to
// boundary 1 (stream_function), seams 1 and 2 where the function across
// seam 0 is 1/2 (across_seam_harmonic), so that a mirror-symmetric pants is
// cut into its mirror halves. On surface A the ends are free (where those
// middles meet the boundaries); on surface B they are prescribed, the images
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
/// length; with a `guide`, every step also pays its factor (arc_guide.h);
/// with a `vertex_factor`, the mean of its two ends' factors. Empty when
/// there is none.
std::vector<Index> shortest_interior_path(const mesh::TriangleMesh& mesh,
                                          const std::vector<Index>& sources,
                                          const std::vector<char>& is_target,
                                          const std::vector<char>& blocked,
                                          double near_boundary_cost = 1.0,
                                          const pd::GuideDistance* guide = nullptr,
                                          const std::vector<double>* vertex_factor = nullptr);

/// The cost of a seam's step v -> u as shortest_interior_path() charges it:
/// its length times `near_boundary_cost` onto an inner vertex next to the
/// boundary, the guide's factor and the mean of the two ends' vertex factors.
struct SeamStepCost {
  SeamStepCost(const mesh::TriangleMesh& mesh, double near_boundary_cost,
               const pd::GuideDistance* guide, const std::vector<double>* vertex_factor);
  double operator()(Index v, Index u) const;

 private:
  const mesh::TriangleMesh& mesh_;
  double near_boundary_cost_;
  const pd::GuideDistance* guide_;
  const std::vector<double>* vertex_factor_;
  std::vector<char> near_boundary_;
};

/// The harmonic function of the mesh cut open along `seam` (a path of inner
/// vertices between two boundary vertices): 0 on the seam's left bank, 1 on
/// its right, natural boundary conditions on the boundaries (cotangent
/// weights, clamped positive). Per vertex of the uncut mesh; the seam's own
/// vertices get 0. Its level set 1/2 is the pants' middle as seen across the
/// seam: on a pants with a mirror symmetry that keeps the seam, the mirror
/// plane. \throw AlgorithmError when the system cannot be solved.
std::vector<double> across_seam_harmonic(const mesh::TriangleMesh& mesh,
                                         const std::vector<Index>& seam);

/// Per corner (3 f + c): 1 where the corner's vertex lies on `seam` and its
/// face on the seam's right bank, else 0 (harmonic_extension's offsets for a
/// function that jumps by 1 across the seam). \throw AlgorithmError when the
/// seam is not a path of interior edges.
std::vector<double> right_bank_offsets(const mesh::TriangleMesh& mesh,
                                       const std::vector<Index>& seam);

/// The stream function of the pants' flow from one boundary to another (the
/// harmonic function 0 on the first, 1 on the second, no flux through the
/// `third` boundary): harmonic with a jump of 1 across `cut` (any path
/// between the first two), 0 on `third`, natural boundary conditions on the
/// first two. Its level sets (mod 1) are the flow's streamlines; level 1/2
/// is the middle one, which on a mirror-symmetric pants lies on the mirror
/// plane where the shortest path need not. \throw AlgorithmError when the
/// system cannot be solved.
std::vector<double> stream_function(const mesh::TriangleMesh& mesh, const std::vector<Index>& cut,
                                    const std::vector<Index>& third);

/// Where surface A's free seams (their ends) are chosen.
enum class SeamMetric {
  /// On the surface, along the pants' middle (the streamline and the
  /// across-seam level set above).
  Surface,
  /// On the surface, plain shortest paths: seam 0 between boundaries 0 and
  /// 1, the others from the points opposite (half a boundary away from) the
  /// ends already there; B's seams plain shortest paths between their ends
  /// too (the rule before the middle seams).
  Shortest,
  /// The paper's (§5.1): plain shortest paths in a harmonic flattening of
  /// the pants onto the unit disk, its longest boundary on the circle by arc
  /// length (the other two free, natural boundary conditions).
  Disk,
};
inline constexpr std::array<SeamMetric, 3> kAllSeamMetrics = {
    SeamMetric::Surface, SeamMetric::Shortest, SeamMetric::Disk};
/// "surface" | "shortest" | "disk"; \throw InvalidInput
SeamMetric parse_seam_metric(const std::string& name);
std::string to_string(SeamMetric metric);

/// The pants' harmonic flattening onto the unit disk (SeamMetric::Disk):
/// per local vertex its position. \throw AlgorithmError when the cotangent
/// system cannot be solved.
std::vector<Eigen::Vector2d> disk_flattening(const PantsPatch& pants);

/// Seams of a pants chosen freely; with SeamMetric::Disk as plain shortest
/// paths in the disk flattening's metric. \throw AlgorithmError when none
/// exist (the pants is too thin for three disjoint paths at this resolution).
Seams free_seams(const PantsPatch& pants, SeamMetric metric = SeamMetric::Surface);

struct SeamTwist;  // seam_twist.h

/// How seams_between() met prescribed twists: per seam the twists wanted (the
/// other surface's seam's), the ones its seam has, and whether that seam is
/// the shortest of the wanted winding (false: no such seam is disjoint from
/// the others, or the pants' flows could not be solved; it is then the
/// shortest seam between its ends).
struct SeamWinding {
  std::array<double, 3> wanted_own{}, wanted_previous{}, own{}, previous{};
  std::array<bool, 3> matched{false, false, false};
  bool used = false;  // twists were prescribed
};

/// Seams between given ends: ends[s] = {vertex on slot s, vertex on slot s+1}.
/// With `guides` (one per seam, empty ones ignored), seam s follows guide s:
/// the other surface's seam carried into this one's frame, so that the two
/// surfaces' seams run alike, not merely between corresponding ends. With
/// `twists` (seam_twist.h; the other surface's seams'), the seams' twists are
/// reported in `winding`, and with `match_winding` seam s is the shortest
/// that winds around the pants' boundaries as the other surface's seam s does. With
/// `keep_to_middle` false, plain shortest paths (SeamMetric::Shortest). \throw AlgorithmError when
/// none exist.
Seams seams_between(const PantsPatch& pants, const std::array<std::array<Index, 2>, 3>& ends,
                    const std::array<pd::ArcGuide, 3>* guides = nullptr, bool keep_to_middle = true,
                    const std::array<SeamTwist, 3>* twists = nullptr,
                    SeamWinding* winding = nullptr, bool match_winding = true);

}  // namespace tailor::map
