// The map pipeline of cross_map.h: curve maps, seams, hexagons, flattening,
// composition, smoothing, metrics.
#include "framework/map/cross_map.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <tuple>

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "framework/core/error.h"
#include "framework/map/curve_map.h"
#include "framework/map/edge_insertion.h"
#include "framework/map/flow_offsets.h"
#include "framework/map/harmonic.h"
#include "framework/map/pants_patch.h"
#include "framework/map/seam_twist.h"
#include "framework/map/seams.h"
#include "framework/map/triangle_locator.h"

namespace tailor::map {

bool CrossMapOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (optimizer.max_iterations < 0 || optimizer.max_iterations > 100000)
    return fail(fmt::format("hexagon optimizer iterations must be in 0..100000, not {}",
                            optimizer.max_iterations));
  if (!(optimizer.function_tolerance > 0))
    return fail("hexagon optimizer tolerance must be positive");
  if (smoothing.iterations < 0 || smoothing.iterations > 100000)
    return fail(
        fmt::format("--smooth-iterations must be in 0..100000, not {}", smoothing.iterations));
  if (smoothing.band < 0 || smoothing.band > 1000)
    return fail(fmt::format("--smooth-band must be in 0..1000, not {}", smoothing.band));
  if (!(smoothing.tolerance >= 0)) return fail("smoothing tolerance must be >= 0");
  if (smoothing.untangle_rounds < 0 || smoothing.untangle_rounds > 10000)
    return fail(
        fmt::format("--untangle-rounds must be in 0..10000, not {}", smoothing.untangle_rounds));
  if (!composed.is_valid(why)) return false;
  if (smoothing.untangle_iterations < 0 || smoothing.untangle_iterations > 100000)
    return fail("untangling iterations must be in 0..100000");
  return true;
}

CurveAnchor parse_curve_anchor(const std::string& name) {
  if (name == "seams") return CurveAnchor::Seams;
  if (name == "alignment") return CurveAnchor::Alignment;
  if (name == "flows") return CurveAnchor::Flows;
  throw InvalidInput(
      fmt::format("unknown curve anchor '{}' (choose alignment, seams or flows)", name));
}

std::string to_string(CurveAnchor anchor) {
  switch (anchor) {
    case CurveAnchor::Seams:
      return "seams";
    case CurveAnchor::Flows:
      return "flows";
    default:
      return "alignment";
  }
}

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}
const Eigen::Vector3d kNaN = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());

// A surface's decomposition mesh with its curves parameterized.
struct SurfaceData {
  mesh::TriangleMesh mesh;
  CurveSet curves;
  std::vector<CurveParameterization> params;
  std::vector<int> curve_of;  // per decomposition vertex: its curve or -1
  std::vector<int> index_on;  // ... and its index there

  static mesh::TriangleMesh mesh_of(const pd::Decomposition& dec) {
    if (dec.opposite.size() == 3 * dec.triangles.size())
      return mesh::TriangleMesh(dec.positions.to_vector(), dec.triangles.to_vector(),
                                dec.opposite.to_vector());
    return mesh::TriangleMesh(dec.positions.to_vector(), dec.triangles.to_vector());
  }

  explicit SurfaceData(const pd::Decomposition& dec) : mesh(mesh_of(dec)) {
    curves = decomposition_curves(dec, mesh);
    curve_of.assign(mesh.n_vertices(), -1);
    index_on.assign(mesh.n_vertices(), -1);
    for (int k = 0; k < static_cast<int>(curves.curves.size()); ++k) {
      std::vector<Eigen::Vector3d> pts;
      for (std::size_t i = 0; i < curves.curves[k].size(); ++i) {
        const Index v = curves.curves[k][i];
        pts.push_back(mesh.position(v));
        curve_of[v] = k;
        index_on[v] = static_cast<int>(i);
      }
      params.emplace_back(std::move(pts));
    }
  }
};

// Refines a pants until it has at least half the faces of its partner on the
// other surface. Each surface's flattening is the other's target for point
// location; a much coarser target's harmonic map is far more sheared than the
// source's, and the composed map's image triangles fold there.
void match_resolution(PantsPatch& pants, Index partner_faces) {
  for (int level = 0; level < 3 && 2 * pants.mesh.n_faces() < partner_faces; ++level)
    split_interior_edges(pants);
}

