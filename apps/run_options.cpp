// Shared options of `decompose` and `consistent` (see run_options.h).
#include "apps/run_options.h"

#include <fstream>

#include <fmt/format.h>
#include <omp.h>

#include "criteria/registry.h"
#include "framework/core/error.h"
#include "framework/io/json_file.h"
#include "search/registry.h"

namespace tailor::apps {

void add_run_options(CLI::App* sub, RunOptions& o) {
  // Choices and help come from the registries (criteria/registry.h, search/registry.h).
  sub->add_option("--criterion", o.criterion,
                  "Criterion: " + criteria::CriterionRegistry::instance().help())
      ->capture_default_str();
  sub->add_option("--criterion-config", o.criterion_config,
                  "JSON file with criterion options (alpha_m, alpha_s, symmetry_plane, "
                  "field_floor); flags override it");
  sub->add_option("--alpha-m", o.alpha_m, "Exponent of the minima-rule term of 'combined' (eq. 1)")
      ->capture_default_str();
  sub->add_option("--alpha-s", o.alpha_s, "Exponent of the symmetry term of 'combined' (eq. 1)")
      ->capture_default_str();
  sub->add_option("--symmetry-plane", o.symmetry_plane,
                  "Symmetry plane px,py,pz,nx,ny,nz (estimated from the mesh when not given)")
      ->delimiter(',')
      ->expected(6);
  sub->add_option("--search", o.search,
                  "Search strategy: " + search::StrategyRegistry::instance().help())
      ->capture_default_str();
  auto& so = o.search_options;
  sub->add_option("--max-steps", so.max_steps, "Accepted moves at most (greedy, lookahead)")
      ->capture_default_str();
  sub->add_option("--time-limit", so.time_limit, "Seconds of search at most (0 = no limit)")
      ->capture_default_str();
  sub->add_option("--lookahead-depth", so.lookahead_depth,
                  "Moves looked ahead per decision (lookahead)")
      ->capture_default_str();
  sub->add_option("--beam-width", so.beam_width, "States kept per depth (beam)")
      ->capture_default_str();
  sub->add_option("--beam-depth", so.beam_depth, "Depth limit (beam)")->capture_default_str();
  sub->add_option("--max-states", so.max_states, "States explored at most (exhaustive)")
      ->capture_default_str();
  sub->add_option("--incremental", o.incremental,
                  "Incremental search: on (moves whose pants the last move left unchanged keep "
                  "their result) | off (every move evaluated from every state; the same search, "
                  "slower)")
      ->capture_default_str();
  sub->add_option("--log", o.log_path, "Trajectory log (HDF5); default DIR/trajectory.h5");
  sub->add_flag("--no-log", o.no_log, "Do not write a trajectory log");
  sub->add_flag("--profile", o.profile,
                "Also write DIR/profile.h5: one row per kernel call (graph nodes, cut points, "
                "searches, settled nodes, route, seconds); the per-phase counters are always in "
                "decomposition.json and the log");
  sub->add_option("--kernel", o.kernel, "Shortest-path-across-a-cut kernel: fast | reference")
      ->capture_default_str();
  sub->add_option("--pairing", o.pairing,
                  "Which two boundaries Algorithm 1 joins next: nearest (smallest estimated new "
                  "cycle, balanced) | order (fixed order) | "
                  "cheapest (the pair whose new cycle is cheapest)")
      ->capture_default_str();
  sub->add_option("--pairing-candidates", o.pairing_candidates,
                  "With --pairing cheapest: nearest boundaries tried per boundary (0 = all pairs)")
      ->capture_default_str();
  sub->add_option("--cut-roots", o.cut_roots,
                  "Tree-cotree roots per cut-system cycle still to find, for up to 24 cycles per "
                  "round (0 = all vertices: exact shortest, one cycle per round, slow)")
      ->capture_default_str();
  sub->add_option("--surgery", o.surgery_file,
                  "JSON surgery points (vertex ids or xyz) and pairs: punch holes, pair them "
                  "(paper 2.5); see docs/consistent.md");
  sub->add_flag("--largest-component", o.largest_component,
                "Keep only the largest connected component");
  sub->add_flag("--reorient", o.reorient, "Fix inconsistent face orientation");
  sub->add_option("--threads", o.threads, "Worker threads (0 = all cores)")->capture_default_str();
  sub->add_flag("-q,--quiet", o.quiet, "No progress output");
}

criteria::CriterionOptions criterion_options(const RunOptions& o, const CLI::App& app) {
  criteria::CriterionOptions c;
  if (!o.criterion_config.empty())
    c = criteria::CriterionOptions::from_json(
        io::read_json_file(o.criterion_config, "criterion configuration"));
  // Flags given on the command line override the file.
  if (app.count("--alpha-m")) c.alpha_m = o.alpha_m;
  if (app.count("--alpha-s")) c.alpha_s = o.alpha_s;
  if (!o.symmetry_plane.empty()) {
    if (o.symmetry_plane.size() != 6)
      throw InvalidInput("--symmetry-plane needs six numbers: px,py,pz,nx,ny,nz");
    std::array<double, 6> p;
    std::copy(o.symmetry_plane.begin(), o.symmetry_plane.end(), p.begin());
    c.symmetry_plane = p;
  }
  std::string why;
  if (!c.is_valid(&why)) throw InvalidInput(why);
  return c;
}

search::SearchOptions search_options(const RunOptions& o) {
  search::SearchOptions s = o.search_options;
  s.kernel = pd::parse_kernel(o.kernel);
  if (o.incremental != "on" && o.incremental != "off")
    throw InvalidInput(fmt::format("--incremental must be on or off, not '{}'", o.incremental));
  s.incremental = o.incremental == "on";
  std::string why;
  if (!s.is_valid(&why)) throw InvalidInput(why);
  return s;
}

pd::InitialDecompositionOptions initial_options(const RunOptions& o) {
  pd::InitialDecompositionOptions opts;
  opts.kernel = pd::parse_kernel(o.kernel);
  opts.pairing = pd::parse_pairing(o.pairing);
  opts.pairing_candidates = o.pairing_candidates;
  opts.cut_system.roots = o.cut_roots;
  std::string why;
  if (!opts.is_valid(&why)) throw InvalidInput(why);
  return opts;
}

nlohmann::json run_config(const RunOptions& o, const criteria::Criterion& criterion,
                          const search::SearchOptions& sopts) {
  return {{"criterion", o.criterion},
          {"criterion_config", nlohmann::json::parse(criterion.config_json())},
          {"search", o.search},
          {"max_steps", sopts.max_steps},
          {"time_limit", sopts.time_limit},
          {"lookahead_depth", sopts.lookahead_depth},
          {"beam_width", sopts.beam_width},
          {"beam_depth", sopts.beam_depth},
          {"max_states", sopts.max_states},
          {"incremental", sopts.incremental},
          {"kernel", o.kernel},
          {"pairing", o.pairing},
          {"pairing_candidates", o.pairing_candidates},
          {"cut_roots", o.cut_roots},
          {"threads", o.threads},
          {"surgery", o.surgery_file},
          {"largest_component", o.largest_component},
          {"reorient", o.reorient}};
}

std::unique_ptr<tbb::global_control> limit_threads(int threads) {
  if (threads <= 0) return nullptr;
  omp_set_num_threads(threads);  // the data-parallel (OpenMP) loops follow --threads too
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               threads);
}

}  // namespace tailor::apps
