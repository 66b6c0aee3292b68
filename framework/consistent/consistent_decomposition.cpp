// Consistent initial decompositions (see consistent_decomposition.h).
#include "framework/consistent/consistent_decomposition.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <set>

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "framework/consistent/loop_matching.h"
#include "framework/consistent/surgery.h"
#include "framework/core/error.h"
#include "framework/io/json_file.h"
#include "framework/mesh/edge_refinement.h"
#include "framework/mesh/polyline.h"
#include "framework/topology/topology.h"

namespace tailor::consistent {
namespace {

std::vector<Eigen::Vector3d> points_of(const std::vector<Index>& loop,
                                       const std::vector<Eigen::Vector3d>& positions,
                                       const Similarity& map) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(loop.size());
  for (Index v : loop) out.push_back(map.apply(positions[v]));
  return out;
}

std::vector<std::vector<Eigen::Vector3d>> points_of(const std::vector<std::vector<Index>>& loops,
                                                    const std::vector<Eigen::Vector3d>& positions,
                                                    const Similarity& map) {
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (const auto& l : loops) out.push_back(points_of(l, positions, map));
  return out;
}

// How much a criterion's edge weights per unit length vary over a mesh: the
// ratio of their 95th to their 5th percentile over (up to) 20'000 edges, in
// 1..100; 1 for plain lengths. Guides scale their factors by it
// (pd::ArcGuide::strength): with the minima rule's fields (floor 0.05) a
// crease off the guide is otherwise up to 20 times cheaper than the guide's
// own route, and a cut loop beside a neck passed it on the other side.
double weight_spread(const mesh::TriangleMesh& m, const criteria::Criterion& criterion) {
  const criteria::VertexFields fields = criterion.vertex_fields(m);
  std::vector<double> ratio;
  const Index step = std::max<Index>(1, m.n_faces() / 20000);
  for (Index f = 0; f < m.n_faces(); f += step) {
    const auto& t = m.triangle(f);
    const double len = (m.position(t[0]) - m.position(t[1])).norm();
    if (!(len > 0)) continue;
    const double w = criterion.weight(m.positions(), fields, t[0], t[1]) / len;
    if (std::isfinite(w) && w > 0) ratio.push_back(w);
  }
  if (ratio.size() < 20) return 1.0;
  auto at = [&](double q) {
    const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(ratio.size() - 1));
    std::nth_element(ratio.begin(), ratio.begin() + k, ratio.end());
    return ratio[k];
  };
  const double lo = at(0.05), hi = at(0.95);
  return lo > 0 ? std::clamp(hi / lo, 1.0, 100.0) : 1.0;
}

// Resolution matching (ConsistentOptions::match_resolution): every surface
// whose mean edge, relative to its diagonal, is over twice the finest one's
// is bisected down to 1.5 times that (clamped to 1/150..1/30 of its
// diagonal); work[k] then points at refined[k]. Returns the splits per surface.
std::vector<int> refine_coarse_surfaces(std::vector<const mesh::TriangleMesh*>& work,
                                        std::vector<mesh::TriangleMesh>& refined) {
  const int n = static_cast<int>(work.size());
  std::vector<double> diagonal(n), relative(n);
  tbb::parallel_for(0, n, [&](int k) {
    diagonal[k] = mesh::bounding_box_diagonal(*work[k]);
    relative[k] = mesh::mean_edge_length(*work[k]) / diagonal[k];
  });
  const double finest = *std::min_element(relative.begin(), relative.end());
  const double target = std::clamp(1.5 * finest, 1.0 / 150, 1.0 / 30);
  Index largest = 0;
  for (int k = 0; k < n; ++k) largest = std::max(largest, work[k]->n_vertices());
  std::vector<int> splits(n, 0);
  tbb::parallel_for(0, n, [&](int k) {
    // A few long edges of a fine mesh are left: refining them measurably
    // changed nothing for the better on fertility / fertility_10k.
    if (!(relative[k] > 2 * finest)) return;
    refined[k] = *work[k];
    splits[k] = mesh::split_long_edges(refined[k], target * diagonal[k],
                                       std::max<Index>(4 * largest, 50000))
                    .splits;
  });
  for (int k = 0; k < n; ++k)
    if (splits[k] > 0) work[k] = &refined[k];
  return splits;
}

nlohmann::json loops_json(const std::vector<std::vector<Index>>& loops) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& l : loops) a.push_back(l);
  return a;
}

}  // namespace

ArcGuideMode parse_arc_guide(const std::string& name) {
  if (name == "auto") return ArcGuideMode::Auto;
  if (name == "always") return ArcGuideMode::Always;
  if (name == "never") return ArcGuideMode::Never;
  throw InvalidInput(fmt::format("unknown arc guide mode '{}' (auto, always or never)", name));
}

std::string to_string(ArcGuideMode m) {
  switch (m) {
    case ArcGuideMode::Auto:
      return "auto";
    case ArcGuideMode::Always:
      return "always";
    case ArcGuideMode::Never:
      return "never";
  }
  return "auto";
}

pd::ArcGuide GuideFrame::carry(const std::vector<Eigen::Vector3d>& points) const {
  pd::ArcGuide guide;
  guide.width = width;
  guide.strength = strength;
  guide.points.reserve(points.size());
  for (const Eigen::Vector3d& p : points) guide.points.push_back(to_surface.apply(p));
  return guide;
}

