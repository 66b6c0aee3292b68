// Similarity alignment of two surfaces, the first step of decomposing two
// related surfaces consistently: surface B is brought into surface A's frame
// (translation, uniform scale, proper rotation) so that loops traced on both
// can be compared. Principal axes give 24 candidate rotations; a symmetric
// Chamfer distance over deterministic surface samples (kd-tree) picks one, and
// a few rigid ICP steps refine it.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::consistent {

/// x -> scale * rotation * x + translation; rotation is proper (det +1).
struct Similarity {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double scale = 1;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const;
  /// The map back: (1/scale) * rotation^T * (x - translation).
  Similarity inverse() const;
  /// This map after `first`: x -> apply(first.apply(x)).
  Similarity after(const Similarity& first) const;
};

struct AlignmentOptions {
  /// Points sampled per surface for the Chamfer distance (deterministic:
  /// stratified by area, fixed seed), 16..10'000'000.
  int chamfer_samples = 4000;
  /// Rigid ICP iterations (closest points both ways) after the best candidate
  /// rotation is chosen, 0 = principal axes only, <= 1000. The scale stays the
  /// ratio of the RMS radii; a step is kept only if it lowers the Chamfer
  /// distance, and ICP stops once a step gains less than 0.1%.
  int refine_iterations = 30;

  /// True when the options can be used; otherwise false, and *why (when not
  /// null) explains the bad value.
  bool is_valid(std::string* why) const;
};

struct AlignmentResult {
  /// Maps surface B's positions into A's frame.
  Similarity b_to_a;
  /// Symmetric mean Chamfer distance after alignment, in units of A's RMS
  /// radius: the mean of the two means, over B's samples and over A's, of the
  /// distance from a sample to the other surface's triangles (the nearest
  /// point on the faces near the nearest face centroids: exact in practice,
  /// never below the true distance).
  double chamfer = 0;
  /// Best Chamfer among the other candidate rotations (ambiguity measure:
  /// close to `chamfer` means a (near) symmetric surface or ill-defined axes),
  /// measured before refinement like the candidates themselves.
  double runner_up_chamfer = 0;
  /// Candidate rotations tried (24).
  int candidates = 0;
  /// Chamfer of the chosen candidate before ICP refinement.
  double unrefined_chamfer = 0;
  /// ICP steps kept.
  int refine_steps = 0;
  /// RMS radius of A and of B about their area-weighted centroids (A's is the
  /// unit of the Chamfer distances and a natural unit for match_loops).
  double radius_a = 0;
  double radius_b = 0;
  /// Smallest relative gap between consecutive principal variances of A,
  /// (l[k+1] - l[k]) / l[2]: near 0 means A's principal axes are ill-defined
  /// (e.g. a surface of revolution), so the candidates may all miss.
  double axis_gap = 0;
  /// With corresponding points (`hints`): their RMS distance after the
  /// alignment, in units of A's RMS radius.
  double hint_rms = 0;

  /// One line: scale, rotation angle and axis, translation, Chamfer distances.
  std::string brief_report() const;
};

/// Area-weighted centroid, RMS radius about it and principal axes (columns,
/// ascending variance, a proper frame) of a surface.
struct SurfaceFrame {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double area = 0;
  double rms_radius = 0;
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  /// Variances along the axes (ascending).
  Eigen::Vector3d variances = Eigen::Vector3d::Zero();
};

/// The exact area integrals of a triangle mesh. \throw InvalidInput when the
/// mesh has no faces, zero area, or non-finite positions.
SurfaceFrame surface_frame(const mesh::TriangleMesh& m);

/// Normalizes both surfaces (area-weighted centroid, RMS radius about it,
/// area-weighted principal axes), tries the 24 proper axis permutations/sign
/// flips of B's principal frame onto A's and keeps the one with the smallest
/// symmetric Chamfer distance (point-to-triangle distances located with a CGAL
/// kd-tree of face centroids); then refines it by rigid ICP on closest points.
/// Candidates whose Chamfer distances agree to 1e-9 (an exactly symmetric
/// surface) are ranked by the sample-to-nearest-sample distance (a kd-tree of
/// the samples), which recovers the vertex-to-vertex map when B is a
/// transformed copy of A with the same triangles; remaining ties go to the
/// lowest candidate index. Only proper rotations: reflections would flip the
/// surface orientation. Deterministic for any thread count. 0.2-0.7 s for two
/// ~5K-vertex meshes on two (busy) cores.
/// With `hints` (points of A and the points of B that correspond to them,
/// e.g. surgery points, which correspond by their order), a candidate's
/// score is its Chamfer distance plus the hints' RMS distance (both over A's
/// RMS radius): on a symmetric surface the points choose the copy.
/// \throw InvalidInput for invalid options or an unusable surface (see
/// surface_frame).
/// Corresponding points: (point on A, point on B).
using PointHints = std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>;
AlignmentResult align_surfaces(const mesh::TriangleMesh& a, const mesh::TriangleMesh& b,
                               const AlignmentOptions& options = {}, const PointHints& hints = {});

/// The 24 proper signed permutation matrices (rotations mapping the
/// coordinate axes onto themselves); the identity first.
std::array<Eigen::Matrix3d, 24> axis_rotations();

}  // namespace tailor::consistent
