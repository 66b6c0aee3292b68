// A consistent run mapped, and the second tries with other loops or paths
// (see map_run.h).
#include "apps/map_run.h"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "apps/consistent_backup.h"
#include "framework/core/error.h"

namespace tailor::apps {

namespace {

MappedMesh mapped_mesh(const ConsistentOutputs& run, int k, const std::string& mode) {
  MappedMesh m;
  const bool surgery = k < static_cast<int>(run.surgery.size());
  if (mode == "input" || surgery || run.correspondence.surfaces[k].resolution_splits <= 0) return m;
  const pd::Decomposition& d = run.decompositions[k];
  m.mesh = mesh::TriangleMesh(d.positions.to_vector(), d.triangles.to_vector());
  m.refined = true;
  return m;
}

map::MapSurface surface_of(const ConsistentOutputs& run, int k, const MappedMesh& mapped) {
  map::MapSurface s;
  s.decomposition = &run.decompositions[k];
  s.input = mapped.refined ? &mapped.mesh : &run.meshes[k];
  if (k < static_cast<int>(run.surgery.size())) {
    s.input_to_decomposition = run.surgery[k].old_to_new;
    const consistent::SurfaceCorrespondence& sc = run.correspondence.surfaces[k];
    s.hole_centre.assign(run.decompositions[k].boundaries, mesh::kInvalid);
    for (std::size_t q = 0; q < sc.hole_boundaries.size(); ++q)
      s.hole_centre[sc.hole_boundaries[q]] = sc.surgery_vertices[q];
  }
  return s;
}

int defects_of(const map::CrossMap& r) {
  return r.a_to_b.metrics.flipped + r.b_to_a.metrics.flipped + r.a_to_b.metrics.unmapped +
         r.b_to_a.metrics.unmapped;
}

double worst_round_trip(const map::CrossMap& r) {
  return std::max(r.a_to_b.round_trip_mean, r.b_to_a.round_trip_mean);
}

bool fails(const map::CrossMap& r) {
  return defects_of(r) > 0 || worst_round_trip(r) > kMapRoundTripBound;
}

bool better(const map::CrossMap& x, const map::CrossMap& y) {
  return defects_of(x) < defects_of(y) ||
         (defects_of(x) == defects_of(y) && worst_round_trip(x) < worst_round_trip(y));
}

std::string summary(const map::CrossMap& r) {
  std::string s =
      fmt::format("{} / {} flipped", r.a_to_b.metrics.flipped, r.b_to_a.metrics.flipped);
  if (r.a_to_b.metrics.unmapped + r.b_to_a.metrics.unmapped > 0)
    s += fmt::format(", {} / {} unmapped", r.a_to_b.metrics.unmapped, r.b_to_a.metrics.unmapped);
  return s + fmt::format(", round trip {:.2f} / {:.2f} %", 100 * r.a_to_b.round_trip_mean,
                         100 * r.b_to_a.round_trip_mean);
}

// With the smoothing or the untangling off, flips are the user's choice:
// no second tries then.
bool second_tries_allowed(const map::CrossMapOptions& options) {
  return options.smoothing.iterations > 0 && options.smoothing.untangle_rounds > 0;
}

struct Alternative {
  std::string what, flag;
  void (*set)(ConsistentCliOptions&);
  bool traces = false;  // traces B's loops along A's (a TracingError does not hang on weights)
};

}  // namespace

MapAttempt map_consistent_run(const ConsistentOutputs& run, const std::string& map_mesh,
                              map::CrossMapOptions options) {
  MapAttempt out;
  out.mapped = {mapped_mesh(run, 0, map_mesh), mapped_mesh(run, 1, map_mesh)};
  const map::MapSurface a = surface_of(run, 0, out.mapped[0]),
                        b = surface_of(run, 1, out.mapped[1]);
  // B's seams follow A's where the consistent stage guided B (a good alignment).
  options.guide_seams = run.correspondence.surfaces[1].arc_guided;
  out.seams = options.seams;
  out.result = map::compute_cross_map(a, b, run.correspondence.surfaces[1].to_first, options);
  return out;
}

// The middle seams cut most pants better (docs/mapping.md, step 3), but not
// every one: on 3holes / genus3, whose pants do not correspond, the run its
// second tries keep has round trips of 0.35 / 1.04 % with the middle seams
// and 0.41 / 0.88 % with the shortest (1.93 / 1.66 against 1.33 / 1.73 % on
// its own loops before session 15). Tried
// after the second tries, on the run they kept: before them, cow / horse and
// a bent genus-8 chain kept the shortest seams (0.93 / 0.49 %, 0.26 / 0.31 %)
// where another consistent run with the middle seams maps better (0.88 /
// 0.47 %, 0.19 / 0.26 %), and every run was mapped twice (femur against its
// subdivision: 181 s).
void retry_with_shortest_seams(const ConsistentOutputs& run, const std::string& map_mesh,
                               const map::CrossMapOptions& options,
                               std::optional<MapAttempt>& attempt, const std::string& map_error,
                               const std::function<void(const std::string&)>& log) {
  if (options.seams != map::SeamMetric::Surface || !second_tries_allowed(options)) return;
  if (attempt && !fails(attempt->result)) return;
  const std::string first_outcome =
      attempt ? summary(attempt->result) : fmt::format("failed ({})", map_error);
  log("map: with the seams along the pants' middle the map " +
      (attempt ? "has " + first_outcome : first_outcome) +
      ": mapping again with the shortest seams");
  map::CrossMapOptions shortest = options;
  shortest.seams = map::SeamMetric::Shortest;
  std::string second_outcome;
  bool keep_second = false;
  std::optional<MapAttempt> second;
  try {
    second = map_consistent_run(run, map_mesh, shortest);
    second_outcome = summary(second->result);
    keep_second = !attempt || better(second->result, attempt->result);
  } catch (const AlgorithmError& e) {
    if (!attempt) return;  // neither maps: the caller reports the first error
    second_outcome = fmt::format("failed ({})", e.what());
  }
  if (keep_second) {
    // The notes of the second tries stay with the run they describe.
    if (attempt) second->result.notes = attempt->result.notes;
    attempt = std::move(second);
  }
  const std::string note = fmt::format(
      "seams along the pants' middle: {}; shortest seams (--seams shortest): {}; kept: {}",
      first_outcome, second_outcome, keep_second ? "shortest seams" : "seams along the middle");
  attempt->result.notes.push_back(note);
  log("map: " + note);
}

// Measured: chains of 4-6 tori (3K-8K vertices) against copies bent by 90
// degrees and tapered by 30 % (Chamfer 0.067-0.075) mapped with 24-149
// flipped triangles on their own loops; traced loops fixed the genus-4 and
// genus-5 ones (0 / 0, round trips at most 0.08 %), guided paths the genus-6
// one, where tracing fails (0 / 0, 0.25 / 0.20 %). Under a good alignment
// too: with --criterion symmetry two resolutions of one genus-2 chain
// (Chamfer 0.002) got matched meridians that pass the neck on opposite
// sides (another isotopy class, 226 / 333 flipped, 11 % round trip);
// traced, 0 / 0 and 0.04 / 0.03 %. 3holes / genus3 (Chamfer 0.19): its own
// loops 1.79 / 1.60 %, traced 0 / 24 flipped, guided 15 / 0; traced with B
// weighted twice 0 / 0, 0.35 / 1.04 % (kept).
void retry_with_other_choices(const ConsistentCliOptions& c, const CLI::App& app,
                              const std::string& map_mesh, const map::CrossMapOptions& options,
                              ConsistentOutputs& run, std::optional<MapAttempt>& attempt,
                              const std::string& map_error,
                              const std::function<void(const std::string&)>& log) {
  if (!c.correspondence_file.empty() || !c.loops_files.empty() ||
      run.correspondence.surfaces.size() != 2)
    return;
  if (!second_tries_allowed(options)) return;
  auto still_fails = [&] { return !attempt || fails(attempt->result); };
  if (!still_fails()) return;
  const consistent::SurfaceCorrespondence& sc = run.correspondence.surfaces[1];
  std::vector<Alternative> alternatives;
  // Without cut loops (genus 0: surgery holes only) the loop choices change
  // nothing (human_man / cow ran the same consistent stage and map 3 times).
  const bool has_loops = !sc.cut_loops.empty();
  if (has_loops && c.loop_transfer == "auto" && sc.loops == "matched")
    alternatives.push_back({"B's cut loops traced along A's", "--loop-transfer always",
                            [](ConsistentCliOptions& o) { o.loop_transfer = "always"; }, true});
  if (has_loops && c.loop_transfer == "auto" && sc.loops == "transferred")
    alternatives.push_back({"B's own cut loops, matched to A's", "--loop-transfer never",
                            [](ConsistentCliOptions& o) { o.loop_transfer = "never"; }});
  if (c.arc_guide == "auto" && !sc.arc_guided)
    alternatives.push_back({"B's connecting paths guided by A's", "--arc-guide always",
                            [](ConsistentCliOptions& o) { o.arc_guide = "always"; }});
  // Traced loops start where A's are; with B's cost counted twice the joint
  // search moves them on to where B's own geometry wants them. 3holes /
  // genus3 (equal weights: 0 / 24 flipped) maps fold-free at 0.35 / 1.04 %,
  // then, with the shortest seams, 0.41 / 0.88 %.
  if (has_loops && c.loop_transfer == "auto" && sc.loops == "matched" && c.weights.empty())
    alternatives.push_back({"B's cut loops traced along A's, B's cost weighted twice",
                            "--loop-transfer always --weights 1 2",
                            [](ConsistentCliOptions& o) {
                              o.loop_transfer = "always";
                              o.weights = {1.0, 2.0};
                            },
                            true});
  if (alternatives.empty()) return;
  const std::string first_choice = fmt::format(
      "B's cut loops {}, {}", sc.loops,
      sc.arc_guided ? "its connecting paths guided by A's" : "its own connecting paths");
  const std::string first_outcome =
      attempt ? summary(attempt->result) : fmt::format("failed ({})", map_error);
  std::vector<std::string> tried = {first_choice + ": " + first_outcome};
  log(fmt::format(
      "map: with {} (alignment Chamfer {:.3f}) the map {}: running the consistent stage again "
      "with other loops or paths",
      first_choice, sc.chamfer, attempt ? "has " + first_outcome : first_outcome));
  // The first run's files, set aside; the backups' constructors are the only
  // steps that throw (a rename or copy that fails), and each leaves the
  // files it was given in place.
  std::optional<ConsistentBackup> first_files;
  try {
    first_files.emplace(c, run, ".first");
  } catch (const std::filesystem::filesystem_error& e) {
    tried.push_back(fmt::format("stopped: {}", e.what()));
  }
  int best = -1;  // -1: the first run
  bool tracing_failed = false;
  // The cycles of every run mapped so far (the first one's first): a run
  // that ends in the same decompositions gives the same map.
  std::vector<std::pair<std::string, std::vector<std::vector<std::vector<pd::Index>>>>> mapped;
  auto cycles_of = [](const ConsistentOutputs& r) {
    std::vector<std::vector<std::vector<pd::Index>>> cycles;
    for (const pd::Decomposition& d : r.decompositions) cycles.push_back(d.cycles);
    return cycles;
  };
  mapped.emplace_back("the first run", cycles_of(run));
  for (int i = 0; first_files && i < static_cast<int>(alternatives.size()) && still_fails(); ++i) {
    const Alternative& alt = alternatives[i];
    if (alt.traces && tracing_failed) {
      tried.push_back(fmt::format("{} ({}): not tried (tracing failed above)", alt.what, alt.flag));
      log("map: " + tried.back());
      continue;
    }
    // The best alternative so far is on disk: set it aside while this one runs.
    std::optional<ConsistentBackup> best_files;
    if (best >= 0) {
      try {
        best_files.emplace(c, run, ".best");
      } catch (const std::filesystem::filesystem_error& e) {
        tried.push_back(fmt::format("stopped: {}", e.what()));
        break;  // the best run's files stay on disk, as `run`
      }
    }
    std::string outcome;
    bool kept = false;
    try {
      ConsistentCliOptions o = c;
      alt.set(o);
      ConsistentOutputs again = run_consistent(o, app);
      const auto cycles = cycles_of(again);
      const auto same = std::find_if(mapped.begin(), mapped.end(),
                                     [&](const auto& m) { return m.second == cycles; });
      if (same != mapped.end()) {
        outcome = fmt::format("the same decompositions as {}: not mapped again", same->first);
      } else {
        mapped.emplace_back(alt.what, cycles);
        MapAttempt second = map_consistent_run(again, map_mesh, options);
        outcome = summary(second.result);
        if (!attempt || better(second.result, attempt->result)) {
          run = std::move(again);
          attempt = std::move(second);
          best = i;
          kept = true;
        }
      }
    } catch (const consistent::TracingError& e) {
      outcome = fmt::format("failed ({})", e.what());
      tracing_failed = tracing_failed || alt.traces;  // fails the same with any weights
    } catch (const std::runtime_error& e) {
      outcome = fmt::format("failed ({})", e.what());
    }
    if (best_files) {
      if (kept)
        best_files->discard();
      else
        best_files->restore();
    }
    tried.push_back(fmt::format("{} ({}): {}", alt.what, alt.flag, outcome));
    log("map: " + tried.back());
  }
  if (first_files) {
    if (best < 0)
      first_files->restore();
    else
      first_files->discard();
  }
  if (!attempt) return;  // every run's map failed: the caller reports the first error
  std::string note;
  for (const std::string& t : tried) note += t + "; ";
  note += "kept: " + (best < 0 ? first_choice : alternatives[best].what);
  attempt->result.notes.push_back(note);
  log("map: " + note);
}

}  // namespace tailor::apps