std::function<pd::ArcGuide(int, const std::vector<Eigen::Vector3d>&)> move_guides(
    const ConsistentResult& result) {
  return [frames = result.guide_frames](int surface, const std::vector<Eigen::Vector3d>& route) {
    if (surface <= 0 || surface >= static_cast<int>(frames.size()) || !frames[surface] ||
        route.size() < 2)
      return pd::ArcGuide{};
    return frames[surface]->carry(route);
  };
}

LoopTransfer parse_loop_transfer(const std::string& name) {
  if (name == "auto") return LoopTransfer::Auto;
  if (name == "always") return LoopTransfer::Always;
  if (name == "never") return LoopTransfer::Never;
  throw InvalidInput(fmt::format("unknown loop transfer '{}' (known: auto, always, never)", name));
}

std::string to_string(LoopTransfer t) {
  switch (t) {
    case LoopTransfer::Auto:
      return "auto";
    case LoopTransfer::Always:
      return "always";
    case LoopTransfer::Never:
      return "never";
  }
  return "unknown";
}

bool ConsistentOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!initial.is_valid(why)) return false;
  if (!alignment.is_valid(why)) return false;
  if (!given_loops.empty()) {
    std::size_t with = 0;
    for (const auto& l : given_loops) with += !l.empty();
    if (with != 0 && with != given_loops.size())
      return fail("loops were given for some surfaces but not all: give a loops file per surface");
  }
  if (!initial.given_loops.empty())
    return fail("per-surface loops go in ConsistentOptions::given_loops");
  if (correspondence && correspondence->surfaces.empty() && correspondence->landmarks.empty())
    return fail("the correspondence gives neither loops (surfaces) nor landmarks");
  if (!(min_agreement >= 0 && min_agreement <= 1))
    return fail("the minimum direction agreement must be in [0, 1]");
  if (!(max_distance_in_sizes > 0)) return fail("the maximum loop distance must be positive");
  return true;
}

nlohmann::json Correspondence::to_json(const std::vector<std::string>& surface_names) const {
  nlohmann::json j;
  j["schema"] = "tailor-correspondence";
  j["schema_version"] = 1;
  j["mode"] = mode;
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& [a, b] : pairing) pairs.push_back({a, b});
  j["pairing"] = pairs;
  j["warnings"] = warnings;
  if (!landmarks.empty()) {
    nlohmann::json all = nlohmann::json::array();
    for (const auto& per_surface : landmarks) {
      nlohmann::json pts = nlohmann::json::array();
      for (const SurgeryPoint& p : per_surface) pts.push_back(point_to_json(p));
      all.push_back(pts);
    }
    j["landmarks"] = all;
  }
  nlohmann::json surfs = nlohmann::json::array();
  for (std::size_t k = 0; k < surfaces.size(); ++k) {
    const SurfaceCorrespondence& s = surfaces[k];
    nlohmann::json e;
    e["surface"] = k < surface_names.size() ? surface_names[k] : std::to_string(k);
    // Every initial boundary with its id in W, the loop and its orientation.
    nlohmann::json initial = nlohmann::json::array();
    for (std::size_t i = 0; i < s.cut_loops.size(); ++i)
      for (int side : {+1, -1})
        initial.push_back({{"id", 2 * i + (side > 0 ? 0 : 1)},
                           {"kind", "cut_loop_side"},
                           {"loop", i},
                           {"side", side}});
    for (std::size_t b = 0; b < s.boundary_loops.size(); ++b)
      initial.push_back(
          {{"id", 2 * s.cut_loops.size() + b}, {"kind", "boundary"}, {"boundary", b}});
    e["initial_boundaries"] = initial;
    e["cut_loops"] = loops_json(s.cut_loops);
    e["boundary_loops"] = loops_json(s.boundary_loops);
    e["to_first"] = {
        {"scale", s.to_first.scale},
        {"rotation",
         {s.to_first.rotation(0, 0), s.to_first.rotation(0, 1), s.to_first.rotation(0, 2),
          s.to_first.rotation(1, 0), s.to_first.rotation(1, 1), s.to_first.rotation(1, 2),
          s.to_first.rotation(2, 0), s.to_first.rotation(2, 1), s.to_first.rotation(2, 2)}},
        {"translation",
         {s.to_first.translation.x(), s.to_first.translation.y(), s.to_first.translation.z()}}};
    e["alignment"] = s.alignment;
    e["chamfer"] = s.chamfer;
    e["runner_up_chamfer"] = s.runner_up_chamfer;
    e["loop_centroid_distance"] = s.loop_distance;
    e["loop_direction_agreement"] = s.loop_agreement;
    e["boundary_centroid_distance"] = s.boundary_distance;
    e["loops"] = s.loops;
    e["arc_guided"] = s.arc_guided;
    e["resolution_splits"] = s.resolution_splits;
    if (!s.surgery_vertices.empty() || !s.pair_cycles.empty()) {
      e["surgery_vertices"] = s.surgery_vertices;
      e["hole_boundaries"] = s.hole_boundaries;
      e["pair_cycles"] = s.pair_cycles;
    }
    if (!s.torn_loops.empty()) {
      e["torn_loops"] = loops_json(s.torn_loops);
      e["torn_pair_distance"] = s.torn_pair_distance;
    }
    surfs.push_back(e);
  }
  j["surfaces"] = surfs;
  return j;
}

