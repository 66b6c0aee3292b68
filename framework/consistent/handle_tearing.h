// Tearing handles: matching surfaces of different genus (paper §2.5, the
// Feline g2 / Dragon g1 example). A surgery pair (w1, w2) on a lower-genus
// surface stands for a handle of a higher-genus one. That surface is cut open
// along one non-separating loop h of its cut system per such pair, so that
// h's two sides become two boundary loops corresponding to w1 and w2.
// Algorithm 1 and the joint search then run on surfaces of equal topology
// (the pair's pants [w1, w2, w3] on one, [h+, h-, w3'] on the other, both
// frozen). Afterwards the torn decomposition is glued back along h: its two
// sides become one cycle of the higher-genus surface, appended after the
// cycles all surfaces share, and [h+, h-, w3'] becomes a pants whose two legs
// are that cycle (a self-loop of the PD-graph). A torn handle is thus a cycle
// on one surface and a pair of holes on the other.
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "framework/core/criterion.h"
#include "framework/mesh/triangle_mesh.h"
#include "framework/pd/cut_system.h"
#include "framework/pd/decomposition.h"

namespace tailor::consistent {

using mesh::Index;

struct TearResult {
  /// The surface, refined where its cut system needed room (its first
  /// `input_vertices` vertices are the input's, in order).
  mesh::TriangleMesh untorn;
  Index input_vertices = 0;
  /// `untorn` cut open along the torn loops; its first untorn.n_vertices()
  /// vertices keep their ids, the second copies of the loops' vertices follow.
  mesh::TriangleMesh torn;
  std::vector<Index> to_untorn;  // vertex of `torn` -> vertex of `untorn`
  /// Per torn handle: its loop in `untorn`, directed so that its left side
  /// (the side +1 of the glued cycle) faces the pair's first point ...
  std::vector<std::vector<Index>> loops;
  /// ... and its two sides as boundary loops of `torn`: {left, right}.
  std::vector<std::pair<std::vector<Index>, std::vector<Index>>> sides;
  /// Per torn handle: the distance from its loop's centroid to the midpoint
  /// of the pair it was assigned to, in units of the loop's size
  /// (length / 2 pi): large means the pair sits far from any handle.
  std::vector<double> pair_distance;
  bool empty() const { return loops.empty(); }
};

/// Tears one handle per pair of points (positions in this mesh's frame, e.g.
/// a lower-genus surface's surgery pair carried over by an alignment): the
/// loops are the surface's cut system (the criterion's shortest
/// non-separating loops), assigned to the pairs optimally by the distance of
/// their centroids to the pairs' midpoints; each loop is directed so that
/// its left side faces the pair's first point.
/// No pairs: an empty result (nothing torn, no meshes).
/// \throw InvalidInput when the surface has fewer handles than pairs.
TearResult tear_handles(const mesh::TriangleMesh& mesh, const criteria::Criterion& criterion,
                        const pd::CutSystemOptions& options,
                        const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& pairs);

/// The decomposition of the untorn surface from one of `tear.torn`: the two
/// copies of every loop vertex are merged, torn handle t becomes cycle
/// (cycles of `torn_decomposition`) + t with its criterion cost, the slots on
/// its sides become its sides (+1 left, -1 right), and the sides leave the
/// boundaries. The sides must be the last 2T boundaries of the torn
/// decomposition, in handle order (left, right), as the consistent
/// decomposition puts them. \throw AlgorithmError otherwise.
pd::Decomposition glue_torn_handles(const pd::Decomposition& torn_decomposition,
                                    const TearResult& tear, const criteria::Criterion& criterion);

/// A torn handle as a glued decomposition records it: cycle `cycle` stands
/// for the torn surface's boundaries `left_boundary` (its side +1) and
/// `right_boundary` (side -1).
struct TornCycle {
  int cycle = -1;
  int left_boundary = -1, right_boundary = -1;
};

/// The pants of a glued decomposition as the torn surface has them: slots on
/// a torn cycle's sides become its two boundaries. The torn cycles must be
/// the last cycles; the result indexes the other cycles as before, so it
/// compares slot by slot with the pants of a surface that has the pairs as
/// holes. \throw InvalidInput for a record that does not fit the pants.
std::vector<pd::Pants> torn_pants(const std::vector<pd::Pants>& pants, int n_cycles,
                                  const std::vector<TornCycle>& torn);

}  // namespace tailor::consistent
