// `tailor map A B --out DIR`: the cross-surface map of two surfaces (paper
// §5). Runs the consistent decomposition first (same options and outputs as
// `tailor consistent`), then maps every pair of corresponding pants through
// two common hexagons and smooths the map across the cycles. DIR gets, next
// to the consistent outputs: map_<A>_to_<B>.h5 (both directions per vertex),
// <A>_on_<B>.ply and <B>_on_<A>.ply (each mesh at its image positions) and
// metrics.json.
#include <array>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/consistent_run.h"
#include "apps/map_from.h"
#include "apps/map_output.h"
#include "apps/map_run.h"
#include "apps/run_folder.h"
#include "framework/core/error.h"
#include "framework/core/run_id.h"
#include "framework/io/atomic_file.h"
#include "framework/map/cross_map.h"
#include "framework/pd/decomposition_io.h"

namespace tailor::apps {
namespace {

namespace fs = std::filesystem;

struct MapCliOptions {
  ConsistentCliOptions consistent;
  std::string hexagon = "optimized";
  std::string interior = "auto";
  std::string anchor = "alignment";
  std::string seams = "auto";
  std::string sides = "curved";
  std::string seam_winding = "free";
  std::string from;  // an earlier consistent (or map) output folder
  int smooth_iterations = 20;
  int smooth_band = 2;
  int untangle_rounds = map::SmoothingOptions{}.untangle_rounds;
  std::string map_mesh = "auto";
  int optimizer_iterations = 50;
  int composed_iterations = map::ComposedOptions{}.max_iterations;
};

int run_map(const MapCliOptions& m, const CLI::App& app) {
  ConsistentCliOptions c = m.consistent;
  c.refuse_torn_handles = true;
  c.landmark_holes = true;
  c.run_command = "map";
  if (!m.from.empty()) {
    if (!c.inputs.empty())
      throw InvalidInput("map --from DIR takes no meshes (they are the ones DIR was made of)");
    if (c.out.empty()) c.out = m.from;
  } else if (c.out.empty()) {
    throw InvalidInput("--out is required (or --from DIR)");
  } else if (c.inputs.size() != 2) {
    throw InvalidInput(fmt::format("map takes two meshes, A and B ({} given)", c.inputs.size()));
  }
  map::CrossMapOptions options;
  options.layout = map::parse_hexagon_layout(m.hexagon);
  options.interior = map::parse_flattening_interior(m.interior);
  options.anchor = map::parse_curve_anchor(m.anchor);
  if (m.seam_winding != "free" && m.seam_winding != "match")
    throw InvalidInput(
        fmt::format("--seam-winding must be free or match, not '{}'", m.seam_winding));
  options.match_seam_winding = m.seam_winding == "match";
  // auto: the middle seams, and the shortest where their map fails.
  const bool seams_fallback = m.seams == "auto";
  try {
    options.seams = map::parse_seam_metric(seams_fallback ? "surface" : m.seams);
  } catch (const InvalidInput&) {
    throw InvalidInput(
        fmt::format("--seams must be auto, surface, shortest or disk, not '{}'", m.seams));
  }
  if (m.sides != "curved" && m.sides != "straight")
    throw InvalidInput(
        fmt::format("--hexagon-sides must be curved or straight, not '{}'", m.sides));
  options.optimizer.curved_sides = m.sides == "curved";
  options.smoothing.iterations = m.smooth_iterations;
  options.smoothing.band = m.smooth_band;
  options.smoothing.untangle_rounds = m.untangle_rounds;
  options.optimizer.max_iterations = m.optimizer_iterations;
  options.composed.max_iterations = m.composed_iterations;
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput(why);
  auto log = [&](const std::string& s) {
    if (!c.run.quiet) std::cerr << s << "\n";
  };
  options.progress = log;

  ConsistentOutputs run;
  if (m.from.empty()) {
    // The consistent stage marks the folder in progress (once its checks
    // pass, so a refused run leaves nothing); the map marks it complete last.
    run = run_consistent(c, app);
  } else {
    run = load_consistent_outputs(m.from);
    if (run.decompositions.size() != 2)
      throw InvalidInput(fmt::format("--from {}: {} surfaces; a map needs exactly two", m.from,
                                     run.decompositions.size()));
    c.inputs = run.inputs;
    if (c.out != m.from) {
      fs::create_directories(c.out);
      begin_run_folder(c.out, "map");
    } else if (const std::string id = folder_run_id(m.from); !id.empty()) {
      begin_run_folder(c.out, "map", id);  // the map joins the run of the decompositions
    }  // else an older tailor's folder: the map's files carry no run id either
    log(fmt::format("map: decompositions read from {}", m.from));
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (m.map_mesh != "auto" && m.map_mesh != "input")
    throw InvalidInput(fmt::format("--map-mesh must be auto or input, not '{}'", m.map_mesh));
  // The consistent stage's outputs are complete files (written atomically);
  // when the map fails, say that they stay and how to retry on them.
  auto failed = [&](const std::string& why) {
    return m.from.empty() ? fmt::format(
                                "map: {} (the consistent decompositions in {} are "
                                "complete; `tailor map --from {}` retries the map)",
                                why, c.out, c.out)
                          : fmt::format("map: {}", why);
  };
  std::optional<MapAttempt> attempt;
  std::string map_error;
  try {
    attempt = map_consistent_run(run, m.map_mesh, options);
  } catch (const AlgorithmError& e) {
    map_error = e.what();
  }
  if (m.from.empty())
    retry_with_other_choices(c, app, m.map_mesh, options, run, attempt, map_error, log);
  if (seams_fallback) retry_with_shortest_seams(run, m.map_mesh, options, attempt, map_error, log);
  if (!attempt) throw AlgorithmError(failed(map_error));
  const std::array<MappedMesh, 2>& mapped = attempt->mapped;
  const map::CrossMap& result = attempt->result;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& w : result.warnings) log("warning: " + w);

  MapOutputNames names = map_output_names(c.inputs[0], c.inputs[1]);
  std::array<MappedSurface, 2> surfaces;
  for (int k = 0; k < 2; ++k) {
    surfaces[k].input = c.inputs[k];
    surfaces[k].mesh = mapped[k].refined ? &mapped[k].mesh : &run.meshes[k];
    surfaces[k].input_vertices = run.meshes[k].n_vertices();
    if (mapped[k].refined) {
      surfaces[k].mesh_file =
          (fs::path(c.out) / ((k == 0 ? names.a : names.b) + "_refined.off")).string();
      log(
          fmt::format("map: {} is mapped at the resolution it was refined to ({} vertices, the "
                      "input's {} first): {}",
                      k == 0 ? names.a : names.b, mapped[k].mesh.n_vertices(),
                      run.meshes[k].n_vertices(), surfaces[k].mesh_file));
    }
  }
  options.seams = attempt->seams;  // metrics.json records the seams the kept map used
  write_map_outputs(c.out, names, surfaces, result, options, seconds);
  if (!core::current_run_id().empty()) finish_run_folder(c.out);
  const map::MapMetrics& ab = result.a_to_b.metrics;
  const map::MapMetrics& ba = result.b_to_a.metrics;
  log(fmt::format(
      "map: {:.2f} s; A->B: {} flipped, {} unmapped, symmetric Dirichlet {:.3f}, round trip "
      "{:.4f}% of the diagonal; B->A: {} flipped, {} unmapped, symmetric Dirichlet {:.3f}",
      seconds, ab.flipped, ab.unmapped, ab.symmetric_dirichlet, 100 * result.a_to_b.round_trip_mean,
      ba.flipped, ba.unmapped, ba.symmetric_dirichlet));
  log(fmt::format("wrote {}/{}, {}, {} and {}", c.out, names.map_file, names.a_on_b, names.b_on_a,
                  "metrics.json"));
  return 0;
}

}  // namespace

Runner add_map_command(CLI::App& app) {
  auto o = std::make_shared<MapCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "map", "Cross-surface map of two surfaces through consistent pants (paper §5)");
  add_consistent_options(sub, o->consistent, /*pair=*/true);
  sub->add_option("--hexagon", o->hexagon,
                  "Hexagon corner layout: regular | arc-length | optimized (Ceres, joint for both "
                  "surfaces)")
      ->capture_default_str();
  sub->add_option("--interior", o->interior,
                  "Half-patch interiors: auto (symmetric-dirichlet where a harmonic flattening "
                  "squeezes a triangle below 1e-5 of its share of the area, a protrusion, else "
                  "harmonic) | harmonic (the paper's) | symmetric-dirichlet (the harmonic map "
                  "refined by Ceres to a lower symmetric Dirichlet energy)")
      ->capture_default_str();
  sub->add_option("--from", o->from,
                  "Map the decompositions of an earlier `tailor consistent` (or `map`) output "
                  "folder instead of computing them (no meshes then; --out defaults to it)");
  sub->add_option("--curve-anchor", o->anchor,
                  "Where corresponding cycles start: alignment (best match after aligning B to "
                  "A) | seams (where both surfaces' own seams meet them) | flows (the alignment's, "
                  "each curve then turned so that B's seam ends sit where B's pants' flows put "
                  "A's)")
      ->capture_default_str();
  sub->add_option("--smooth-iterations", o->smooth_iterations,
                  "Sweeps of the smoothing across the cycles (0 = none)")
      ->capture_default_str();
  sub->add_option("--smooth-band", o->smooth_band,
                  "Rings of vertices around the cycles that the smoothing moves (0 = only "
                  "the cycles' own vertices, as in the paper)")
      ->capture_default_str();
  sub->add_option("--untangle-rounds", o->untangle_rounds,
                  "Rounds (per phase) of the foldover-free energy that untangles the flipped "
                  "triangles the smoothing leaves (0 = off: the paper's smoothing alone)")
      ->capture_default_str();
  sub->add_option("--seams", o->seams,
                  "Where the seams cut each pants into two hexagons: auto (surface, and where "
                  "that map fails, shortest, keeping the better map) | surface (along the pants' "
                  "middle: the middle streamline between two boundaries and the curves opposite "
                  "it, so a symmetric pants is cut into its mirror halves) | shortest (plain "
                  "shortest paths, each boundary halved) | disk (A's ends the paper's way: "
                  "shortest paths in a harmonic flattening of the pants onto a disk, its longest "
                  "boundary on the circle; the seams run between those ends on the surface)")
      ->capture_default_str();
  sub->add_option("--seam-winding", o->seam_winding,
                  "How B's seams wind around their pants' boundaries: free (the shortest "
                  "between their ends) | match (the shortest that winds as A's seam does, "
                  "measured over the pants' flows); metrics.json reports both surfaces' seam "
                  "twists (seam_winding) either way")
      ->capture_default_str();
  sub->add_option("--map-mesh", o->map_mesh,
                  "Which mesh of each surface the map carries: auto (the input's, or where the "
                  "consistent stage refined a coarse input, that refined mesh: the input's "
                  "vertices first, written as DIR/<name>_refined.off) | input (always the input's)")
      ->capture_default_str();
  sub->add_option("--hexagon-sides", o->sides,
                  "Optimized layout: curved (the sides are quadratic Bezier curves whose control "
                  "points Ceres optimizes too) | straight (corners only)")
      ->capture_default_str();
  sub->add_option("--hexagon-iterations", o->optimizer_iterations,
                  "Most Ceres iterations per hexagon pair (optimized layout)")
      ->capture_default_str();
  sub->add_option("--composed-iterations", o->composed_iterations,
                  "Most iterations per half-patch of the composed map's refinement: A's "
                  "flattening moved, with a step that never reaches a fold, to lower the "
                  "symmetric Dirichlet energy of the map onto B (0 = off)")
      ->capture_default_str();
  return [o, sub] { return run_map(*o, *sub); };
}

}  // namespace tailor::apps