Correspondence Correspondence::from_json(const nlohmann::json& j) {
  try {
    if (!j.is_object()) throw InvalidInput("a correspondence must be a JSON object");
    if (j.contains("schema") && j.at("schema") != "tailor-correspondence")
      throw InvalidInput("not a Tailor correspondence (schema is not tailor-correspondence)");
    Correspondence c;
    c.mode = "given";
    if (j.contains("pairing"))
      for (const auto& p : j.at("pairing")) {
        if (!p.is_array() || p.size() != 2)
          throw InvalidInput("correspondence: every pairing step must be [i, j]");
        const std::string what = fmt::format("correspondence: pairing step {}", c.pairing.size());
        c.pairing.push_back({io::json_index(p.at(0), io::kMaxIndexLimit, what),
                             io::json_index(p.at(1), io::kMaxIndexLimit, what)});
      }
    if (j.contains("landmarks")) {
      if (!j.at("landmarks").is_array() || j.at("landmarks").empty())
        throw InvalidInput(
            "correspondence: \"landmarks\" must be one array of points per surface (given "
            "empty, it holds nothing)");
      for (const auto& per_surface : j.at("landmarks")) {
        std::vector<SurgeryPoint> pts;
        for (const auto& p : per_surface)
          pts.push_back(point_from_json(p, fmt::format("correspondence: landmark {} of surface {}",
                                                       pts.size(), c.landmarks.size())));
        c.landmarks.push_back(std::move(pts));
      }
      for (const auto& l : c.landmarks)
        if (l.size() < 3 || l.size() != c.landmarks[0].size())
          throw InvalidInput(
              "correspondence: every surface needs the same number of landmarks, at least 3");
      if (!j.contains("surfaces")) c.mode = "automatic";
    }
    if (!j.contains("surfaces") && c.landmarks.empty())
      throw InvalidInput("correspondence: no \"surfaces\" array and no \"landmarks\"");
    if (j.contains("surfaces") && !j.at("surfaces").is_array())
      throw InvalidInput("correspondence: \"surfaces\" must be an array");
    if (j.contains("surfaces") && j.at("surfaces").empty() && c.landmarks.empty())
      throw InvalidInput(
          "correspondence: \"surfaces\" is empty and there are no landmarks: it "
          "gives nothing");
    for (const auto& e : j.contains("surfaces") ? j.at("surfaces") : nlohmann::json::array()) {
      SurfaceCorrespondence s;
      if (!e.contains("cut_loops"))
        throw InvalidInput("correspondence: a surface has no \"cut_loops\"");
      const std::string where = fmt::format("correspondence: surface {}", c.surfaces.size());
      s.cut_loops =
          io::json_index_lists(e.at("cut_loops"), io::kMaxIndexLimit, where + " cut_loops");
      if (e.contains("boundary_loops"))
        s.boundary_loops = io::json_index_lists(e.at("boundary_loops"), io::kMaxIndexLimit,
                                                where + " boundary_loops");
      c.surfaces.push_back(std::move(s));
    }
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(fmt::format("correspondence: {}", e.what()));
  }
}

namespace {

// The least-squares similarity taking surface k's landmarks onto surface 0's
// (Umeyama); `chamfer` is reused for the RMS landmark residual (in units of
// surface 0's RMS radius), runner-up for the alignment by principal axes is not computed.
AlignmentResult landmark_alignment(const mesh::TriangleMesh& m0, const mesh::TriangleMesh& mk,
                                   const std::vector<SurgeryPoint>& l0,
                                   const std::vector<SurgeryPoint>& lk, int k) {
  const int m = static_cast<int>(l0.size());
  Eigen::Matrix3Xd src(3, m), dst(3, m);
  for (int i = 0; i < m; ++i) {
    dst.col(i) = m0.position(snap_point(m0, l0[i], fmt::format("landmark {} of surface 0", i)));
    src.col(i) = mk.position(snap_point(mk, lk[i], fmt::format("landmark {} of surface {}", i, k)));
  }
  const Eigen::Matrix4d t = Eigen::umeyama(src, dst, true);
  AlignmentResult r;
  const Eigen::Matrix3d sr = t.block<3, 3>(0, 0);
  r.b_to_a.scale = std::cbrt(sr.determinant());
  if (!(r.b_to_a.scale > 0) || !std::isfinite(r.b_to_a.scale))
    throw InvalidInput(fmt::format(
        "the landmarks of surface {} do not determine an alignment (collinear or coincident)", k));
  r.b_to_a.rotation = sr / r.b_to_a.scale;
  r.b_to_a.translation = t.block<3, 1>(0, 3);
  const double radius = surface_frame(m0).rms_radius;
  double residual = 0;
  for (int i = 0; i < m; ++i) residual += (r.b_to_a.apply(src.col(i)) - dst.col(i)).squaredNorm();
  r.chamfer = std::sqrt(residual / m) / radius;
  r.runner_up_chamfer = std::numeric_limits<double>::infinity();
  return r;
}

}  // namespace

