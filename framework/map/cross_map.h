// The cross-surface map between two consistently decomposed surfaces
// (paper §5): per corresponding pants, curve maps fix the boundaries, seams
// slice both pants into two hexagons, each pair of hexagons is flattened
// onto one common planar hexagon (harmonic maps, corners by layout), and the
// maps are composed there; then the map is smoothed across the cycles. Both
// directions are built from the same flattenings.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "framework/consistent/alignment.h"
#include "framework/map/composed_refinement.h"
#include "framework/map/half_patch.h"
#include "framework/map/hexagon.h"
#include "framework/map/hexagon_optimizer.h"
#include "framework/map/map_metrics.h"
#include "framework/map/seams.h"
#include "framework/map/smoothing.h"
#include "framework/pd/decomposition.h"

namespace tailor::map {

/// One of the two surfaces: its decomposition and the user's mesh.
struct MapSurface {
  const pd::Decomposition* decomposition = nullptr;
  /// The input mesh (the map is of its vertices, onto the other's faces).
  const mesh::TriangleMesh* input = nullptr;
  /// Input vertex -> decomposition vertex, kInvalid for a vertex removed by
  /// surgery; empty = identity (the decomposition's first vertices are the input's).
  std::vector<Index> input_to_decomposition;
  /// Per boundary of the decomposition: the input vertex at the centre of its
  /// surgery hole, or kInvalid for an original boundary (empty = none).
  std::vector<Index> hole_centre;
};

/// Where corresponding curves start (the anchors of their arc-length maps).
enum class CurveAnchor {
  /// The rotation that best matches the curves after the alignment of B to
  /// A (one anchor per curve).
  Alignment,
  /// Where both surfaces' own seams meet the curve (each pants' shortest
  /// seams, computed alike on A and B; a piecewise arc-length map through
  /// them); where they come in different orders, the rotation that best fits
  /// them (if they roughly agree), else the alignment's. Meant for surfaces whose alignment is
  /// poor; on the shared
  /// test pairs it is not better than `alignment` (see docs/mapping.md).
  Seams,
  /// The alignment's rotations, then each curve turned so that B's seam
  /// ends sit where B's pants' flows put A's (flow_offsets.h).
  Flows,
};
CurveAnchor parse_curve_anchor(const std::string& name);  // "alignment" | "seams" | "flows"
std::string to_string(CurveAnchor anchor);

struct CrossMapOptions {
  HexagonLayout layout = HexagonLayout::Optimized;
  FlatteningInterior interior = FlatteningInterior::Auto;
  CurveAnchor anchor = CurveAnchor::Alignment;
  /// The metric A's free seams (their ends, where they cut the boundaries)
  /// are chosen in; the seams then run between those ends on the surface.
  SeamMetric seams = SeamMetric::Surface;
  /// B's seams follow A's, carried into B's frame by the alignment, instead
  /// of being B's shortest paths between the corresponding ends. For a good
  /// alignment only (as the consistent stage's arc guides): `tailor map`
  /// sets it where that stage guided surface B.
  bool guide_seams = false;
  /// B's seam s is the shortest that winds around its pants' boundaries as
  /// A's seam s does (seam_twist.h); off (default): the shortest between its
  /// ends. Both ways metrics.json reports the seams' twists (seam_winding).
  /// On it made 3holes / genus3 worse (symmetric Dirichlet 82 -> 11485):
  /// there the ends themselves are up to half a turn off (the fractional
  /// twists differ by up to 0.45; below 0.1 on remeshes of one shape), which
  /// no choice of winding repairs.
  bool match_seam_winding = false;
  CornerOptimizerOptions optimizer;
  /// The composed map's distortion lowered inside the bijections
  /// (composed_refinement.h); max_iterations 0 = off.
  ComposedOptions composed;
  SmoothingOptions smoothing;
  std::function<void(const std::string&)> progress;  // may be empty
  bool is_valid(std::string* why) const;
};

/// A map from one surface's input vertices onto the other's input mesh.
struct DirectionalMap {
  std::vector<Eigen::Vector3d> position;  // per source input vertex, on the target
  std::vector<SurfacePoint> on_target;    // the target input face and barycentric coordinates
  MapMetrics before_smoothing, metrics;
  SmoothingStats smoothing;
  /// Round trip: source vertex -> target -> back (the other direction),
  /// distance to itself over the source's bounding-box diagonal.
  double round_trip_mean = 0, round_trip_max = 0;
  int onto_boundary = 0;  // surgery centres mapped onto a real boundary of the target
  /// Surgery centres (landmarks among them) whose partner is a centre too,
  /// and the largest distance of one's image from its partner over the
  /// target's diagonal (0: they map exactly).
  int centres = 0;
  double centre_error = 0;
};

struct CrossMap {
  DirectionalMap a_to_b, b_to_a;
  std::vector<HalfPatchReport> half_patches;
  /// Per pants: how B's seams wind against A's (seams_between()'s report;
  /// empty entries where winding was not matched).
  std::vector<SeamWinding> seam_winding;
  /// --curve-anchor flows: the seams' summed squared twist errors before and
  /// after the curves were turned (flow_offsets.h); empty otherwise.
  std::vector<double> flow_energy;
  /// Per curve (cycles, then original boundaries): the arc-length map's
  /// anchors (t_A, t_B), and how they were chosen ("seams", "seams of pants
  /// P", "agreement", "alignment").
  std::vector<std::vector<std::pair<double, double>>> curve_anchors;
  std::vector<std::string> curve_anchor_source;
  /// Per curve: its length on A over its length on B, divided by the
  /// surfaces' scale ratio sqrt(area A / area B). Far from 1 means the
  /// decompositions' corresponding cycles lie on regions that do not
  /// correspond (the map is strongly distorted there).
  std::vector<double> curve_length_ratio;
  /// One line per problem a user should know of (e.g. such cycles).
  std::vector<std::string> warnings;
  /// One line per decision the caller took about this map (e.g. `tailor map`
  /// running the consistent stage again with other loops).
  std::vector<std::string> notes;
  std::vector<std::pair<std::string, double>> timings;
  nlohmann::json to_json() const;  // metrics.json (without the per-vertex data)
};

/// \param b_to_a the alignment of B to A (used to match where corresponding
///        curves start; the identity if the surfaces are in one frame)
/// \throw AlgorithmError when a step fails (e.g. a pants too thin for seams).
CrossMap compute_cross_map(const MapSurface& a, const MapSurface& b,
                           const consistent::Similarity& b_to_a, const CrossMapOptions& options);

}  // namespace tailor::map
