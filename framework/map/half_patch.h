// One half-patch of the cross-surface map: a hexagon of a pants on surface
// A and its partner on B, flattened onto one common planar hexagon (paper
// §5.1; the corner layouts of hexagon.h, the Ceres optimization of
// hexagon_optimizer.h, the weights' fallback of harmonic.h), with the report
// of its quality, and the composition of the two flattenings into images.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/map/composed_refinement.h"
#include "framework/map/embedding_certificate.h"
#include "framework/map/harmonic.h"
#include "framework/map/hexagon.h"
#include "framework/map/hexagon_optimizer.h"
#include "framework/map/interior_refinement.h"

namespace tailor::map {

/// Per pants and half (hexagon 0 or 1): the flattenings' quality.
struct HalfPatchReport {
  int pants = 0, half = 0;
  int faces_a = 0, faces_b = 0;
  HarmonicWeights weights_a = HarmonicWeights::Cotangent, weights_b = HarmonicWeights::Cotangent;
  /// eps of A's and B's flattening for each layout (kAllHexagonLayouts
  /// order; the optimized entry only when that layout ran, else NaN).
  std::array<double, 3> eps_a{}, eps_b{};
  HexagonLayout layout = HexagonLayout::Optimized;  // the one used
  std::string note;                                 // e.g. why optimized fell back to arc-length
  CornerOptimization optimization;                  // when the optimized layout ran
  Corners corners{};
  Corners controls{};  // the sides' control points (midpoints: straight sides)
  /// The six sides' lengths on each surface (boundary arcs and seams alternate).
  std::array<double, 6> sides_a{}, sides_b{};
  /// Both flattenings on the common hexagon (for pictures and checks).
  std::vector<Eigen::Vector2d> uv_a, uv_b;
  std::vector<std::array<Index, 3>> triangles_a, triangles_b;
  std::vector<double> triangle_eps_a, triangle_eps_b;  // per triangle angle distortion
  /// The harmonic flattenings' area_squeeze() on each surface.
  double squeeze_a = 1, squeeze_b = 1;
  /// The interior used; with symmetric-dirichlet, both refinements and the
  /// flattenings' eps after them (the eps_* entries are the harmonic ones).
  FlatteningInterior interior = FlatteningInterior::Harmonic;
  InteriorRefinement interior_a, interior_b;
  double interior_eps_a = 0, interior_eps_b = 0;
  /// A's flattening moved to lower the composed map's distortion
  /// (refine_composed(); empty termination when it did not run).
  ComposedRefinement composed;
  /// The final flattenings' embedding certificates, and the half-patch's
  /// domain_overlap: the largest of their overlaps and of the relative
  /// difference of the areas their boundaries enclose (0 when both are
  /// embeddings of one domain, so that their composition is a bijection).
  EmbeddingCertificate certificate_a, certificate_b;
  double domain_overlap = 1;
  /// How the two flattenings got one boundary polygon: "shared" (each has the
  /// other's side points), "straight" (straight sides: the hexagon itself),
  /// or "own" (curved sides through each one's own points: the domains differ
  /// by the chord gap, domain_overlap > 0).
  std::string common_boundary = "own";
  /// Both hexagons' boundary loops (indices into uv_a / uv_b).
  std::vector<Index> boundary_a, boundary_b;
};

/// Flattens both hexagons (corresponding corner for corner) onto one planar
/// hexagon by `layout`, the interiors harmonic (the caller refines them with
/// refine_half_patch() where it chooses), filling `report` (pants and half
/// are the caller's).
/// \throw AlgorithmError when no fold-free flattening exists.
void flatten_half_patch(const HexagonPatch& a, const HexagonPatch& b, HexagonLayout layout,
                        const CornerOptimizerOptions& optimizer, HalfPatchReport& report);

/// After share_boundary_points() changed both hexagons: both flattened again
/// onto the report's shape (sides that bow inwards made straight) with its
/// weights, else mean value weights, and the report's per-triangle data
/// refreshed; its eps entries stay those of the surfaces' own meshes.
/// Returns false (the report partly overwritten) when both fold.
bool reflatten_half_patch(const HexagonPatch& a, const HexagonPatch& b, HalfPatchReport& report);

/// After flatten_half_patch(): gives both flattenings one boundary polygon,
/// so that they embed one domain (report.common_boundary says how):
/// "straight" when the sides are straight already (both polygons are the
/// hexagon); else "shared" (share_boundary_points(), then reflattened), or,
/// where that folds, the same corners with straight sides; else "own" (the
/// curved sides through each one's own points: a chord gap, reported by the
/// certificate). The layouts' eps entries stay the meshes' own.
void give_one_boundary(HexagonPatch& a, HexagonPatch& b, HalfPatchReport& report);

/// Refines both harmonic flattenings of a report (refine_interior(), fold-free
/// as they are) and records it.
void refine_half_patch(const HexagonPatch& a, const HexagonPatch& b, HalfPatchReport& report);

/// The hexagon's boundary loop, counter-clockwise from corner 0.
std::vector<Index> boundary_loop(const HexagonPatch& hex);

/// Fills report.certificate_a / _b, boundary_a / _b and domain_overlap from
/// uv_a / uv_b.
void certify_half_patch(const HexagonPatch& a, const HexagonPatch& b, HalfPatchReport& report);

/// The domain_overlap of two flattenings of one domain (see HalfPatchReport):
/// the largest of their embedding certificates' overlaps and of the relative
/// difference of the areas their boundaries enclose.
double domain_overlap(const EmbeddingCertificate& a, const EmbeddingCertificate& b);

/// Composes on the common hexagon: every vertex of `from` with a decomposition
/// vertex d < limit that `skip` does not exclude is located in `to`'s
/// flattening, and image[d] becomes the point of `to` there.
void compose_on_hexagon(const HexagonPatch& from, const std::vector<Eigen::Vector2d>& uv_from,
                        const HexagonPatch& to, const std::vector<Eigen::Vector2d>& uv_to,
                        Index limit, const std::vector<int>& skip,
                        std::vector<Eigen::Vector3d>& image);

}  // namespace tailor::map
