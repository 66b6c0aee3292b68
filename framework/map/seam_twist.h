// How a seam winds around a pants' boundaries, and shortest seams that wind
// as prescribed (issue 27, item 4: B's seams cut B's pants the way A's cut
// A's, not only between the same ends).
//
// Between two boundaries of a pants, seams with the same ends differ by how
// often they turn around the boundaries (Dehn twists at their ends, or passing
// the third boundary on its other side). The pants' own flows measure it: flow
// s runs from boundary slot s to slot s + 1 with no flux through slot s + 2,
// its stream function psi_s (stream_function()) is harmonic with period 1
// around slot s, and its streamlines are the untwisted seams from s to s + 1.
// A path's twist over flow f is the sum of psi_f's changes along its edges
// (each taken in (-1/2, 1/2], so the stream function's jump is not counted):
// 0 along a streamline, one more per turn around a boundary the flow crosses.
// A seam from slot s to s + 1 is pinned by its twists over flows s and s + 2
// (the flow from slot s + 2 to s): their fractional parts are fixed by its
// ends, their integer parts by how it winds. The twists depend on the pants'
// shape only through these flows, so corresponding seams of two surfaces'
// pants have twists that agree up to the ends' positions, and a seam of B
// that runs round the other side of a tube is off by about 1.
#pragma once

#include <array>
#include <vector>

#include "framework/map/pants_patch.h"
#include "framework/map/seams.h"
#include "framework/pd/arc_guide.h"

namespace tailor::map {

/// psi_s per local vertex, for the three flows s = 0, 1, 2 of a pants;
/// `cuts[s]` is any interior path from slot s's boundary to slot s + 1's.
/// An empty function where its system cannot be solved.
using PantsFlows = std::array<std::vector<double>, 3>;
PantsFlows pants_flows(const PantsPatch& pants, const std::array<std::vector<Index>, 3>& cuts);

/// A seam's twists: over its own flow (s, from its start's slot to its end's)
/// and over flow s + 2 (from the third slot to its start's slot).
struct SeamTwist {
  double own = 0, previous = 0;
};

/// The twist of `path` over a stream function (see the file comment).
double path_twist(const std::vector<double>& psi, const std::vector<Index>& path);
/// Seam s's twists (both flows must be solved).
SeamTwist seam_twist(const PantsFlows& flows, int s, const std::vector<Index>& seam);

/// The shortest interior path from `source` to `target` (as
/// shortest_interior_path(), the same step costs) whose twists over flows s
/// and s + 2 are the ones nearest `wanted` that a path between these ends can
/// have (each off by less than 1/2 from it). Empty when there is none (the
/// blocked vertices wall that class off).
std::vector<Index> shortest_path_with_twist(const mesh::TriangleMesh& mesh, const PantsFlows& flows,
                                            int s, const SeamTwist& wanted, Index source,
                                            Index target, const std::vector<char>& blocked,
                                            double near_boundary_cost,
                                            const pd::GuideDistance* guide,
                                            const std::vector<double>* vertex_factor);

}  // namespace tailor::map