// Seams, refining the pants' interior while there are none: coarse meshes
// have pants too thin for three disjoint paths. At most 3 levels, and never
// past 200'000 faces.
template <class Find>
Seams with_refinement(PantsPatch& pants, Find&& find) {
  constexpr int kMaxLevels = 3;
  for (int level = 0;; ++level) {
    try {
      return find();
    } catch (const AlgorithmError&) {
      if (level == kMaxLevels || pants.mesh.n_faces() > 50'000) throw;
      split_interior_edges(pants);
      split_boundary_chords(pants);
    }
  }
}

// Local vertex of decomposition vertex `d` on the given slot's boundary.
Index local_on_slot(const PantsPatch& p, int slot, Index d) {
  for (Index v : p.curve_vertices[slot])
    if (p.to_dec[v] == d) return v;
  throw AlgorithmError(fmt::format("pants {}: a seam end is not on boundary {}", p.pants, slot));
}

// Images of the curve vertices by the curve maps.
void map_curves(const SurfaceData& from, const SurfaceData& to,
                const std::vector<CurveCorrespondence>& maps, bool a_to_b, Index limit,
                std::vector<Eigen::Vector3d>& image) {
  for (int k = 0; k < static_cast<int>(from.curves.curves.size()); ++k)
    for (std::size_t i = 0; i < from.curves.curves[k].size(); ++i) {
      const Index v = from.curves.curves[k][i];
      if (v >= limit) continue;
      const double t = from.params[k].param(static_cast<int>(i));
      image[v] = to.params[k].point(a_to_b ? maps[k].a_to_b(t) : maps[k].b_to_a(t));
    }
}

// The slot a corner label lies on: seam s starts on slot s, ends on s + 1.
int slot_of_label(int label) { return label % 2 == 0 ? label / 2 : (label / 2 + 1) % 3; }

// B's boundary-arc vertices placed along their hexagon sides by the curve
// maps (A's vertices by arc length, which is the same rule on A's side).
void follow_curve_maps(HexagonPatch& hb, const HexagonPatch& ha, const PantsPatch& pants_b,
                       const SurfaceData& sa, const SurfaceData& sb2,
                       const std::vector<CurveCorrespondence>& maps) {
  hb.side_fraction.assign(hb.mesh.n_vertices(), std::numeric_limits<double>::quiet_NaN());
  auto param_a_of_label = [&](int label, int k) {
    for (int i = 0; i < 6; ++i)
      if (ha.labels[i] == label) {
        const Index d = ha.to_dec[ha.corners[i]];
        return sa.params[k].param(sa.index_on[d]);
      }
    throw AlgorithmError("hexagon corner label not found");
  };
  for (int side = 0; side < 6; ++side) {
    const int l0 = hb.labels[side], l1 = hb.labels[(side + 1) % 6];
    const int slot = slot_of_label(l0);
    if (slot != slot_of_label(l1)) continue;  // a seam
    const int k = pants_b.curve[slot];
    const bool reversed = pants_b.reversed[slot];
    const double t0 = param_a_of_label(l0, k), t1 = param_a_of_label(l1, k);
    const double span = reversed ? wrap01(t0 - t1) : wrap01(t1 - t0);
    const auto& vertices = hb.sides[side];
    for (std::size_t i = 1; i + 1 < vertices.size(); ++i) {
      const Index d = hb.to_dec[vertices[i]];
      if (d == mesh::kInvalid || sb2.index_on[d] < 0) continue;
      const double t = maps[k].b_to_a(sb2.params[k].param(sb2.index_on[d]));
      const double along = reversed ? wrap01(t0 - t) : wrap01(t - t0);
      if (span > 0) hb.side_fraction[vertices[i]] = std::clamp(along / span, 0.0, 1.0);
    }
  }
}

struct InputMap {
  std::vector<Eigen::Vector3d> position;
  std::vector<SurfacePoint> on_target;
  int onto_boundary = 0;
};

// Per input vertex of the source: its image on the target's input mesh.
InputMap to_input(const MapSurface& from, const MapSurface& to,
                  const std::vector<Eigen::Vector3d>& dec_image, const TriangleLocator& target) {
  const Index n = from.input->n_vertices();
  InputMap out;
  out.position.assign(n, kNaN);
  out.on_target.assign(n, SurfacePoint{});
  for (Index v = 0; v < n; ++v) {
    Index d = from.input_to_decomposition.empty() ? v : from.input_to_decomposition[v];
    Eigen::Vector3d x = kNaN;
    if (d != mesh::kInvalid && d < static_cast<Index>(dec_image.size())) {
      x = dec_image[d];
    } else {
      // A surgery centre: onto the centre of the corresponding hole.
      for (std::size_t j = 0; j < from.hole_centre.size(); ++j) {
        if (from.hole_centre[j] != v) continue;
        if (j < to.hole_centre.size() && to.hole_centre[j] != mesh::kInvalid) {
          x = to.input->position(to.hole_centre[j]);
        } else {
          // The target has a real boundary there: the centroid of its loop.
          const auto& loop = to.decomposition->boundary_loops[j];
          x.setZero();
          for (Index u : loop) x += to.decomposition->positions[u];
          x /= static_cast<double>(loop.size());
          ++out.onto_boundary;
        }
      }
    }
    if (!x.allFinite()) continue;
    const LocatedPoint p = target.closest(x);
    out.position[v] = p.point;
    out.on_target[v] = p.at;
  }
  return out;
}

std::vector<Index> faces_of_points(const std::vector<SurfacePoint>& points) {
  std::vector<Index> f(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) f[i] = points[i].face;
  return f;
}

// The images' surface points in the faces the smoothing left them in (not
// re-located: a point on an edge re-located could land in the face across
// it, whose normal, on a crease or a thin rim, can flip a triangle that the
// smoothing left unflipped).
void set_surface_points(InputMap& m, const std::vector<Index>& faces,
                        const mesh::TriangleMesh& target) {
  for (std::size_t v = 0; v < faces.size(); ++v) {
    if (!m.position[v].allFinite() || faces[v] < 0) continue;
    const auto& t = target.triangle(faces[v]);
    m.on_target[v] = {faces[v], clamped_barycentric(m.position[v], target.position(t[0]),
                                                    target.position(t[1]), target.position(t[2]))};
  }
}

// Per source vertex: the point of the target that `back` sends to it, found
// on back's image mesh (the target's triangles at their images on the
// source), or none where that mesh does not come near the vertex.
std::vector<std::optional<LocatedPoint>> preimages(const mesh::TriangleMesh& source,
                                                   const mesh::TriangleMesh& target,
                                                   const InputMap& back) {
  std::vector<std::optional<LocatedPoint>> out(source.n_vertices());
  std::vector<std::array<Index, 3>> triangles;
  std::vector<Index> face_of;
  for (Index f = 0; f < target.n_faces(); ++f) {
    const auto& t = target.triangle(f);
    if (back.position[t[0]].allFinite() && back.position[t[1]].allFinite() &&
        back.position[t[2]].allFinite())
      triangles.push_back(t), face_of.push_back(f);
  }
  if (triangles.empty()) return out;
  const TriangleLocator image(back.position, triangles);
  const double near = 2 * mesh::mean_edge_length(source);
  for (Index v = 0; v < source.n_vertices(); ++v) {
    const LocatedPoint q = image.closest(source.position(v));
    if (!(q.distance <= near)) continue;
    const Index f = face_of[q.at.face];
    const auto& t = target.triangle(f);
    LocatedPoint p;
    p.at = {f, q.at.bary};
    p.point = q.at.bary[0] * target.position(t[0]) + q.at.bary[1] * target.position(t[1]) +
              q.at.bary[2] * target.position(t[2]);
    out[v] = p;
  }
  return out;
}

void round_trip(DirectionalMap& there, const DirectionalMap& back, const mesh::TriangleMesh& source,
                const mesh::TriangleMesh& target, const TriangleLocator& source_locator) {
  const double diag = mesh::bounding_box_diagonal(source);
  double sum = 0, worst = 0;
  int count = 0;
  for (Index v = 0; v < source.n_vertices(); ++v) {
    const SurfacePoint& p = there.on_target[v];
    if (!p.valid()) continue;
    const auto& t = target.triangle(p.face);
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    bool ok = true;
    for (int i = 0; i < 3; ++i) {
      if (!back.position[t[i]].allFinite()) ok = false;
      x += p.bary[i] * back.position[t[i]];
    }
    if (!ok) continue;
    const double e = (source_locator.closest(x).point - source.position(v)).norm() / diag;
    sum += e;
    worst = std::max(worst, e);
    ++count;
  }
  there.round_trip_mean = count ? sum / count : 0;
  there.round_trip_max = worst;
}

}  // namespace

