// Consistent initial pants decompositions of N >= 2 surfaces of the same
// topology (paper §4.1). The correspondence of the decompositions is fixed by
// the indexing of the 2g+b initial boundaries (both sides of every cut loop,
// plus the surfaces' own boundary loops) and by tracing the same pairing
// sequence on every surface: w' ~ w_{T'_i} o w_{T'_j} on surface k iff
// w ~ w_{T_i} o w_{T_j} on surface 0. The PD-graphs are then isomorphic by
// construction: cycle c, pants p and slot (c, side) correspond.
//
// The initial boundaries are matched automatically (surfaces aligned by a
// similarity, loops assigned optimally by centroid, oriented by their vector
// areas; see alignment.h, loop_matching.h) or taken from a Correspondence
// given by the user (e.g. the correspondence.json of an earlier run).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "framework/consistent/alignment.h"
#include "framework/consistent/handle_tearing.h"
#include "framework/consistent/surgery.h"
#include "framework/core/criterion.h"
#include "framework/core/error.h"
#include "framework/mesh/triangle_mesh.h"
#include "framework/pd/arc_guide.h"
#include "framework/pd/decomposition.h"
#include "framework/pd/initial_decomposition.h"

namespace tailor::consistent {

using mesh::Index;

/// How surface k's initial boundaries were matched to surface 0's.
struct SurfaceCorrespondence {
  /// Cut loop i (its +1 side is initial boundary 2i, its -1 side 2i+1), in
  /// corresponding order and direction; vertex ids of this surface's mesh.
  std::vector<std::vector<Index>> cut_loops;
  /// Original boundary loop j (initial boundary 2g+j), in corresponding order.
  std::vector<std::vector<Index>> boundary_loops;
  /// Maps this surface into surface 0's frame (identity for surface 0).
  Similarity to_first;
  /// "principal axes" (24 candidates scored by Chamfer distance, then ICP) or
  /// "landmarks" (Umeyama similarity of the given landmarks).
  std::string alignment = "principal axes";
  /// Alignment quality in units of surface 0's RMS radius: the symmetric
  /// Chamfer distance, or with landmarks their RMS residual.
  double chamfer = 0;
  double runner_up_chamfer = 0;           // next best candidate rotation: close = ambiguous
  std::vector<double> loop_distance;      // per cut loop: centroid distance after alignment
  std::vector<double> loop_agreement;     // per cut loop: |cos| of the vector areas
  std::vector<double> boundary_distance;  // per boundary loop
  /// "reference" (surface 0), "given", "matched" (own loops, assigned) or
  /// "transferred" (traced along surface 0's loops).
  std::string loops = "reference";
  /// Whether Algorithm 1's connecting paths followed surface 0's (arc guides).
  bool arc_guided = false;
  /// Vertices added first to match the finest surface's resolution
  /// (ConsistentOptions::match_resolution; 0 = not refined).
  int resolution_splits = 0;
  /// With surgery: the input vertex of every point, the boundary index of its
  /// hole (holes come last, in point order) and the cycle w3 of every pair.
  std::vector<Index> surgery_vertices;
  std::vector<int> hole_boundaries;
  std::vector<int> pair_cycles;
  /// Different genus: the handles of this surface torn to stand for another
  /// surface's surgery pairs (see handle_tearing.h), in the order of the pairs
  /// they stand for (after this surface's own pairs). Loops in the vertex ids
  /// of the untorn (possibly refined) surface, directed so that the left side
  /// corresponds to the pair's first hole.
  std::vector<std::vector<Index>> torn_loops;
  std::vector<double> torn_pair_distance;  // per torn loop: see TearResult::pair_distance
};

struct Correspondence {
  /// "automatic" (computed) or "given" (read from a file, or loops given in order).
  std::string mode = "automatic";
  std::vector<SurfaceCorrespondence> surfaces;
  /// Algorithm 1's pairing sequence (positions in W per step), the same on every surface.
  std::vector<std::pair<int, int>> pairing;
  /// Cases the heuristic could not decide well (one line each).
  std::vector<std::string> warnings;
  /// Optional corresponding landmark points per surface (>= 3 each, the same
  /// count): the alignment is then the least-squares similarity between them
  /// (Umeyama) instead of principal axes and Chamfer, which decides symmetric
  /// or differently shaped surfaces. Read from "landmarks"; a file may hold
  /// landmarks only (automatic matching under that alignment).
  std::vector<std::vector<SurgeryPoint>> landmarks;

