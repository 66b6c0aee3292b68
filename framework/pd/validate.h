// Independent check that a set of cycles is a pants decomposition of a mesh,
// recomputed from the mesh and the cycles alone (no trust in any claims).
#pragma once

#include <string>
#include <vector>

#include "framework/mesh/triangle_mesh.h"
#include "framework/pd/decomposition.h"

namespace tailor::pd {

struct ValidationReport {
  bool valid = false;
  std::string reason;  // why not valid (one line); empty when valid
  int genus = 0, boundaries = 0;
  int n_cycles = 0, n_patches = 0;
  /// Per patch: its boundary slots as recomputed (cycle sides and boundaries).
  std::vector<std::vector<BoundaryRef>> patch_slots;
  std::vector<int> face_patch;
};

/// Checks: every cycle is a simple closed loop along mesh edges (>= 3
/// vertices), off the mesh boundary; cycles are pairwise vertex-disjoint;
/// there are 3g+b-3 of them; cutting along them leaves 2g+b-2 patches, each
/// with Euler characteristic -1 and 3 boundary loops. When `claimed` is
/// given, its pants must match the recomputed patches' slots (as sets).
/// Boundary slots index the mesh's boundary loops in topological order, or in
/// the order of `boundary_loops` when given (which must be exactly the mesh's
/// boundary loops, e.g. reordered to correspond across surfaces).
ValidationReport validate_decomposition(
    const mesh::TriangleMesh& mesh, const std::vector<std::vector<Index>>& cycles,
    const std::vector<Pants>* claimed = nullptr,
    const std::vector<std::vector<Index>>* boundary_loops = nullptr);

/// The pants index of every face: the report's recomputed patches matched to
/// `pants` by their boundary slots (as sets). \throw InvalidInput when a
/// patch matches none of them.
std::vector<int> pants_of_faces(const ValidationReport& report, const std::vector<Pants>& pants);

}  // namespace tailor::pd