namespace {
// --curve-anchor flows (flow_offsets.h): every curve map turned so that B's
// seam ends sit where B's pants' flows put A's (A's seam twists).
void turn_curves_by_flows(const pd::Decomposition& dec_b, const SurfaceData& sa,
                          const SurfaceData& sb, const std::vector<PantsPatch>& pants_a,
                          const std::vector<Seams>& seams_a,
                          const std::vector<std::optional<std::array<SeamTwist, 3>>>& twists_a,
                          std::vector<CurveCorrespondence>& maps, CrossMap& out) {
  const int n_pants = static_cast<int>(pants_a.size());
  const int n_curves = static_cast<int>(maps.size());
  const std::vector<PantsPatch> pants_b = extract_pants(dec_b, sb.mesh, sb.curves);
  std::vector<FlowTerms> terms(n_pants);
  tbb::parallel_for(0, n_pants, [&](int p) {
    if (!twists_a[p]) return;
    const PantsPatch& pb = pants_b[p];
    FlowTerms& t = terms[p];
    t.curve = pants_a[p].curve;  // slot s is the same curve on both surfaces
    t.wanted = *twists_a[p];
    const Index n = pb.mesh.n_vertices();
    std::array<std::vector<Index>, 3> cuts;
    for (int f = 0; f < 3; ++f) {
      std::vector<char> target(n, 0);
      for (Index v : pb.curve_vertices[(f + 1) % 3]) target[v] = 1;
      cuts[f] =
          shortest_interior_path(pb.mesh, pb.curve_vertices[f], target, std::vector<char>(n, 0));
    }
    const PantsFlows flows = pants_flows(pb, cuts);
    for (int f = 0; f < 3; ++f) {
      if (flows[f].empty()) continue;
      t.solved[f] = true;
      for (int q : {f, (f + 1) % 3}) {
        LoopFlow& loop = t.flow[f][q];
        const int k = pb.curve[q];
        for (Index v : pb.curve_vertices[q]) {
          const Index d = pb.to_dec[v];
          loop.t.push_back(sb.params[k].param(sb.index_on[d]));
          loop.psi.push_back(flows[f][v]);
        }
        loop.sort_by_t();
      }
    }
    for (int s = 0; s < 3; ++s)
      for (int e = 0; e < 2; ++e) {
        const int k = pants_a[p].curve[e == 0 ? s : (s + 1) % 3];
        const Index d = pants_a[p].to_dec[e == 0 ? seams_a[p][s].front() : seams_a[p][s].back()];
        t.end_t[s][e] = maps[k].a_to_b(sa.params[k].param(sa.index_on[d]));
      }
  });
  const std::vector<double> delta = flow_offsets(terms, n_curves);
  out.flow_energy = {flow_twist_energy(terms, std::vector<double>(n_curves, 0.0)),
                     flow_twist_energy(terms, delta)};
  for (int k = 0; k < n_curves; ++k) {
    if (delta[k] == 0) continue;
    std::vector<std::pair<double, double>> anchors = maps[k].anchors();
    for (auto& [ta, tb] : anchors) tb = wrap01(tb + delta[k]);
    maps[k] = CurveCorrespondence(anchors);
    out.curve_anchor_source[k] += fmt::format(", turned by {:.3f} (flows)", delta[k]);
  }
}
}  // namespace

