// The initial cut system (paper §2.2): g disjoint non-separating cycles whose
// removal leaves a genus-0 surface with 2g+b boundaries. Found in rounds:
// tree-cotree loops from several farthest-point roots (boundaries capped by
// virtual cone vertices that paths may not use); a round takes the shortest
// loop and every other root's loop that is nearly as short, disjoint from
// and not adjacent to the loops taken, and keeps the surface connected; the
// surface is cut along them. Or taken from user-given loops.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/pd/layered_mesh.h"

namespace tailor::pd {

struct CutSystemOptions {
  /// Tree-cotree roots tried per cycle still to find, for up to 24 cycles
  /// per round (farthest-point samples); 0 = every free vertex (the exact
  /// shortest non-separating cycle, one per round; slow).
  int roots = 4;
  /// Optional guides, one closed polyline per cycle, in this mesh's
  /// coordinates (e.g. another surface's cut loops carried over by an
  /// alignment). Cycle i is then the shortest non-separating cycle inside a
  /// tube around guide i, so it goes around the same way as the guide. Empty
  /// = unguided; otherwise one guide per cycle.
  std::vector<std::vector<Eigen::Vector3d>> guides;
  /// Initial tube radius in mean edge lengths; doubled (up to the guide's
  /// length) until the tube holds a non-separating cycle that winds around
  /// the guide's axis. > 0.
  double guide_radius = 3.0;
  /// Edges at the tube's edge cost 1 + 4 strength times their weight (see
  /// ArcGuide::strength). > 0.
  double guide_strength = 1.0;
};

/// Finds a short simple non-separating cycle among the interior vertices of
/// the top level of `mesh` (top-level ids), or an empty vector if the top
/// level has genus 0.
std::vector<Index> shortest_nonseparating_cycle(const LayeredMesh& mesh,
                                                const CutSystemOptions& options);
/// The same, restricted to the top-level vertices with allowed[v] != 0, with
/// tree roots `roots` (top-level ids; empty = farthest-point samples).
std::vector<Index> shortest_nonseparating_cycle(const LayeredMesh& mesh,
                                                const CutSystemOptions& options,
                                                const std::vector<char>& allowed,
                                                const std::vector<Index>& roots);

/// Computes g cycles on a mesh whose top level is level 0 or level 1; on
/// return level 1 exists and is the input cut along all of them (refined so
/// that its boundary is a full subcomplex). Returns the cycles in base ids.
std::vector<std::vector<Index>> compute_cut_system(LayeredMesh& mesh, int genus,
                                                   const CutSystemOptions& options);

/// Uses given loops (base ids) as the cut system: checks that they are simple
/// closed edge loops, pairwise disjoint, off the boundary, g of them, and
/// jointly non-separating (cutting leaves a connected genus-0 surface).
/// \throw InvalidInput naming the first violated condition.
void apply_given_cut_system(LayeredMesh& mesh, int genus, int boundaries,
                            const std::vector<std::vector<Index>>& loops);

/// Reads loops from a text file: one loop per line, vertex ids separated by
/// spaces or commas ('#' starts a comment). \throw ReadError, also when the
/// file lists no loop (empty, comments only, a folder, /dev/zero).
std::vector<std::vector<Index>> read_loops_file(const std::string& path);

/// Splits every interior edge of the top level joining two boundary vertices.
int refine_boundary_full(LayeredMesh& mesh);
/// The same, restricted to the faces of one connected component of the top
/// level (given the component of every face).
int refine_boundary_full(LayeredMesh& mesh, const std::vector<int>& face_component, int component);

}  // namespace tailor::pd
