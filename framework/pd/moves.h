// A-moves and S-moves (paper §2.4): each takes a decomposition and one of its
// cycles and returns a new decomposition in which that cycle is replaced by
// one of a different isotopy class; the input is never modified.
//
// A-move on a cycle c between pants p != q: p and q glued along c form a
// (0,4) region with boundaries G1, G2 (p's other slots, in slot order) and
// g1, g2 (q's). Alternative 0 traces the shortest cycle separating {G1, g1}
// from {G2, g2}; alternative 1 separates {G1, g2} from {G2, g1}.
// S-move on a self-loop c of pants p: the (1,1) patch p glued to itself
// along c is sliced along c, and the shortest path joining the two copies of
// a point of c closes into the new cycle, which crosses c once.
#pragma once

#include <string>
#include <vector>

#include "framework/core/criterion.h"
#include "framework/pd/across_cut.h"
#include "framework/pd/arc_guide.h"
#include "framework/pd/decomposition.h"

namespace tailor::pd {

enum class MoveType { A, S };

struct MoveSpec {
  MoveType type = MoveType::A;
  int cycle = 0;
  int alternative = 0;  // 0 or 1 for A-moves, 0 for S-moves
  char code() const { return type == MoveType::A ? 'A' : 'S'; }
};

/// Every move available from a decomposition, in a fixed order: for each
/// cycle, an S-move if it is a self-loop of the PD-graph, otherwise the two
/// alternatives of its A-move.
std::vector<MoveSpec> available_moves(const Decomposition& dec);

struct MoveResult {
  bool ok = false;
  std::string failure;  // why the move could not be made (when !ok)
  Decomposition result;
  double seconds = 0;
  std::int64_t kernel_settled = 0;
  /// What the same move on another surface of a joint search follows,
  /// carried into its frame (positions, in this decomposition's frame): an
  /// A-move's connecting path (which fixes the new cycle's class; empty for
  /// S-moves) as that surface's `guide`, the new cycle as its `cycle_guide`.
  std::vector<Eigen::Vector3d> route, cycle_route;
};

/// Applies one move. The pants on the cycle's sides are copied into a
/// decomposition of their own (vertices in the order the whole mesh's cut
/// would number them, so the result is the whole-mesh move's), the move runs
/// there, and its refinement, labels and new cycle are put back: the cost
/// follows the two pants' size (a cycle inside the two pants, such as a second
/// cycle they share or a self-loop, is cut open in the copy, its two sides
/// identified as one cycle). Never throws for geometric failures (they are
/// reported in `failure`); throws InvalidInput for a move that does not
/// exist (bad cycle index, A-move on a self-loop, S-move on a non-loop).
/// With guides (non-empty), the move follows another surface's
/// (MoveResult::route, cycle_route): an A-move's connecting path follows
/// `guide`, which fixes the class; the new cycle's search (both moves) pays
/// `cycle_guide`'s factor, up to 1 + 4 strength times an edge's weight away from it
/// (arc_guide.h). Each surface's own shortest choice can pass a boundary on
/// the other side, wind differently, or take another of a class's cheap
/// places when several cost about the same; the corresponding cycles then
/// lie in different places and a map between the surfaces is distorted.
MoveResult apply_move(const Decomposition& dec, const MoveSpec& move,
                      const criteria::Criterion& criterion, KernelKind kernel = KernelKind::Fast,
                      const ArcGuide* guide = nullptr, const ArcGuide* cycle_guide = nullptr);

/// Recomputes the patch of every face by cutting along all cycles and
/// matching each patch's boundary slots to a recorded pants.
/// \throw AlgorithmError when the cycles do not cut exactly the recorded pants.
std::vector<int> label_patches(const Decomposition& dec);

}  // namespace tailor::pd