CrossMap compute_cross_map(const MapSurface& a, const MapSurface& b,
                           const consistent::Similarity& b_to_a, const CrossMapOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput(why);
  const pd::Decomposition& dec_a = *a.decomposition;
  const pd::Decomposition& dec_b = *b.decomposition;
  if (dec_a.pants != dec_b.pants || dec_a.cycles.size() != dec_b.cycles.size())
    throw InvalidInput("the two decompositions are not consistent (different PD-graphs)");
  auto progress = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  CrossMap out;
  auto t0 = Clock::now();
  const SurfaceData sa(dec_a), sb(dec_b);
  const int n_curves = static_cast<int>(sa.curves.curves.size());
  std::vector<CurveCorrespondence> maps(n_curves);
  out.curve_anchor_source.assign(n_curves, "alignment");
  for (int k = 0; k < n_curves; ++k)
    maps[k] = CurveCorrespondence::rotation(best_curve_offset(
        sa.params[k], sb.params[k], [&](const Eigen::Vector3d& x) { return b_to_a.apply(x); }));

  // A's pants and free seams; B's free seams too where they anchor the
  // curve maps (--curve-anchor seams; each costs two harmonic solves).
  std::vector<PantsPatch> pants_a = extract_pants(dec_a, sa.mesh, sa.curves);
  const bool anchor_at_seams = options.anchor == CurveAnchor::Seams;
  std::vector<PantsPatch> free_b;
  if (anchor_at_seams) free_b = extract_pants(dec_b, sb.mesh, sb.curves);
  const int n_pants = static_cast<int>(pants_a.size());
  std::vector<Seams> seams_a(n_pants);
  std::vector<std::optional<std::array<SeamTwist, 3>>> twists_a(n_pants);
  const bool keep_to_middle = options.seams != SeamMetric::Shortest;
  std::vector<std::optional<Seams>> seams_free_b(n_pants);
  std::vector<Index> faces_b_of(n_pants, 0);
  for (int f : dec_b.face_patch) ++faces_b_of[f];
  tbb::parallel_for(0, anchor_at_seams ? 2 * n_pants : n_pants, [&](int task) {
    // Per pants A's seams, and with anchor_at_seams B's free seams as well.
    const int p = anchor_at_seams ? task / 2 : task;
    if (!anchor_at_seams || task % 2 == 0) {
      match_resolution(pants_a[p], faces_b_of[p]);
      split_boundary_chords(pants_a[p]);
      seams_a[p] =
          with_refinement(pants_a[p], [&] { return free_seams(pants_a[p], options.seams); });
      // The final seams between those ends by the very procedure B's seams
      // use, so that alike surfaces get alike seams (identical ones for a copy).
      std::array<std::array<Index, 2>, 3> ends;
      for (int s = 0; s < 3; ++s) ends[s] = {seams_a[p][s].front(), seams_a[p][s].back()};
      try {
        seams_a[p] = seams_between(pants_a[p], ends, nullptr, keep_to_middle);
      } catch (const AlgorithmError&) {
        // keep the free seams
      }
      // How A's seams wind, for B's to wind alike (each flow cut along a seam).
      {
        const PantsFlows flows = pants_flows(pants_a[p], seams_a[p]);
        if (!flows[0].empty() && !flows[1].empty() && !flows[2].empty()) {
          twists_a[p].emplace();
          for (int s = 0; s < 3; ++s) (*twists_a[p])[s] = seam_twist(flows, s, seams_a[p][s]);
        }
      }
    } else {
      split_boundary_chords(free_b[p]);
      try {
        seams_free_b[p] =
            free_seams(free_b[p], keep_to_middle ? SeamMetric::Surface : SeamMetric::Shortest);
      } catch (const AlgorithmError&) {
        // B's pants too thin at its resolution: the alignment anchors its curves.
      }
    }
  });
  // Curve anchors: where both surfaces' own seams meet a curve (the same
  // seam ends, by label, on A and B), if they come in the same order on both:
  // then B's seams are its own shortest seams and do not wind. Otherwise the
  // ends of one adjacent pants, else the alignment's rotation.
  if (anchor_at_seams) {
    std::vector<std::vector<std::pair<int, std::vector<std::pair<double, double>>>>> groups(
        n_curves);  // per curve: per pants, its anchors on the curve
    for (int p = 0; p < n_pants; ++p) {
      if (!seams_free_b[p]) continue;
      const Seams& sbs = *seams_free_b[p];
      std::vector<std::vector<std::pair<double, double>>> here(n_curves);
      for (int s = 0; s < 3; ++s)
        for (int e = 0; e < 2; ++e) {
          const int slot = e == 0 ? s : (s + 1) % 3;
          const int k = pants_a[p].curve[slot];
          const Index va = pants_a[p].to_dec[e == 0 ? seams_a[p][s].front() : seams_a[p][s].back()];
          const Index vb = free_b[p].to_dec[e == 0 ? sbs[s].front() : sbs[s].back()];
          here[k].push_back(
              {sa.params[k].param(sa.index_on[va]), sb.params[k].param(sb.index_on[vb])});
        }
      for (int k = 0; k < n_curves; ++k)
        if (!here[k].empty()) groups[k].push_back({p, here[k]});
    }
    for (int k = 0; k < n_curves; ++k) {
      std::vector<std::pair<double, double>> all;
      for (const auto& [p, anchors] : groups[k])
        all.insert(all.end(), anchors.begin(), anchors.end());
      if (!all.empty() && CurveCorrespondence::in_same_order(all)) {
        maps[k] = CurveCorrespondence(all);
        out.curve_anchor_source[k] = "seams";
        continue;
      }
      // Not in one order: the rotation that best fits all of them (the
      // circular mean of t_B - t_A), when they roughly agree.
      Eigen::Vector2d resultant = Eigen::Vector2d::Zero();
      for (const auto& [ta, tb] : all)
        resultant += Eigen::Vector2d(std::cos(2 * std::numbers::pi * (tb - ta)),
                                     std::sin(2 * std::numbers::pi * (tb - ta)));
      if (!all.empty() && resultant.norm() > 0.5 * static_cast<double>(all.size())) {
        maps[k] = CurveCorrespondence::rotation(
            wrap01(std::atan2(resultant.y(), resultant.x()) / (2 * std::numbers::pi)));
        out.curve_anchor_source[k] = "seams (rotation)";
      }
    }
  }
  if (options.anchor == CurveAnchor::Flows)
    turn_curves_by_flows(dec_b, sa, sb, pants_a, seams_a, twists_a, maps, out);
  for (const auto& m : maps) out.curve_anchors.push_back(m.anchors());
  {
    const double scale =
        std::sqrt(surface_area(sa.mesh.positions(), sa.mesh.triangles()) /
                  std::max(surface_area(sb.mesh.positions(), sb.mesh.triangles()), 1e-300));
    for (int k = 0; k < n_curves; ++k) {
      const double r = sa.params[k].length() / std::max(sb.params[k].length(), 1e-300) / scale;
      out.curve_length_ratio.push_back(r);
      if (k < sa.curves.n_cycles && (r > 2 || r < 0.5))
        out.warnings.push_back(fmt::format(
            "cycle {} is {:.1f} times as long on A as on B (after scaling): the decompositions' "
            "pants there do not cover corresponding regions, so the map is strongly distorted "
            "(give a correspondence, or check the consistent decomposition)",
            k, r));
    }
  }
  // Their ends carried to B by the curve maps, inserted as vertices of B.
  std::vector<EdgePoint> requests;
  for (int p = 0; p < n_pants; ++p)
    for (int s = 0; s < 3; ++s)
      for (int e = 0; e < 2; ++e) {
        const int slot = e == 0 ? s : (s + 1) % 3;
        const int k = pants_a[p].curve[slot];
        const Index d = pants_a[p].to_dec[e == 0 ? seams_a[p][s].front() : seams_a[p][s].back()];
        const double t = maps[k].a_to_b(sa.params[k].param(sa.index_on[d]));
        const auto [i, lambda] = sb.params[k].locate(t);
        const auto& curve = sb.curves.curves[k];
        requests.push_back({curve[i], curve[(i + 1) % curve.size()], lambda});
      }
  pd::Decomposition dec_b2;
  std::vector<Eigen::Vector3d> positions_b2 = dec_b.positions.to_vector();
  std::vector<std::array<Index, 3>> triangles_b2 = dec_b.triangles.to_vector();
  const EdgeInsertion inserted = insert_edge_points(positions_b2, triangles_b2, requests);
  dec_b2.positions = positions_b2;
  dec_b2.triangles = triangles_b2;
  dec_b2.pants = dec_b.pants;
  dec_b2.genus = dec_b.genus;
  dec_b2.boundaries = dec_b.boundaries;
  for (Index f : inserted.parent_face) dec_b2.face_patch.push_back(dec_b.face_patch[f]);
  for (const auto& c : dec_b.cycles) dec_b2.cycles.push_back(splice_curve(c, inserted));
  for (const auto& c : dec_b.boundary_loops)
    dec_b2.boundary_loops.push_back(splice_curve(c, inserted));
  const SurfaceData sb2(dec_b2);
  std::vector<PantsPatch> pants_b = extract_pants(dec_b2, sb2.mesh, sb2.curves);
  out.timings.push_back({"seams_a", since(t0)});
  // Guides of B's seams (options.guide_seams): A's seams in B's frame, a few
  // of B's edges plus 2 % of its diagonal wide (about the arc guides' width
  // for a good alignment).
  const consistent::Similarity a_to_b_frame = b_to_a.inverse();
  const double seam_guide_width =
      2 * mesh::mean_edge_length(sb2.mesh) + 0.02 * mesh::bounding_box_diagonal(sb2.mesh);

  t0 = Clock::now();
  std::vector<Eigen::Vector3d> image_a(dec_a.positions.size(), kNaN);
  std::vector<Eigen::Vector3d> image_b(dec_b.positions.size(), kNaN);
  map_curves(sa, sb, maps, true, sa.mesh.n_vertices(), image_a);
  map_curves(sb, sa, maps, false, sb.mesh.n_vertices(), image_b);
  out.half_patches.resize(2 * n_pants);
  out.seam_winding.resize(n_pants);
  std::mutex progress_mutex;
  int done = 0;
  // Per pants: both surfaces' hexagons, B's matched to A's (hex_b[p][j]
  // corresponds to hex_a[p][j]).
  std::vector<std::array<HexagonPatch, 2>> hex_a(n_pants), hex_b(n_pants);
  tbb::parallel_for(0, n_pants, [&](int p) {
    PantsPatch& pb = pants_b[p];
    match_resolution(pb, pants_a[p].mesh.n_faces());
    split_boundary_chords(pb);
    std::array<std::array<Index, 2>, 3> ends;
    for (int s = 0; s < 3; ++s)
      for (int e = 0; e < 2; ++e)
        ends[s][e] =
            local_on_slot(pb, e == 0 ? s : (s + 1) % 3, inserted.vertex[6 * p + 2 * s + e]);
    std::array<pd::ArcGuide, 3> guides;
    if (options.guide_seams)
      for (int s = 0; s < 3; ++s) {
        guides[s].width = seam_guide_width;
        for (Index v : seams_a[p][s])
          guides[s].points.push_back(a_to_b_frame.apply(pants_a[p].mesh.position(v)));
      }
    const Seams seams_b = with_refinement(pb, [&] {
      return seams_between(pb, ends, options.guide_seams ? &guides : nullptr, keep_to_middle,
                           twists_a[p] ? &*twists_a[p] : nullptr, &out.seam_winding[p],
                           options.match_seam_winding);
    });
    std::array<HexagonPatch, 2>& ha = hex_a[p];
    ha = slice_pants(pants_a[p], seams_a[p]);
    std::array<HexagonPatch, 2> hb = slice_pants(pb, seams_b);
    for (int j = 0; j < 2; ++j) {
      int jb = -1;
      for (int k = 0; k < 2; ++k)
        if (hb[k].labels == ha[j].labels) jb = k;
      if (jb < 0)
        throw AlgorithmError(
            fmt::format("pants {}: the hexagons of the two surfaces do not correspond", p));
      hex_b[p][j] = std::move(hb[jb]);
      for (HexagonPatch* h : {&ha[j], &hex_b[p][j]}) {
        split_boundary_chords(*h);
        h->pants_vertex.resize(h->mesh.n_vertices(), mesh::kInvalid);
      }
      follow_curve_maps(hex_b[p][j], ha[j], pb, sa, sb2, maps);
      HalfPatchReport& report = out.half_patches[2 * p + j];
      report.pants = p;
      report.half = j;
      flatten_half_patch(ha[j], hex_b[p][j], options.layout, options.optimizer, report);
      give_one_boundary(ha[j], hex_b[p][j], report);
    }
    std::lock_guard lock(progress_mutex);
    ++done;
    progress(fmt::format("map: pants {} of {} flattened", done, n_pants));
  });
  // auto: where a harmonic half-patch squeezes a protrusion, every half-patch
  // is refined. Refining only the squeezed ones left cow / horse with 2
  // flipped triangles (round trip 0.98 / 0.50 %), all of them none (0.93 /
  // 0.49 %); the Table 1 chain (smallest squeeze 1e-4) stays harmonic.
  double squeeze = 1;
  for (const HalfPatchReport& r : out.half_patches)
    squeeze = std::min({squeeze, r.squeeze_a, r.squeeze_b});
  const bool refine = options.interior == FlatteningInterior::SymmetricDirichlet ||
                      (options.interior == FlatteningInterior::Auto && squeeze < kAutoSqueeze);
  if (refine && options.interior == FlatteningInterior::Auto)
    progress(fmt::format("map: a flattening squeezes to {:.0e}: refining interiors", squeeze));
  const double composed_scale =
      std::sqrt(surface_area(sa.mesh.positions(), sa.mesh.triangles()) /
                std::max(surface_area(sb.mesh.positions(), sb.mesh.triangles()), 1e-300));
  tbb::parallel_for(0, n_pants, [&](int p) {
    for (int j = 0; j < 2; ++j) {
      HalfPatchReport& report = out.half_patches[2 * p + j];
      const HexagonPatch &ha = hex_a[p][j], &hb = hex_b[p][j];
      if (refine) refine_half_patch(ha, hb, report);
      if (options.composed.max_iterations > 0)
        report.composed = refine_composed(ha.mesh, report.uv_a, hb.mesh, report.uv_b,
                                          composed_scale, options.composed);
      certify_half_patch(ha, hb, report);
      compose_on_hexagon(ha, report.uv_a, hb, report.uv_b, sa.mesh.n_vertices(), sa.curve_of,
                         image_a);
      compose_on_hexagon(hb, report.uv_b, ha, report.uv_a,
                         static_cast<Index>(dec_b.positions.size()), sb2.curve_of, image_b);
    }
  });
  out.timings.push_back({"flatten_compose", since(t0)});
  for (const HalfPatchReport& r : out.half_patches) {
    // Where a half-patch's images cover B's half-patch far more than once,
    // they fold over or wrap: name it with its curves.
    if (!r.composed.termination.empty() &&
        (r.composed.coverage > 1.25 || r.composed.coverage < 0.8))
      out.warnings.push_back(fmt::format(
          "pants {} half {} (curves {}, {}, {}): A's images cover {:.2f} times B's half-patch (1 "
          "for a bijection): its two halves are shaped very differently (composed energy {:.3g})",
          r.pants, r.half, pants_a[r.pants].curve[0], pants_a[r.pants].curve[1],
          pants_a[r.pants].curve[2], r.composed.coverage, r.composed.final_energy));
    const double squeeze = std::min(r.squeeze_a, r.squeeze_b);
    if (r.interior == FlatteningInterior::Harmonic && squeeze < kAutoSqueeze)
      out.warnings.push_back(fmt::format(
          "pants {} half {}: the harmonic flattening squeezes a triangle to {:.0e} of its share of "
          "the area (a protrusion; round trips suffer): --interior symmetric-dirichlet spreads it",
          r.pants, r.half, squeeze));
  }

  for (int p = 0; p < n_pants && options.match_seam_winding; ++p)
    for (int s = 0; s < 3; ++s)
      if (twists_a[p] && !out.seam_winding[p].matched[s])
        out.warnings.push_back(fmt::format(
            "pants {} seam {}: no seam of B between its ends winds as A's does (twists {:.2f}, "
            "{:.2f} on A): B's is the shortest between them, and the halves may differ",
            p, s, out.seam_winding[p].wanted_own[s], out.seam_winding[p].wanted_previous[s]));

  // Onto the input meshes, then smoothing across the cycles there.
  t0 = Clock::now();
  const TriangleLocator on_a(a.input->positions(), a.input->triangles());
  const TriangleLocator on_b(b.input->positions(), b.input->triangles());
  const SurfaceNormals normals_a(a.input->positions(), a.input->triangles());
  const SurfaceNormals normals_b(b.input->positions(), b.input->triangles());
  InputMap map_a = to_input(a, b, image_a, on_b);
  InputMap map_b = to_input(b, a, image_b, on_a);
  auto metrics_of = [](const MapSurface& from, const MapSurface& to, const InputMap& m) {
    return map_metrics(from.input->positions(), from.input->triangles(), m.position,
                       faces_of_points(m.on_target), to.input->positions(), to.input->triangles());
  };
  out.a_to_b.before_smoothing = metrics_of(a, b, map_a);
  out.b_to_a.before_smoothing = metrics_of(b, a, map_b);
  auto smooth = [&](const MapSurface& from, const SurfaceData& s, InputMap& m,
                    const mesh::TriangleMesh& target_mesh, const TriangleLocator& target,
                    const SurfaceNormals& normals, double target_edge, double target_scale) {
    const mesh::TriangleMesh& input = *from.input;
    std::vector<Index> seeds;
    for (Index v = 0; v < input.n_vertices(); ++v) {
      const Index d = from.input_to_decomposition.empty() ? v : from.input_to_decomposition[v];
      if (d != mesh::kInvalid && d < static_cast<Index>(s.curve_of.size()) && s.curve_of[d] >= 0 &&
          s.curves.is_cycle(s.curve_of[d]))
        seeds.push_back(v);
    }
    std::vector<char> fixed(input.n_vertices(), 0);
    for (Index v = 0; v < input.n_vertices(); ++v) fixed[v] = input.is_boundary_vertex(v);
    // Surgery centres (landmarks among them) stay on their partners.
    for (Index c : from.hole_centre)
      if (c != mesh::kInvalid) fixed[c] = 1;
    const std::vector<char> movable = movable_band(input, seeds, fixed, options.smoothing.band);
    std::vector<Index> faces = faces_of_points(m.on_target);
    SmoothingStats stats = smooth_map(input, movable, m.position, faces, target, normals,
                                      target_edge, target_scale, options.smoothing, &fixed);
    set_surface_points(m, faces, target_mesh);
    return stats;
  };
  if (options.smoothing.iterations > 0) {
    progress("map: smoothing across the cycles");
    const double ab = std::sqrt(surface_area(a.input->positions(), a.input->triangles()) /
                                surface_area(b.input->positions(), b.input->triangles()));
    out.a_to_b.smoothing =
        smooth(a, sa, map_a, *b.input, on_b, normals_b, mesh::mean_edge_length(*b.input), ab);
    out.b_to_a.smoothing =
        smooth(b, sb, map_b, *a.input, on_a, normals_a, mesh::mean_edge_length(*a.input), 1 / ab);
    // The two directions were smoothed and untangled apart: each image goes
    // back to where the other direction's map sends it home, where that
    // keeps the map fold-free (one-ring energy at most 4 times as high).
    // genus3 / 3torus round trips 1.07 / 1.08 % -> 0.78 / 0.67 %.
    auto bring_home = [&](const MapSurface& from, const MapSurface& to, InputMap& there,
                          const InputMap& back, const TriangleLocator& target,
                          const SurfaceNormals& normals, double scale, double long_move) {
      std::vector<Index> faces = faces_of_points(there.on_target);
      long long_moves = 0;
      std::vector<std::optional<LocatedPoint>> home = preimages(*from.input, *to.input, back);
      for (Index c : from.hole_centre)
        if (c != mesh::kInvalid) home[c].reset();  // a centre stays on its partner
      const long moved =
          move_where_fold_free(*from.input, std::move(home), there.position, faces, target, normals,
                               scale, 4.0, 3, long_move, &long_moves);
      set_surface_points(there, faces, *to.input);
      return std::pair{moved, long_moves};
    };
    // A pass's long moves: over 0.05 of the target's mean edge.
    const double long_on_b = 0.05 * mesh::mean_edge_length(*b.input);
    const double long_on_a = 0.05 * mesh::mean_edge_length(*a.input);
    const long vertices = a.input->n_vertices() + b.input->n_vertices();
    for (int pass = 0; pass < options.smoothing.consistency_passes; ++pass) {
      const auto [there, there_long] =
          bring_home(a, b, map_a, map_b, on_b, normals_b, ab, long_on_b);
      const auto [back, back_long] =
          bring_home(b, a, map_b, map_a, on_a, normals_a, 1 / ab, long_on_a);
      out.a_to_b.smoothing.consistency_moves += there;
      out.b_to_a.smoothing.consistency_moves += back;
      out.a_to_b.smoothing.consistency_passes_run = out.b_to_a.smoothing.consistency_passes_run =
          pass + 1;
      if (1000 * (there_long + back_long) < vertices) break;  // fewer than 0.1 %
    }
  }
  out.timings.push_back({"smoothing", since(t0)});

  t0 = Clock::now();
  out.a_to_b.metrics = metrics_of(a, b, map_a);
  out.b_to_a.metrics = metrics_of(b, a, map_b);
  for (const auto& [name, d] : {std::pair{"A->B", &out.a_to_b}, std::pair{"B->A", &out.b_to_a}})
    if (d->metrics.flipped > 0)
      out.warnings.push_back(fmt::format(
          "{}: {} image triangle{} flipped{}", name, d->metrics.flipped,
          d->metrics.flipped == 1 ? " stays" : "s stay",
          options.smoothing.iterations == 0 || options.smoothing.untangle_rounds == 0
              ? " (smoothing or untangling is off)"
              : " (the pants of the two decompositions do not cover alike regions: check the "
                "cycles' length ratios in metrics.json, or try --criterion length)"));
  out.a_to_b.position = std::move(map_a.position);
  out.a_to_b.on_target = std::move(map_a.on_target);
  out.a_to_b.onto_boundary = map_a.onto_boundary;
  out.b_to_a.position = std::move(map_b.position);
  out.b_to_a.on_target = std::move(map_b.on_target);
  out.b_to_a.onto_boundary = map_b.onto_boundary;
  // Every surgery centre with a partner (the landmarks among them) lands
  // exactly on it: the largest distance, over the target's diagonal.
  auto centre_error = [](const MapSurface& from, const MapSurface& to, const DirectionalMap& d) {
    double worst = 0;
    int count = 0;
    const double diag = mesh::bounding_box_diagonal(*to.input);
    for (std::size_t j = 0; j < from.hole_centre.size() && j < to.hole_centre.size(); ++j) {
      const Index c = from.hole_centre[j], partner = to.hole_centre[j];
      if (c == mesh::kInvalid || partner == mesh::kInvalid) continue;
      worst = std::max(worst, (d.position[c] - to.input->position(partner)).norm() / diag);
      ++count;
    }
    return std::pair{count, worst};
  };
  std::tie(out.a_to_b.centres, out.a_to_b.centre_error) = centre_error(a, b, out.a_to_b);
  std::tie(out.b_to_a.centres, out.b_to_a.centre_error) = centre_error(b, a, out.b_to_a);
  round_trip(out.a_to_b, out.b_to_a, *a.input, *b.input, on_a);
  round_trip(out.b_to_a, out.a_to_b, *b.input, *a.input, on_b);
  out.timings.push_back({"metrics", since(t0)});
  return out;
}