  /// The correspondence.json object (schema in docs/consistent.md).
  nlohmann::json to_json(const std::vector<std::string>& surface_names) const;
  /// Reads what to_json() wrote. \throw InvalidInput for a malformed object.
  static Correspondence from_json(const nlohmann::json& j);
};

/// Surface k's loops or pairing could not follow surface 0's (traced loops,
/// guided pairing). It happens before the joint search, so the same run with
/// other surface weights fails the same way.
class TracingError : public AlgorithmError {
 public:
  using AlgorithmError::AlgorithmError;
};

/// When surface k's cut loops are traced along surface 0's (carried over by
/// the alignment) instead of being its own shortest loops matched by position.
enum class LoopTransfer {
  Auto,    // when a matched pair is doubtful (far apart, or winding another way)
  Always,  // every surface follows surface 0's loops
  Never,   // always the surfaces' own loops, matched by optimal assignment
};
LoopTransfer parse_loop_transfer(const std::string& name);  // "auto" | "always" | "never"
std::string to_string(LoopTransfer t);

/// When Algorithm 1 on surface k >= 1 follows surface 0's connecting paths
/// (carried over by the alignment) instead of taking its own shortest ones.
enum class ArcGuideMode {
  Auto,    // when the alignment is good (Chamfer <= arc_guide_max_chamfer, or landmarks)
  Always,  // whatever the alignment
  Never,   // every surface's own shortest paths (the paper's rule)
};
ArcGuideMode parse_arc_guide(const std::string& name);  // "auto" | "always" | "never"
std::string to_string(ArcGuideMode m);

struct ConsistentOptions {
  /// Options of every surface's decomposition (kernel, cut roots). The
  /// pairing rule chooses surface 0's pairs; the others replay them.
  pd::InitialDecompositionOptions initial;
  AlignmentOptions alignment;
  LoopTransfer loop_transfer = LoopTransfer::Auto;
  ArcGuideMode arc_guide = ArcGuideMode::Auto;
  /// Refine coarse surfaces first (longest-edge bisection, edge_refinement.h)
  /// so that no surface is much coarser than the finest. Lengths are
  /// relative to each surface's bounding-box diagonal; the target is 1.5
  /// times the finest surface's mean edge, clamped to [1/150, 1/30]. A surface
  /// whose mean edge is over twice the finest's has every longer edge split
  /// down to the target (after surgery: the punched mesh; not for surfaces of
  /// different genus, which tear handles on their own meshes).
  bool match_resolution = true;
  /// Auto guides a surface whose alignment's Chamfer distance (in surface
  /// 0's RMS radius) is at most this: beyond, the guide may lie elsewhere.
  double arc_guide_max_chamfer = 0.05;
  /// Auto traces surface k's loops along surface 0's (when they match badly)
  /// only if its alignment's Chamfer distance is at most this (or with
  /// landmarks); beyond, surface k keeps its own loops, matched.
  double loop_transfer_max_chamfer = 0.05;
  /// A matched pair of cut loops is doubtful when their direction agreement
  /// is below this (|cos| of the vector areas) ...
  double min_agreement = 0.7;
  /// ... or their centroids are further apart than this many loop sizes
  /// (length / 2 pi of surface 0's loop).
  double max_distance_in_sizes = 1.0;
  /// Per surface: the cut loops in corresponding order (e.g. --loops files),
  /// or empty to compute them. Either all surfaces give loops or none does.
  std::vector<std::vector<std::vector<Index>>> given_loops;
  /// A full correspondence to use instead of matching (loops, order,
  /// direction, optionally the pairing sequence).
  std::optional<Correspondence> correspondence;
  /// Surgery plans, one per surface in corresponding order (empty = none).
  std::vector<SurgeryPlan> surgery;
  bool is_valid(std::string* why) const;
};

/// How surface 0's paths are carried onto an arc-guided surface: the
/// alignment's inverse and the guide's width there (arc_guide.h).
struct GuideFrame {
  Similarity to_surface;  // surface 0's frame -> this surface's
  double width = 0;
  double strength = 1;  // pd::ArcGuide::strength: the criterion's weight spread there
  /// A polyline of surface 0 as a guide on this surface.
  pd::ArcGuide carry(const std::vector<Eigen::Vector3d>& points) const;
};

struct ConsistentResult {
  std::vector<pd::Decomposition> decompositions;  // one per surface, consistent
  /// Per surface with surgery: the punched mesh the decomposition is of.
  std::vector<SurgeryResult> surgery;
  /// Per surface when genera differ: its torn handles (empty for a surface
  /// of the lowest genus); the decomposition is then of tears[k].torn, and
  /// glue_torn_handles() gives the surface's own.
  std::vector<TearResult> tears;
  Correspondence correspondence;
  std::vector<pd::InitialDecompositionStats> stats;
  /// Per surface: set when it is arc-guided (surface 0 never is). The joint
  /// search's moves follow surface 0's there too (move_guides()).
  std::vector<std::optional<GuideFrame>> guide_frames;
  /// Per surface: the splits of match_resolution (0 = not refined).
  std::vector<int> resolution_splits;
  double seconds = 0;
};

/// Consistent initial decompositions of `meshes` (N >= 2, same genus and
/// number of boundaries after surgery; or different genus, where every
/// surface of genus g_min + t has t handles torn to stand for the surgery
/// pairs that the others have beyond its own: plans of the same points count
/// and pairs once the torn pairs are appended, see handle_tearing.h).
/// \throw InvalidInput when the topologies differ (naming what would be
/// needed), a surface admits no decomposition, given loops or a given
/// correspondence do not fit the surfaces.
ConsistentResult consistent_initial_decomposition(
    const std::vector<const mesh::TriangleMesh*>& meshes, const criteria::Criterion& criterion,
    const ConsistentOptions& options = {});

/// For search::SearchOptions::move_guide: surface k's guide from surface 0's
/// route of the same move, on the surfaces the initial decomposition guided
/// (an empty guide elsewhere). Copies the frames. Each surface's own move
/// may otherwise put a corresponding cycle on the other side of a boundary:
/// the minima criterion on two resolutions of one generated genus-2 chain
/// put the tori's meridians on opposite sides of the neck (1.3 apart after
/// alignment, against 0.1 for the initial ones), and the map between them
/// had 29 flipped triangles and a round trip of 7.5 % of the diagonal.
std::function<pd::ArcGuide(int, const std::vector<Eigen::Vector3d>&)> move_guides(
    const ConsistentResult& result);

}  // namespace tailor::consistent
