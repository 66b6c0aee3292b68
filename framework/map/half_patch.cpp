// Flattening and composing one half-patch (see half_patch.h).
#include "framework/map/half_patch.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include "framework/core/error.h"
#include "framework/map/common_boundary.h"
#include "framework/map/triangle_locator.h"

namespace tailor::map {

namespace {

// The flattenings of one hexagon of one surface, bases computed on demand.
struct HexagonFlattening {
  const HexagonPatch* hex;
  std::optional<HexagonBasis> cotangent, mean_value;
  const HexagonBasis& basis(HarmonicWeights w) {
    auto& slot = w == HarmonicWeights::Cotangent ? cotangent : mean_value;
    if (!slot) slot = harmonic_basis(*hex, w);
    return *slot;
  }
};

// The report's data that follow from the meshes and their flattenings.
void refresh_flattening_data(const HexagonPatch& ha, const HexagonPatch& hb,
                             HalfPatchReport& report) {
  report.triangles_a = ha.mesh.triangles();
  report.triangles_b = hb.mesh.triangles();
  report.faces_a = ha.mesh.n_faces();
  report.faces_b = hb.mesh.n_faces();
  report.squeeze_a = area_squeeze(ha.mesh, report.uv_a);
  report.squeeze_b = area_squeeze(hb.mesh, report.uv_b);
  report.triangle_eps_a = triangle_angle_distortion(ha.mesh, report.uv_a);
  report.triangle_eps_b = triangle_angle_distortion(hb.mesh, report.uv_b);
}

Eigen::Vector3d position_at(const mesh::TriangleMesh& m, const SurfacePoint& p) {
  const auto& t = m.triangle(p.face);
  return p.bary[0] * m.position(t[0]) + p.bary[1] * m.position(t[1]) + p.bary[2] * m.position(t[2]);
}

}  // namespace

void flatten_half_patch(const HexagonPatch& ha, const HexagonPatch& hb, HexagonLayout layout,
                        const CornerOptimizerOptions& optimizer, HalfPatchReport& report) {
  HexagonFlattening fa{&ha}, fb{&hb};
  const HexagonShape regular = straight_shape(regular_corners());
  const HexagonShape arc = straight_shape(arc_length_corners(ha.side_lengths(), hb.side_lengths()));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  report.eps_a = {nan, nan, nan};
  report.eps_b = {nan, nan, nan};
  auto eps_of = [](HexagonFlattening& f, const HexagonShape& s, const HexagonBasis& basis) {
    return angle_distortion(f.hex->mesh, flatten(basis, s));
  };
  // One kind of weights for both surfaces: cotangent where both flattenings
  // are fold-free, else mean value on both, so that the composed map does
  // not mix two rules (measured on anchor / anchor_dense, where anchor's
  // cotangent flattenings fold: flipped 34 / 3 -> 29 / 3, round trip 0.56 %
  // -> 0.52 %; the other test pairs and Table 1 unchanged).
  auto pair_bases =
      [&](const HexagonShape& s) -> std::pair<const HexagonBasis*, const HexagonBasis*> {
    const HexagonBasis& ca = fa.basis(HarmonicWeights::Cotangent);
    const HexagonBasis& cb = fb.basis(HarmonicWeights::Cotangent);
    if (count_flips(ha.mesh, flatten(ca, s)) == 0 && count_flips(hb.mesh, flatten(cb, s)) == 0)
      return {&ca, &cb};
    return {&fa.basis(HarmonicWeights::MeanValue), &fb.basis(HarmonicWeights::MeanValue)};
  };
  // (Named copies, not structured bindings: lambdas below capture them,
  // which clang 14 does not allow.)
  const auto regular_bases = pair_bases(regular);
  const HexagonBasis *reg_a = regular_bases.first, *reg_b = regular_bases.second;
  report.eps_a[0] = eps_of(fa, regular, *reg_a);
  report.eps_b[0] = eps_of(fb, regular, *reg_b);
  const auto arc_bases = pair_bases(arc);
  const HexagonBasis *arc_a = arc_bases.first, *arc_b = arc_bases.second;
  report.eps_a[1] = eps_of(fa, arc, *arc_a);
  report.eps_b[1] = eps_of(fb, arc, *arc_b);

  const HexagonBasis *use_a = arc_a, *use_b = arc_b;
  HexagonShape shape = arc;
  report.layout = layout;
  if (layout == HexagonLayout::Regular) {
    use_a = reg_a, use_b = reg_b, shape = regular;
  } else if (layout == HexagonLayout::Optimized) {
    const bool startable = count_flips(ha.mesh, flatten(*arc_a, arc)) == 0 &&
                           count_flips(hb.mesh, flatten(*arc_b, arc)) == 0;
    if (!startable) {
      report.layout = HexagonLayout::ArcLength;
      report.note = "optimized: the arc-length start folds; kept arc-length";
    } else {
      auto acceptable = [&](const HexagonShape& s) {
        return is_simple_ccw(s) && count_flips(ha.mesh, flatten(*arc_a, s)) == 0 &&
               count_flips(hb.mesh, flatten(*arc_b, s)) == 0;
      };
      report.optimization = optimize_corners(ha, *arc_a, hb, *arc_b, arc, optimizer);
      bool ok = acceptable(report.optimization.shape);
      if (!ok && optimizer.max_triangles > 0) {
        // A fold among the triangles the sampled objective skipped: all of them.
        CornerOptimizerOptions all = optimizer;
        all.max_triangles = 0;
        const double first_seconds = report.optimization.seconds;
        report.optimization = optimize_corners(ha, *arc_a, hb, *arc_b, arc, all);
        report.optimization.seconds += first_seconds;
        report.optimization.termination += " (rerun on every triangle)";
        ok = acceptable(report.optimization.shape);
      }
      const HexagonShape& opt = report.optimization.shape;
      if (ok) {
        report.eps_a[2] = eps_of(fa, opt, *arc_a);
        report.eps_b[2] = eps_of(fb, opt, *arc_b);
      }
      if (!ok) {
        report.layout = HexagonLayout::ArcLength;
        report.note = "optimized: the result is not a simple fold-free hexagon; kept arc-length";
      } else if (report.eps_a[2] + report.eps_b[2] > report.eps_a[1] + report.eps_b[1]) {
        report.layout = HexagonLayout::ArcLength;
        report.note = "optimized: lower MIPS energy but higher eps; kept arc-length";
      } else {
        shape = opt;
      }
    }
  }
  report.corners = shape.corners;
  report.controls = shape.controls;
  report.sides_a = ha.side_lengths();
  report.sides_b = hb.side_lengths();
  report.weights_a = use_a->weights;
  report.weights_b = use_b->weights;
  report.uv_a = flatten(*use_a, shape);
  report.uv_b = flatten(*use_b, shape);
  report.interior = FlatteningInterior::Harmonic;
  refresh_flattening_data(ha, hb, report);
  const int flips_a = count_flips(ha.mesh, report.uv_a),
            flips_b = count_flips(hb.mesh, report.uv_b);
  if (flips_a || flips_b)
    throw AlgorithmError(fmt::format(
        "pants {} half {}: the flattening folds ({} and {} triangles) even with mean value "
        "weights",
        report.pants, report.half, flips_a, flips_b));
}

bool reflatten_half_patch(const HexagonPatch& ha, const HexagonPatch& hb, HalfPatchReport& report) {
  HexagonShape shape{report.corners, report.controls};
  // A side that bows inwards is made straight: a point shared onto it lies
  // inside the chord of the two mesh vertices around it and can poke past
  // the first inner vertex (a fold); on a straight or outward side it cannot.
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector2d c0 = shape.corners[k], c1 = shape.corners[(k + 1) % 6];
    const Eigen::Vector2d d = c1 - c0, outward(d.y(), -d.x());
    if ((shape.controls[k] - 0.5 * (c0 + c1)).dot(outward) < 0) shape.controls[k] = 0.5 * (c0 + c1);
  }
  auto attempt = [&](HarmonicWeights w) {
    report.uv_a = flatten(harmonic_basis(ha, w), shape);
    report.uv_b = flatten(harmonic_basis(hb, w), shape);
    report.weights_a = report.weights_b = w;
    return count_flips(ha.mesh, report.uv_a) == 0 && count_flips(hb.mesh, report.uv_b) == 0;
  };
  const bool ok = attempt(report.weights_a) || (report.weights_a != HarmonicWeights::MeanValue &&
                                                attempt(HarmonicWeights::MeanValue));
  if (!ok) return false;
  report.controls = shape.controls;
  refresh_flattening_data(ha, hb, report);
  return true;
}