nlohmann::json CrossMap::to_json() const {
  nlohmann::json j;
  auto direction = [](const DirectionalMap& d) {
    return nlohmann::json{{"metrics", d.metrics.to_json()},
                          {"before_smoothing", d.before_smoothing.to_json()},
                          {"smoothing", d.smoothing.to_json()},
                          {"round_trip_mean", d.round_trip_mean},
                          {"round_trip_max", d.round_trip_max},
                          {"centres_onto_boundary", d.onto_boundary},
                          {"centres", d.centres},
                          {"centre_error", d.centre_error}};
  };
  j["a_to_b"] = direction(a_to_b);
  j["b_to_a"] = direction(b_to_a);
  auto finite_or_null = [](double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
  };
  nlohmann::json patches = nlohmann::json::array();
  for (const HalfPatchReport& r : half_patches) {
    nlohmann::json p{{"pants", r.pants},
                     {"half", r.half},
                     {"faces_a", r.faces_a},
                     {"faces_b", r.faces_b},
                     {"weights_a", to_string(r.weights_a)},
                     {"weights_b", to_string(r.weights_b)},
                     {"layout", to_string(r.layout)},
                     {"note", r.note}};
    for (int l = 0; l < 3; ++l) {
      p["eps_a"][to_string(kAllHexagonLayouts[l])] = finite_or_null(r.eps_a[l]);
      p["eps_b"][to_string(kAllHexagonLayouts[l])] = finite_or_null(r.eps_b[l]);
    }
    if (r.optimization.iterations > 0 || !r.optimization.termination.empty())
      p["ceres"] = {{"iterations", r.optimization.iterations},
                    {"initial_cost", r.optimization.initial_cost},
                    {"final_cost", r.optimization.final_cost},
                    {"seconds", r.optimization.seconds},
                    {"termination", r.optimization.termination}};
    p["interior"] = to_string(r.interior);
    p["squeeze_a"] = r.squeeze_a;
    p["squeeze_b"] = r.squeeze_b;
    if (r.interior == FlatteningInterior::SymmetricDirichlet)
      p["interior_refinement"] = {{"a", r.interior_a.to_json()},
                                  {"b", r.interior_b.to_json()},
                                  {"eps_a", finite_or_null(r.interior_eps_a)},
                                  {"eps_b", finite_or_null(r.interior_eps_b)}};
    nlohmann::json corners = nlohmann::json::array();
    for (const auto& c : r.corners) corners.push_back({c.x(), c.y()});
    if (!r.composed.termination.empty()) p["composed"] = r.composed.to_json();
    p["domain_overlap"] = r.domain_overlap;
    p["common_boundary"] = r.common_boundary;
    p["certificate_a"] = r.certificate_a.to_json();
    p["certificate_b"] = r.certificate_b.to_json();
    p["corners"] = corners;
    nlohmann::json controls = nlohmann::json::array();
    for (const auto& q : r.controls) controls.push_back({q.x(), q.y()});
    p["controls"] = controls;
    p["sides_a"] = r.sides_a;
    p["sides_b"] = r.sides_b;
    patches.push_back(p);
  }
  j["half_patches"] = patches;
  // Per pants and seam: the twists over the seam's flow and the previous
  // flow on A and B (seam_twist.h), and whether B's seam winds as A's.
  // twist_error: B's twist less A's, wrapped to (-1/2, 1/2]: how far B's ends
  // sit from where A's flows put them (below 0.1 between remeshes of one
  // shape; near 1/2 the hexagons are turned half a boundary against each other).
  nlohmann::json winding = nlohmann::json::array();
  double worst_twist_error = 0;
  for (std::size_t p = 0; p < seam_winding.size(); ++p) {
    const SeamWinding& w = seam_winding[p];
    if (!w.used) continue;
    nlohmann::json seams = nlohmann::json::array();
    auto wrapped = [](double x) { return x - std::round(x); };
    for (int s = 0; s < 3; ++s) {
      const double e_own = wrapped(w.own[s] - w.wanted_own[s]);
      const double e_prev = wrapped(w.previous[s] - w.wanted_previous[s]);
      if (std::isfinite(e_own) && std::isfinite(e_prev))
        worst_twist_error = std::max({worst_twist_error, std::abs(e_own), std::abs(e_prev)});
      seams.push_back({{"twist_error", {finite_or_null(e_own), finite_or_null(e_prev)}}});
    }
    for (int s = 0; s < 3; ++s) {
      seams[s]["twist_a"] = {finite_or_null(w.wanted_own[s]), finite_or_null(w.wanted_previous[s])};
      seams[s]["twist_b"] = {finite_or_null(w.own[s]), finite_or_null(w.previous[s])};
      seams[s]["winding_matched"] = w.matched[s];
    }
    winding.push_back({{"pants", p}, {"seams", seams}});
  }
  j["seam_winding"] = winding;
  j["seam_twist_error_max"] = worst_twist_error;
  if (!flow_energy.empty())
    j["curve_flow_energy"] = {{"before", flow_energy[0]}, {"after", flow_energy[1]}};
  double overlap = 0;
  for (const HalfPatchReport& r : half_patches) overlap = std::max(overlap, r.domain_overlap);
  j["domain_overlap"] = overlap;
  nlohmann::json curves = nlohmann::json::array();
  for (std::size_t k = 0; k < curve_anchors.size(); ++k)
    curves.push_back({{"anchors", curve_anchors[k]},
                      {"source", curve_anchor_source[k]},
                      {"length_ratio", curve_length_ratio[k]}});
  j["curves"] = curves;
  j["warnings"] = warnings;
  j["notes"] = notes;
  nlohmann::json t = nlohmann::json::object();
  for (const auto& [name, s] : timings) t[name] = s;
  j["timings"] = t;
  return j;
}

}  // namespace tailor::map
