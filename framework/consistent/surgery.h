// Topological surgery (paper §2.5): a surgery point punches a hole (the faces
// around a vertex are removed, so its one-ring becomes a boundary loop); a
// surgery pair (w1, w2) additionally gets a cycle w3 ~ w1 o w2 bounding both,
// so [w1, w2, w3] is a pants that behaves like a cut handle. Surgery makes
// genus-0 and genus-1 surfaces decomposable and lets surfaces with different
// boundary counts be matched. Points are given by vertex id or by position
// (snapped to the nearest vertex) in a JSON file:
//   {"points": [{"vertex": 12}, {"xyz": [0.1, 0.2, 0.3]}], "pairs": [[0, 1]]}
// or, for several surfaces in corresponding order, {"surfaces": [plan, ...]}.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "framework/core/criterion.h"
#include "framework/mesh/triangle_mesh.h"
#include "framework/pd/decomposition.h"
#include "framework/pd/initial_decomposition.h"

namespace tailor::consistent {

using mesh::Index;

struct SurgeryPoint {
  std::optional<Index> vertex;         // a vertex id of the input mesh, or
  std::optional<Eigen::Vector3d> xyz;  // a position, snapped to the nearest vertex
};

struct SurgeryPlan {
  std::vector<SurgeryPoint> points;
  /// Pairs of point indices; each point is in at most one pair.
  std::vector<std::pair<int, int>> pairs;
  bool empty() const { return points.empty(); }
  nlohmann::json to_json() const;
  /// \throw InvalidInput for a malformed plan (one line).
  static SurgeryPlan from_json(const nlohmann::json& j);
};

/// The vertex a point names: its id (checked), or the vertex nearest its
/// position. `what` names it in errors ("surgery point 2", "landmark 1").
/// \throw InvalidInput when it is off the mesh (bad id, or farther than 15 %
/// of the bounding-box diagonal from every vertex). `distance` (optional)
/// receives the snap distance.
Index snap_point(const mesh::TriangleMesh& mesh, const SurgeryPoint& point, const std::string& what,
                 double* distance = nullptr);
/// A point from JSON: a vertex id, {"vertex": id} or {"xyz": [x, y, z]}.
/// \throw InvalidInput otherwise.
SurgeryPoint point_from_json(const nlohmann::json& j, const std::string& what);
/// {"vertex": id} or {"xyz": [x, y, z]}, as point_from_json() reads it.
nlohmann::json point_to_json(const SurgeryPoint& p);

/// Reads a surgery file: one plan (used for every surface) or {"surfaces":
/// [...]} with one plan per surface. Plans with the same points count and
/// pairs correspond point by point; plans of different sizes (no pairs) punch
/// holes that are matched like boundaries. \throw ReadError / InvalidInput.
std::vector<SurgeryPlan> read_surgery_file(const std::string& path, int n_surfaces);

struct SurgeryResult {
  mesh::TriangleMesh mesh;             // the input with the holes punched
  std::vector<Index> old_to_new;       // input vertex id -> id in `mesh` (kInvalid: removed)
  std::vector<Index> vertex_of_point;  // the input vertex each point was snapped to
  std::vector<double> snap_distance;   // how far the given xyz was from it (0 for ids)
  std::vector<std::vector<Index>> hole_loops;  // per point: its boundary loop in `mesh`
  std::vector<int> rings_refined;              // per point: edges split to shrink its ring
};

/// Punches the holes of `plan`. A point whose one-ring touches a boundary or
/// another point's ring has its ring shrunk first (every edge at the vertex
/// split at its midpoint), so holes stay one-ring-sized, disjoint and
/// well-shaped.
/// \throw InvalidInput when a point is off the mesh (bad id, or xyz farther
/// than 15 % of the bounding box diagonal from every vertex), on a boundary,
/// given twice, adjacent to another point (too close together), or a pair is
/// malformed.
SurgeryResult apply_surgery(const mesh::TriangleMesh& mesh, const SurgeryPlan& plan);

/// The index of the loop in `loops` with the same vertex set as `loop`, or -1.
int find_same_loop(const std::vector<std::vector<Index>>& loops, const std::vector<Index>& loop);

/// The boundary order that keeps the other boundaries in their order and puts
/// the holes last, in point order: entry j is the index in `loops` of the new
/// boundary j. \throw AlgorithmError when a hole is not one of `loops`.
std::vector<int> holes_last_order(const std::vector<std::vector<Index>>& loops,
                                  const std::vector<std::vector<Index>>& hole_loops);

/// Algorithm 1's first steps for the pairs: positions in W (both sides of
/// the g cut loops, then the boundaries, of which the holes are the last
/// `n_points`, in point order) of the pairs to join first, as cut_pants()
/// takes them.
std::vector<std::pair<int, int>> surgery_pairing_prefix(
    int genus, int boundaries, int n_points, const std::vector<std::pair<int, int>>& pairs);

/// The cycle w3 of every pair after the prefix above: cycle genus + q for
/// the pair joined in step q. When the pairs outnumber Algorithm 1's steps
/// (genus 0 with four holes in two pairs, or three holes in one) the last
/// pair is the last pants, bounded by the cycle of the step before, or by
/// none (-1) when the surface is a single pants.
std::vector<int> surgery_pair_cycles(int genus, int boundaries,
                                     const std::vector<std::pair<int, int>>& pairs);

/// A single surface's initial decomposition after surgery: the holes are its
/// last boundaries (in point order) and every pair is joined first, so pair q
/// is bounded by cycle g + q and [hole a, hole b, cycle g + q] is a pants.
struct SurgeryDecomposition {
  pd::Decomposition decomposition;  // of surgery.mesh
  SurgeryResult surgery;
  std::vector<int> hole_boundaries;  // boundary index of each point's hole
  std::vector<int> pair_cycles;      // the cycle w3 of each pair
};
/// \throw InvalidInput as apply_surgery() and when the punched surface still
/// admits no pants decomposition (naming how many points it lacks).
SurgeryDecomposition decompose_with_surgery(const mesh::TriangleMesh& mesh,
                                            const criteria::Criterion& criterion,
                                            const pd::InitialDecompositionOptions& options,
                                            const SurgeryPlan& plan,
                                            pd::InitialDecompositionStats* stats = nullptr);

}  // namespace tailor::consistent