ConsistentResult consistent_initial_decomposition(
    const std::vector<const mesh::TriangleMesh*>& meshes, const criteria::Criterion& criterion,
    const ConsistentOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput(why);
  const int n = static_cast<int>(meshes.size());
  if (n < 2) throw InvalidInput("a consistent decomposition needs at least two surfaces");
  if (!options.given_loops.empty() && static_cast<int>(options.given_loops.size()) != n)
    throw InvalidInput(
        fmt::format("{} loops files for {} surfaces", options.given_loops.size(), n));
  const bool loops_given = !options.given_loops.empty() && !options.given_loops[0].empty();
  const Correspondence* given = options.correspondence && !options.correspondence->surfaces.empty()
                                    ? &*options.correspondence
                                    : nullptr;
  const std::vector<std::vector<SurgeryPoint>>* landmarks =
      options.correspondence && !options.correspondence->landmarks.empty()
          ? &options.correspondence->landmarks
          : nullptr;
  if (landmarks && static_cast<int>(landmarks->size()) != n)
    throw InvalidInput(fmt::format(
        "the correspondence gives landmarks for {} surfaces, {} were given", landmarks->size(), n));
  if (given && static_cast<int>(given->surfaces.size()) != n)
    throw InvalidInput(fmt::format("the correspondence describes {} surfaces, {} were given",
                                   given->surfaces.size(), n));

  // Surgery first: the holes are boundaries of the surfaces decomposed.
  ConsistentResult result;
  std::vector<const mesh::TriangleMesh*> work = meshes;
  if (!options.surgery.empty()) {
    if (static_cast<int>(options.surgery.size()) != n)
      throw InvalidInput(
          fmt::format("{} surgery plans for {} surfaces", options.surgery.size(), n));
    result.surgery.resize(n);
    tbb::parallel_for(0, n, [&](int k) {
      try {
        result.surgery[k] = apply_surgery(*meshes[k], options.surgery[k]);
      } catch (const InvalidInput& e) {
        throw InvalidInput(fmt::format("surface {}: {}", k, e.what()));
      }
    });
    for (int k = 0; k < n; ++k) work[k] = &result.surgery[k].mesh;
  }
  std::vector<topology::SurfaceType> types;
  for (int k = 0; k < n; ++k) types.push_back(topology::compute_topology(*work[k]).type);

  // Different genus: a surface of genus g_min + t tears t handles, which
  // stand for the surgery pairs the lowest-genus surfaces have beyond its own
  // (handle_tearing.h). Its effective plan is its own points and pairs, then
  // both sides of every torn handle as a pair of holes.
  int g_min = types[0].genus, g_max = types[0].genus;
  for (const auto& t : types) g_min = std::min(g_min, t.genus), g_max = std::max(g_max, t.genus);
  std::vector<int> tear_count(n);  // handles surface k tears
  for (int k = 0; k < n; ++k) tear_count[k] = types[k].genus - g_min;
  auto points_of_plan = [&](int k) {
    return options.surgery.empty() ? 0 : static_cast<int>(options.surgery[k].points.size());
  };
  auto effective_pairs = [&](int k) {
    std::vector<std::pair<int, int>> pairs;
    if (!options.surgery.empty()) pairs = options.surgery[k].pairs;
    const int own = points_of_plan(k);
    for (int t = 0; t < tear_count[k]; ++t) pairs.push_back({own + 2 * t, own + 2 * t + 1});
    return pairs;
  };
  auto effective_holes = [&](int k) { return points_of_plan(k) + 2 * tear_count[k]; };
  if (g_min != g_max) {
    int low = 0, high = 0;
    for (int k = 0; k < n; ++k) {
      if (types[k].genus < types[low].genus) low = k;
      if (types[k].genus > types[high].genus) high = k;
    }
    const int missing = types[high].genus - types[low].genus;
    if (options.surgery.empty())
      throw InvalidInput(fmt::format(
          "surface {} has genus {} and surface {} genus {}: the lower-genus surface needs {} "
          "surgery pair{} standing for the missing handle{} (--surgery with one plan per surface, "
          "{{\"surfaces\": [...]}}, the pairs on surface {})",
          low, types[low].genus, high, types[high].genus, missing, missing == 1 ? "" : "s",
          missing == 1 ? "" : "s", low));
    for (int k = 1; k < n; ++k)
      if (effective_pairs(k) != effective_pairs(0) || effective_holes(k) != effective_holes(0))
        throw InvalidInput(fmt::format(
            "surface {} (genus {}, {} surgery points, {} pairs) and surface 0 (genus {}, {} "
            "points, {} pairs) do not match: a surface of genus {} + t tears t handles that "
            "stand for the last t pairs of a genus-{} surface, so it needs the same points and "
            "pairs as that surface without those last t pairs and their points",
            k, types[k].genus, points_of_plan(k), options.surgery[k].pairs.size(), types[0].genus,
            points_of_plan(0), options.surgery[0].pairs.size(), g_min, g_min));
    result.tears.resize(n);
    tbb::parallel_for(0, n, [&](int k) {
      const int tears = tear_count[k];
      if (tears == 0) return;  // stays empty: the surface is decomposed as it is
      // Each torn pair's points, from the first surface that has it as holes,
      // carried into this surface's frame.
      std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pts;
      const int own_pairs = static_cast<int>(options.surgery[k].pairs.size());
      for (int t = 0; t < tears; ++t) {
        const int q = own_pairs + t;
        int r = 0;
        while (static_cast<int>(options.surgery[r].pairs.size()) <= q) ++r;
        const Similarity r_to_k =
            landmarks
                ? landmark_alignment(*meshes[k], *meshes[r], (*landmarks)[k], (*landmarks)[r], r)
                      .b_to_a
                : align_surfaces(*work[k], *work[r], options.alignment).b_to_a;
        const auto [a, b] = options.surgery[r].pairs[q];
        const SurgeryResult& sr = result.surgery[r];
        pts.push_back({r_to_k.apply(meshes[r]->position(sr.vertex_of_point[a])),
                       r_to_k.apply(meshes[r]->position(sr.vertex_of_point[b]))});
      }
      try {
        result.tears[k] = tear_handles(*work[k], criterion, options.initial.cut_system, pts);
      } catch (const InvalidInput& e) {
        throw InvalidInput(fmt::format("surface {}: {}", k, e.what()));
      }
    });
    for (int k = 0; k < n; ++k) {
      if (result.tears[k].empty()) continue;
      work[k] = &result.tears[k].torn;
      for (const auto& [left, right] : result.tears[k].sides) {
        result.surgery[k].hole_loops.push_back(left);
        result.surgery[k].hole_loops.push_back(right);
      }
      types[k] = topology::compute_topology(*work[k]).type;
    }
  }

  // Plans with the same number of holes and the same pairs correspond hole by
  // hole (holes come last, in point order, torn sides after them). Plans of
  // different sizes are allowed without pairs, e.g. holes punched in one
  // surface to match another's own boundaries: their holes are then matched
  // like boundaries, by geometry.
  bool points_correspond = true;
  for (int k = 0; k < n && !options.surgery.empty(); ++k)
    points_correspond = points_correspond && effective_holes(k) == effective_holes(0) &&
                        effective_pairs(k) == effective_pairs(0);
  const int n_points = options.surgery.empty() || !points_correspond ? 0 : effective_holes(0);
  if (!points_correspond) {
    bool any_pairs = false;
    for (int k = 0; k < n; ++k) any_pairs = any_pairs || !options.surgery[k].pairs.empty();
    // Name the first surface whose plan differs from surface 0's (never 0 itself).
    int k = 1;
    while (k + 1 < n && effective_holes(k) == effective_holes(0) &&
           effective_pairs(k) == effective_pairs(0))
      ++k;
    if (any_pairs)
      throw InvalidInput(fmt::format(
          "surface {} has {} surgery points and {} pairs, surface 0 has {} and {}: surgery pairs "
          "need corresponding points (the same number, the same pairs) on every surface",
          k, options.surgery[k].points.size(), options.surgery[k].pairs.size(),
          options.surgery[0].points.size(), options.surgery[0].pairs.size()));
  }

  // Same topology on every surface.
  for (int k = 0; k < n; ++k)
    if (!types[k].admits_pants_decomposition())
      throw InvalidInput(
          fmt::format("surface {} is a {}: it has no pants decomposition ({})", k,
                      types[k].why_no_decomposition(),
                      n_points > 0 ? "more surgery points are needed"
                                   : "surgery points (--surgery) would make it decomposable"));
  for (int k = 1; k < n; ++k)
    if (types[k].genus != types[0].genus || types[k].boundaries != types[0].boundaries)
      throw InvalidInput(fmt::format(
          "surface {} has {} boundaries and surface 0 {}: a consistent decomposition needs the "
          "same number: surface {} would need {} more: give both surfaces surgery points so that "
          "their boundary counts agree",
          k, types[k].boundaries, types[0].boundaries,
          types[k].boundaries < types[0].boundaries ? k : 0,
          std::abs(types[k].boundaries - types[0].boundaries)));
  const int g = types[0].genus, b = types[0].boundaries;

  // Coarse surfaces are refined to the finest one's resolution first (see
  // ConsistentOptions::match_resolution); the input's vertices keep their
  // ids, and the topology is unchanged. Torn surfaces (different genus) are not.
  std::vector<mesh::TriangleMesh> refined(n);
  std::vector<Index> unrefined_vertices(n);
  for (int k = 0; k < n; ++k) unrefined_vertices[k] = work[k]->n_vertices();
  result.resolution_splits = options.match_resolution && result.tears.empty()
                                 ? refine_coarse_surfaces(work, refined)
                                 : std::vector<int>(n, 0);

  // Per surface: its criterion weights' spread, the strength of its guides.
  std::vector<double> spread(n, 1.0);
  tbb::parallel_for(1, n, [&](int k) { spread[k] = weight_spread(*work[k], criterion); });

  // Phase 1: cut systems (given or computed), in parallel over surfaces.
  std::vector<std::unique_ptr<pd::InitialDecomposer>> dec(n);
  tbb::parallel_for(0, n, [&](int k) {
    pd::InitialDecompositionOptions o = options.initial;
    if (given) {
      o.given_loops = given->surfaces[k].cut_loops;
      o.loops_given = true;  // "cut_loops": [] on a surface of genus > 0 is refused
    } else if (loops_given)
      o.given_loops = options.given_loops[k];
    if (k > 0) o.progress = nullptr;  // surface 0 speaks for all
    dec[k] = std::make_unique<pd::InitialDecomposer>(*work[k], criterion, o);
    try {
      dec[k]->compute_cut_system();
    } catch (const InvalidInput& e) {
      throw InvalidInput(fmt::format("surface {}: {}", k, e.what()));
    }
  });

  // Phase 1b: correspondence of the initial boundaries. Surgery holes come
  // last, in point order, on every surface; the original boundaries before
  // them are matched.
  // Surface k's boundaries with the holes last (identity without surgery holes).
  auto holes_last = [&](int k) {
    if (n_points > 0)
      return holes_last_order(dec[k]->boundary_loops(), result.surgery[k].hole_loops);
    std::vector<int> order(dec[k]->boundary_loops().size());
    for (std::size_t j = 0; j < order.size(); ++j) order[j] = static_cast<int>(j);
    return order;
  };
  Correspondence& corr = result.correspondence;
  corr.mode = given || loops_given ? "given" : "automatic";
  corr.surfaces.resize(n);
  for (int k = 0; k < n; ++k) corr.surfaces[k].resolution_splits = result.resolution_splits[k];
  if (landmarks) corr.landmarks = *landmarks;
  std::vector<AlignmentResult> align(n);
  // Automatic: align, match the surfaces' own loops, and where a pair is
  // doubtful (or always, by option) trace surface k's loops along surface 0's.
  std::vector<char> transferred(n, 0);
  std::vector<std::string> transfer_failure(n);
  // Surgery points correspond by their order: on a symmetric surface they
  // decide which copy aligns (plans of different sizes say nothing).
  auto point_hints = [&](int k) {
    PointHints hints;
    if (options.surgery.empty()) return hints;
    const auto& p0 = result.surgery[0].vertex_of_point;
    const auto& pk = result.surgery[k].vertex_of_point;
    if (p0.size() != pk.size()) return hints;
    for (std::size_t i = 0; i < p0.size(); ++i)
      hints.emplace_back(meshes[0]->position(p0[i]), meshes[k]->position(pk[i]));
    return hints;
  };
  if (!given)
    tbb::parallel_for(1, n, [&](int k) {
      if (landmarks) {
        align[k] = landmark_alignment(*meshes[0], *meshes[k], (*landmarks)[0], (*landmarks)[k], k);
        align[k].radius_a = surface_frame(*work[0]).rms_radius;
      } else {
        align[k] = align_surfaces(*work[0], *work[k], options.alignment, point_hints(k));
      }
      if (loops_given || g == 0 || options.loop_transfer == LoopTransfer::Never) return;
      const Similarity to_k = align[k].b_to_a.inverse();
      const auto& p0 = dec[0]->positions();
      bool transfer = options.loop_transfer == LoopTransfer::Always;
      // Auto traces loops only under a good alignment: guides carried over
      // by a poor one lie in other places (3holes / genus3, Chamfer 0.19:
      // traced loops gave cycles 0.4-4.5 times as long as their partners
      // and a map with 7 / 23 flipped triangles; the matched own loops 0 / 0).
      const bool well_aligned =
          landmarks != nullptr || align[k].chamfer <= options.loop_transfer_max_chamfer;
      if (!transfer && well_aligned) {
        const LoopMatch m =
            match_loops(points_of(dec[0]->cut_loops(), p0, Similarity{}),
                        points_of(dec[k]->cut_loops(), dec[k]->positions(), align[k].b_to_a),
                        align[k].radius_a);
        for (int i = 0; i < g; ++i) {
          const double size =
              mesh::closed_polyline_length(points_of(dec[0]->cut_loops()[i], p0, Similarity{})) /
              (2 * std::numbers::pi) / align[k].radius_a;
          if (m.direction_agreement[i] < options.min_agreement ||
              m.centroid_distance[i] > options.max_distance_in_sizes * size)
            transfer = true;
        }
      }
      if (!transfer) return;
      pd::InitialDecompositionOptions o = options.initial;
      o.progress = nullptr;
      o.cut_system.guide_strength = spread[k];
      for (const auto& loop : dec[0]->cut_loops())
        o.cut_system.guides.push_back(points_of(loop, p0, to_k));
      auto guided = std::make_unique<pd::InitialDecomposer>(*work[k], criterion, o);
      try {
        guided->compute_cut_system();
      } catch (const AlgorithmError& e) {
        if (options.loop_transfer == LoopTransfer::Always)
          throw TracingError(
              fmt::format("surface {}: cannot trace loops along surface 0's ({}); give the loops "
                          "(--loops) or a correspondence",
                          k, e.what()));
        transfer_failure[k] = e.what();  // keep the surface's own, matched loops
        return;
      }
      dec[k] = std::move(guided);
      transferred[k] = 1;
    });
  const double unit = given ? 1.0 : align[1].radius_a;
  if (given && !given->surfaces[0].boundary_loops.empty()) {
    const auto& want = given->surfaces[0].boundary_loops;
    if (static_cast<int>(want.size()) != b)
      throw InvalidInput(
          fmt::format("the correspondence lists {} boundary loops for surface 0, which has {}",
                      want.size(), b));
    std::vector<int> order(b), ident(g);
    for (int j = 0; j < b; ++j) {
      order[j] = find_same_loop(dec[0]->boundary_loops(), want[j]);
      if (order[j] < 0)
        throw InvalidInput(fmt::format(
            "the correspondence's boundary loop {} of surface 0 is not a boundary of it", j));
    }
    for (int i = 0; i < g; ++i) ident[i] = i;
    dec[0]->reorder_initial_boundaries(ident, std::vector<bool>(g, false), order);
  }
  if (n_points > 0 && !given) {
    const std::vector<int> order = holes_last(0);
    std::vector<int> ident(g);
    for (int i = 0; i < g; ++i) ident[i] = i;
    dec[0]->reorder_initial_boundaries(ident, std::vector<bool>(g, false), order);
  }
  for (int k = 1; k < n; ++k) {
    SurfaceCorrespondence& s = corr.surfaces[k];
    s.loops = given || loops_given ? "given" : transferred[k] ? "transferred" : "matched";
    if (!transfer_failure[k].empty())
      corr.warnings.push_back(fmt::format(
          "surface {}: its own cut loops match surface 0's badly, but tracing them along surface "
          "0's failed ({}); the matched loops are used: check the correspondence or give one",
          k, transfer_failure[k]));
    std::vector<int> loop_order(g), boundary_order(b);
    std::vector<bool> reverse(g, false);
    for (int i = 0; i < g; ++i) loop_order[i] = i;
    for (int j = 0; j < b; ++j) boundary_order[j] = j;
    if (given) {
      const auto& want = given->surfaces[k].boundary_loops;
      if (!want.empty() && static_cast<int>(want.size()) != b)
        throw InvalidInput(
            fmt::format("the correspondence lists {} boundary loops for surface {}, "
                        "which has {}",
                        want.size(), k, b));
      for (int j = 0; j < b && !want.empty(); ++j) {
        boundary_order[j] = find_same_loop(dec[k]->boundary_loops(), want[j]);
        if (boundary_order[j] < 0)
          throw InvalidInput(fmt::format(
              "the correspondence's boundary loop {} of surface {} is not a boundary of it", j, k));
      }
    } else {
      s.to_first = align[k].b_to_a;
      if (landmarks) s.alignment = "landmarks";
      s.chamfer = align[k].chamfer;
      s.runner_up_chamfer = align[k].runner_up_chamfer;
      if (!landmarks && point_hints(k).empty() &&
          align[k].runner_up_chamfer < 1.25 * align[k].chamfer)
        corr.warnings.push_back(fmt::format(
            "surface {}: alignment is ambiguous (Chamfer {:.4f}, next rotation {:.4f}): the "
            "surface may be symmetric; check the correspondence or give one",
            k, align[k].chamfer, align[k].runner_up_chamfer));
      const auto& pa = dec[0]->positions();
      const auto& pk = dec[k]->positions();
      const auto loops_0 = points_of(dec[0]->cut_loops(), pa, Similarity{});
      const auto loops_k = points_of(dec[k]->cut_loops(), pk, s.to_first);
      if (g > 0 && s.loops == "matched") {
        const LoopMatch lm = match_loops(loops_0, loops_k, unit);
        for (int i = 0; i < g; ++i) {
          loop_order[i] = lm.b_of_a[i];
          reverse[i] = lm.reversed[i];
          s.loop_distance.push_back(lm.centroid_distance[i]);
          s.loop_agreement.push_back(lm.direction_agreement[i]);
        }
        for (const auto& w : lm.warnings)
          corr.warnings.push_back(fmt::format("surface {}: cut loops: {}", k, w));
      } else {
        // Loop i already corresponds to loop i: only its direction is decided.
        for (int i = 0; i < g; ++i) {
          const Eigen::Vector3d a = loop_vector_area(loops_0[i]);
          const Eigen::Vector3d c = loop_vector_area(loops_k[i]);
          reverse[i] = a.dot(c) < 0;
          const double denom = a.norm() * c.norm();
          s.loop_agreement.push_back(denom > 0 ? std::abs(a.dot(c)) / denom : 0.0);
          s.loop_distance.push_back((loop_centroid(loops_0[i]) - loop_centroid(loops_k[i])).norm() /
                                    unit);
          if (s.loop_agreement.back() < kMinDirectionAgreement)
            corr.warnings.push_back(fmt::format(
                "surface {}: {} loop {} winds another way than surface 0's (|cos| {:.2f}): its "
                "direction is a guess",
                k, s.loops, i, s.loop_agreement.back()));
        }
      }
      const int b_orig = b - n_points;
      const std::vector<int> originals_k = holes_last(k);  // its first b_orig are the originals
      boundary_order = originals_k;
      if (b_orig > 0) {
        std::vector<std::vector<Index>> own_0, own_k;
        for (int j = 0; j < b_orig; ++j) {
          own_0.push_back(dec[0]->boundary_loops()[j]);  // surface 0 is already reordered
          own_k.push_back(dec[k]->boundary_loops()[originals_k[j]]);
        }
        const LoopMatch bm =
            match_loops(points_of(own_0, pa, Similarity{}), points_of(own_k, pk, s.to_first), unit);
        for (int j = 0; j < b_orig; ++j) {
          boundary_order[j] = originals_k[bm.b_of_a[j]];
          s.boundary_distance.push_back(bm.centroid_distance[j]);
          if (bm.reversed[j])
            corr.warnings.push_back(fmt::format(
                "surface {}: boundary loop {} (matched to surface 0's {}) runs the other way after "
                "alignment: the surfaces' orientations may disagree",
                k, bm.b_of_a[j], j));
        }
        for (const auto& w : bm.warnings)
          corr.warnings.push_back(fmt::format("surface {}: boundary loops: {}", k, w));
      }
    }
    dec[k]->reorder_initial_boundaries(loop_order, reverse, boundary_order);
  }
  for (int k = 0; k < n; ++k) {
    corr.surfaces[k].cut_loops = dec[k]->cut_loops();
    corr.surfaces[k].boundary_loops = dec[k]->boundary_loops();
    // Loops through vertices that refinement added cannot be given back for
    // the input mesh: say so where a user would repeat the run.
    Index largest = -1;
    for (const auto& l : corr.surfaces[k].cut_loops)
      for (Index v : l) largest = std::max(largest, v);
    if (largest >= work[k]->n_vertices())
      corr.warnings.push_back(fmt::format(
          "surface {}: its cut loops use vertices added by refinement (id {} of an input with "
          "{}): to repeat the run with this correspondence, give the output mesh of that surface "
          "instead of its input",
          k, largest, work[k]->n_vertices()));
  }

  // Phase 2: surface 0 chooses the pairs (or the correspondence gives them;
  // surgery pairs are joined first), every other surface replays them.
  try {
    if (given && !given->pairing.empty())
      corr.pairing = dec[0]->cut_pants(given->pairing);
    else
      corr.pairing =
          dec[0]->cut_pants(n_points ? surgery_pairing_prefix(g, b, n_points, effective_pairs(0))
                                     : std::vector<std::pair<int, int>>{},
                            false);
  } catch (const InvalidInput& e) {
    throw InvalidInput(fmt::format("surface 0: {}", e.what()));
  }
  // Surface 0's connecting paths, carried into the frame of every surface
  // that is aligned well enough, guide that surface's (arc_guide.h). A given
  // correspondence is aligned again the same way, so that a run repeated
  // with the correspondence it wrote gives the same decompositions.
  std::vector<std::vector<pd::ArcGuide>> guides(n), cycle_guides(n);
  result.guide_frames.assign(n, std::nullopt);
  if (options.arc_guide != ArcGuideMode::Never)
    tbb::parallel_for(1, n, [&](int k) {
      AlignmentResult a = align[k];
      if (given)
        a = landmarks
                ? landmark_alignment(*meshes[0], *meshes[k], (*landmarks)[0], (*landmarks)[k], k)
                : align_surfaces(*work[0], *work[k], options.alignment, point_hints(k));
      if (options.arc_guide == ArcGuideMode::Auto && !landmarks &&
          !(a.chamfer <= options.arc_guide_max_chamfer))
        return;
      // Width: a few of surface k's edges, plus the alignment's error.
      const mesh::TriangleMesh& mk = *work[k];
      const double radius_k = surface_frame(mk).rms_radius;
      GuideFrame frame;
      frame.to_surface = a.b_to_a.inverse();
      frame.width =
          2 * mesh::mean_edge_length(mk) + (0.03 + 2 * std::min(a.chamfer, 0.1)) * radius_k;
      frame.strength = spread[k];
      for (const auto& arc : dec[0]->arcs()) guides[k].push_back(frame.carry(arc));
      for (const auto& cycle : dec[0]->traced_cycles())
        cycle_guides[k].push_back(frame.carry(cycle));
      result.guide_frames[k] = frame;
      corr.surfaces[k].arc_guided = true;
    });
  tbb::parallel_for(1, n, [&](int k) {
    try {
      dec[k]->cut_pants(corr.pairing, true, guides[k].empty() ? nullptr : &guides[k],
                        cycle_guides[k].empty() ? nullptr : &cycle_guides[k]);
    } catch (const InvalidInput& e) {
      throw InvalidInput(fmt::format("surface {}: {}", k, e.what()));
    } catch (const AlgorithmError& e) {
      throw TracingError(
          fmt::format("surface {}: cannot trace the pairing of surface 0: {}", k, e.what()));
    }
  });

  for (int k = 0; k < n && !options.surgery.empty(); ++k) {
    SurfaceCorrespondence& s = corr.surfaces[k];
    s.surgery_vertices = result.surgery[k].vertex_of_point;
    for (const auto& hole : result.surgery[k].hole_loops)
      s.hole_boundaries.push_back(find_same_loop(dec[k]->boundary_loops(), hole));
    s.pair_cycles = surgery_pair_cycles(g, b, effective_pairs(k));
    if (!result.tears.empty()) {
      s.torn_loops = result.tears[k].loops;
      s.torn_pair_distance = result.tears[k].pair_distance;
      for (std::size_t t = 0; t < s.torn_pair_distance.size(); ++t)
        if (s.torn_pair_distance[t] > 3)
          corr.warnings.push_back(fmt::format(
              "surface {}: torn handle {} is {:.1f} loop sizes from the surgery pair it stands "
              "for: the pair may sit far from any handle; check the points or the alignment",
              k, t, s.torn_pair_distance[t]));
    }
  }
  result.stats.resize(n);
  for (int k = 0; k < n; ++k) {
    result.decompositions.push_back(dec[k]->finish(&result.stats[k]));
    // Vertices added to match the resolution count as refinement (after
    // surgery the decomposition's input is the punched mesh).
    if (result.resolution_splits[k] > 0)
      result.decompositions.back().input_vertices = unrefined_vertices[k];
  }
  for (int k = 1; k < n; ++k)
    for (std::size_t p = 0; p < result.decompositions[0].pants.size(); ++p)
      if (result.decompositions[k].pants[p].slots != result.decompositions[0].pants[p].slots)
        throw AlgorithmError(fmt::format(
            "consistent decomposition: pants {} of surface {} does not match surface 0's", p, k));
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace tailor::consistent