void give_one_boundary(HexagonPatch& ha, HexagonPatch& hb, HalfPatchReport& report) {
  bool straight_sides = true;  // every control at its side's midpoint
  const Corners midpoints = straight_shape(report.corners).controls;
  for (int k = 0; k < 6; ++k)
    straight_sides = straight_sides && (report.controls[k] - midpoints[k]).norm() <=
                                           1e-12 * (1 + report.corners[k].norm());
  if (straight_sides) {
    report.common_boundary = "straight";
    return;
  }
  // On copies: where the shared points fold the layout, the hexagons stay as
  // they were (the arc-length corners instead would distort the map far more
  // than the chord gap: anchor / anchor_dense symmetric Dirichlet 5.0 -> 30).
  HexagonPatch shared_a = ha, shared_b = hb;
  HalfPatchReport shared = report;
  if (share_boundary_points(shared_a, shared_b) > 0 &&
      reflatten_half_patch(shared_a, shared_b, shared)) {
    ha = std::move(shared_a);
    hb = std::move(shared_b);
    report = std::move(shared);
    report.common_boundary = "shared";
    return;
  }
  HalfPatchReport straight = report;
  straight.controls = straight_shape(straight.corners).controls;
  if (is_simple_ccw(HexagonShape{straight.corners, straight.controls}) &&
      reflatten_half_patch(ha, hb, straight)) {
    straight.note = "straight sides: shared boundary points fold the curved ones";
    straight.common_boundary = "straight";
    report = std::move(straight);
  }
}

void refine_half_patch(const HexagonPatch& ha, const HexagonPatch& hb, HalfPatchReport& report) {
  report.interior = FlatteningInterior::SymmetricDirichlet;
  report.interior_a = refine_interior(ha.mesh, report.uv_a);
  report.interior_b = refine_interior(hb.mesh, report.uv_b);
  report.interior_eps_a = angle_distortion(ha.mesh, report.uv_a);
  report.interior_eps_b = angle_distortion(hb.mesh, report.uv_b);
  report.triangle_eps_a = triangle_angle_distortion(ha.mesh, report.uv_a);
  report.triangle_eps_b = triangle_angle_distortion(hb.mesh, report.uv_b);
}

std::vector<Index> boundary_loop(const HexagonPatch& hex) {
  std::vector<Index> loop;
  for (const auto& side : hex.sides) loop.insert(loop.end(), side.begin(), side.end() - 1);
  return loop;
}

double domain_overlap(const EmbeddingCertificate& a, const EmbeddingCertificate& b) {
  const double ea = a.enclosed_area, eb = b.enclosed_area;
  const double mismatch = ea > 0 && eb > 0 ? std::abs(ea - eb) / std::max(ea, eb) : 1.0;
  return std::max({a.overlap, b.overlap, mismatch});
}

void certify_half_patch(const HexagonPatch& ha, const HexagonPatch& hb, HalfPatchReport& report) {
  report.boundary_a = boundary_loop(ha);
  report.boundary_b = boundary_loop(hb);
  report.certificate_a = certify_embedding(ha.mesh, report.uv_a, report.boundary_a);
  report.certificate_b = certify_embedding(hb.mesh, report.uv_b, report.boundary_b);
  report.domain_overlap = domain_overlap(report.certificate_a, report.certificate_b);
}

void compose_on_hexagon(const HexagonPatch& from, const std::vector<Eigen::Vector2d>& uv_from,
                        const HexagonPatch& to, const std::vector<Eigen::Vector2d>& uv_to,
                        Index limit, const std::vector<int>& skip,
                        std::vector<Eigen::Vector3d>& image) {
  const TriangleLocator locator(uv_to, to.mesh.triangles());
  for (Index v = 0; v < from.mesh.n_vertices(); ++v) {
    const Index d = from.to_dec[v];
    if (d == mesh::kInvalid || d >= limit || skip[d] >= 0) continue;
    const LocatedPoint p = locator.closest(uv_from[v]);
    image[d] = position_at(to.mesh, p.at);
  }
}

}  // namespace tailor::map
