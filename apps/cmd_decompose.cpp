// `tailor decompose M --out DIR`: the initial pants decomposition, then a
// search over isotopy classes under a criterion; the whole trajectory goes
// to an HDF5 log and the best decomposition to DIR.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include "apps/commands.h"
#include "criteria/builtin.h"
#include "framework/core/error.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/decomposition_io.h"
#include "framework/pd/initial_decomposition.h"
#include "framework/pd/pd_graph.h"
#include "framework/pd/validate.h"
#include "framework/topology/topology.h"
#include "search/log_observer.h"
#include "search/search.h"
#include "search/sha256.h"
#include "search/trajectory_log.h"

namespace tailor::apps {
namespace {

struct DecomposeOptions {
  std::string input, out;
  std::string criterion = "length";
  std::string criterion_config;  // JSON file with CriterionOptions
  double alpha_m = 1.0, alpha_s = 1.0;
  std::vector<double> symmetry_plane;
  std::string search = "greedy";
  search::SearchOptions search_options;
  std::string log_path;
  bool no_log = false;
  std::string kernel = "fast";
  std::string pairing = "nearest";
  int pairing_candidates = 3;
  int cut_roots = 4;
  std::string loops_file;
  bool largest_component = false;
  bool reorient = false;
  int threads = 0;
  bool quiet = false;
};

criteria::CriterionOptions criterion_options(const DecomposeOptions& o, const CLI::App& app) {
  criteria::CriterionOptions c;
  if (!o.criterion_config.empty()) {
    std::ifstream in(o.criterion_config);
    if (!in)
      throw ReadError(fmt::format("{}: cannot open criterion configuration", o.criterion_config));
    try {
      c = criteria::CriterionOptions::from_json(nlohmann::json::parse(in));
    } catch (const nlohmann::json::exception& e) {
      throw ReadError(fmt::format("{}: not valid JSON ({})", o.criterion_config, e.what()));
    }
  }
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

int run_decompose(const DecomposeOptions& o, const CLI::App& app) {
  std::unique_ptr<tbb::global_control> threads;
  if (o.threads > 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    o.threads);
  auto log = [&](const std::string& s) {
    if (!o.quiet) std::cerr << s << "\n";
  };
  // Everything that can be checked before work starts is checked here.
  std::unique_ptr<search::SearchStrategy> strategy = search::make_strategy(o.search);
  search::SearchOptions sopts = o.search_options;
  sopts.kernel = pd::parse_kernel(o.kernel);
  std::string why;
  if (!sopts.is_valid(&why)) throw InvalidInput(why);
  const criteria::CriterionOptions copts = criterion_options(o, app);
  pd::InitialDecompositionOptions opts;
  opts.kernel = sopts.kernel;
  opts.pairing = pd::parse_pairing(o.pairing);
  opts.pairing_candidates = o.pairing_candidates;
  opts.cut_system.roots = o.cut_roots;
  if (!opts.is_valid(&why)) throw InvalidInput(why);
  if (!o.loops_file.empty()) opts.given_loops = pd::read_loops_file(o.loops_file);

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<mesh::MeshProblem> warnings;
  const mesh::TriangleMesh m = mesh::load_mesh(
      o.input, {.keep_largest_component = o.largest_component, .reorient = o.reorient}, &warnings);
  for (const auto& w : warnings) log("warning: " + w.message);
  const topology::Topology topo = topology::compute_topology(m);
  if (!topo.type.admits_pants_decomposition())
    throw InvalidInput(fmt::format("{}: {}", o.input, topo.type.why_no_decomposition()));
  log(fmt::format("{}: {} vertices, {} faces, genus {}, {} boundaries -> {} cycles, {} pants",
                  o.input, m.n_vertices(), m.n_faces(), topo.type.genus, topo.type.boundaries,
                  topo.type.n_cycles(), topo.type.n_pants()));
  const double read_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const auto tc = std::chrono::steady_clock::now();
  std::unique_ptr<criteria::Criterion> criterion = criteria::make_criterion(o.criterion, copts);
  opts.progress = [&](const std::string& s) { log("  " + s); };
  pd::InitialDecompositionStats stats;
  const double criterion_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - tc).count();
  pd::Decomposition initial = pd::initial_decomposition(m, *criterion, opts, &stats);
  initial.timings.insert(initial.timings.begin(), {"read", read_seconds});
  initial.timings.insert(initial.timings.begin() + 1, {"criterion_setup", criterion_seconds});
  log(fmt::format("initial decomposition: {} cycles, total {} {:.6g}", initial.cycles.size(),
                  initial.criterion, initial.total_cost));

  // The full configuration, as logged and written to the JSON.
  nlohmann::json config = {{"criterion", o.criterion},
                           {"criterion_config", nlohmann::json::parse(criterion->config_json())},
                           {"search", o.search},
                           {"max_steps", sopts.max_steps},
                           {"time_limit", sopts.time_limit},
                           {"lookahead_depth", sopts.lookahead_depth},
                           {"beam_width", sopts.beam_width},
                           {"beam_depth", sopts.beam_depth},
                           {"max_states", sopts.max_states},
                           {"kernel", o.kernel},
                           {"pairing", o.pairing},
                           {"pairing_candidates", o.pairing_candidates},
                           {"cut_roots", o.cut_roots},
                           {"loops", o.loops_file},
                           {"threads", o.threads},
                           {"largest_component", o.largest_component},
                           {"reorient", o.reorient}};

  // Search, logged step by step. The output folder is created now (the
  // input is known to be usable) so an interrupted run keeps its log.
  std::unique_ptr<search::TrajectoryLog> trajectory;
  std::unique_ptr<search::LoggingObserver> observer;
  std::string log_path;
  if (!o.no_log) {
    log_path =
        o.log_path.empty() ? (std::filesystem::path(o.out) / "trajectory.h5").string() : o.log_path;
    pd::prepare_output_folder(o.out);
    if (auto parent = std::filesystem::path(log_path).parent_path(); !parent.empty())
      std::filesystem::create_directories(parent);
    search::RunInfo info{.input_path = std::filesystem::absolute(o.input).string(),
                         .input_sha256 = search::sha256_of_file(o.input),
                         .input_vertices = m.n_vertices(),
                         .input_faces = m.n_faces(),
                         .genus = topo.type.genus,
                         .boundaries = topo.type.boundaries,
                         .config_json = config.dump()};
    trajectory = std::make_unique<search::TrajectoryLog>(log_path, info);
    observer = std::make_unique<search::LoggingObserver>(*trajectory, initial);
  }
  sopts.progress = [&](const std::string& s) { log("  " + s); };
  const auto ts = std::chrono::steady_clock::now();
  search::SearchResult sr = strategy->run(initial, *criterion, sopts, observer.get());
  const double search_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
  pd::Decomposition dec = std::move(sr.best);
  dec.timings = initial.timings;
  dec.timings.push_back({"search", search_seconds});
  if (o.search != "none")
    log(
        fmt::format("search {}: {} after {} accepted steps, {} moves evaluated; best is step {} "
                    "with total {:.6g} "
                    "({:.2f} s)",
                    o.search, sr.status, sr.accepted_steps, sr.evaluated, sr.best_step,
                    dec.total_cost, search_seconds));

  // Self-check before the outputs are written.
  const auto tv = std::chrono::steady_clock::now();
  const mesh::TriangleMesh refined(dec.positions, dec.triangles);
  const pd::ValidationReport report = pd::validate_decomposition(refined, dec.cycles, &dec.pants);
  if (!report.valid) throw AlgorithmError("internal check failed: " + report.reason);
  const pd::PdGraph graph =
      pd::build_pd_graph(dec.pants, static_cast<int>(dec.cycles.size()), dec.boundaries);
  dec.timings.push_back(
      {"self_check", std::chrono::duration<double>(std::chrono::steady_clock::now() - tv).count()});
  if (trajectory) {
    observer->write_final_mesh(dec);
    trajectory->finish(sr.best_step, dec.total_cost, sr.status);
  }

  nlohmann::json extra;
  extra["input"] = std::filesystem::absolute(o.input).string();
  extra["search"] = {{"strategy", o.search},
                     {"status", sr.status},
                     {"accepted_steps", sr.accepted_steps},
                     {"evaluated", sr.evaluated},
                     {"best_step", sr.best_step},
                     {"initial_cost", initial.total_cost},
                     {"seconds", search_seconds}};
  extra["trajectory"] = log_path.empty() ? nlohmann::json() : nlohmann::json(log_path);
  extra["pd_graph"] = graph.to_string();
  extra["self_loops"] = graph.n_self_loops();
  extra["options"] = config;
  extra["stats"] = {{"kernel_searches", stats.kernel_searches},
                    {"kernel_settled", stats.kernel_settled},
                    {"refinement_splits", stats.refinement_splits}};
  pd::write_decomposition_folder(o.out, dec, extra);
  double total = 0;
  for (const auto& [k, s] : dec.timings) total += s;
  log(fmt::format(
      "decomposition: {} cycles, {} pants, total {} {:.6g}, {} vertices added by refinement, "
      "{:.3f} s",
      dec.cycles.size(), dec.pants.size(), dec.criterion, dec.total_cost, dec.refined_vertices(),
      total));
  log(fmt::format("wrote {}/decomposition.json, mesh.off, patches.ply, cycles.obj{}", o.out,
                  log_path.empty() ? "" : ", and the trajectory " + log_path));
  return 0;
}

}  // namespace

Runner add_decompose_command(CLI::App& app) {
  auto o = std::make_shared<DecomposeOptions>();
  CLI::App* sub = app.add_subcommand("decompose", "Compute a pants decomposition of a mesh");
  sub->add_option("mesh", o->input, "Input mesh file (OFF, OBJ, PLY, STL)")->required();
  sub->add_option("--out", o->out, "Output folder")->required();
  sub->add_option("--criterion", o->criterion,
                  "Criterion: length | length2 | minima | symmetry | combined")
      ->capture_default_str();
  sub->add_option("--criterion-config", o->criterion_config,
                  "JSON file with criterion options (alpha_m, alpha_s, symmetry_plane, "
                  "field_floor); flags override it");
  sub->add_option("--alpha-m", o->alpha_m, "Exponent of the minima-rule term of 'combined' (eq. 1)")
      ->capture_default_str();
  sub->add_option("--alpha-s", o->alpha_s, "Exponent of the symmetry term of 'combined' (eq. 1)")
      ->capture_default_str();
  sub->add_option("--symmetry-plane", o->symmetry_plane,
                  "Symmetry plane px,py,pz,nx,ny,nz (estimated from the mesh when not given)")
      ->delimiter(',')
      ->expected(6);
  sub->add_option("--search", o->search,
                  "Search strategy: greedy | lookahead | beam | exhaustive | none")
      ->capture_default_str();
  auto& so = o->search_options;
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
  sub->add_option("--log", o->log_path, "Trajectory log (HDF5); default DIR/trajectory.h5");
  sub->add_flag("--no-log", o->no_log, "Do not write a trajectory log");
  sub->add_option("--kernel", o->kernel, "Shortest-path-across-a-cut kernel: fast | reference")
      ->capture_default_str();
  sub->add_option("--pairing", o->pairing,
                  "Which two boundaries Algorithm 1 joins next: nearest (smallest estimated new "
                  "cycle, balanced) | order (fixed order, for consistency) | "
                  "cheapest (the pair whose new cycle is cheapest)")
      ->capture_default_str();
  sub->add_option("--pairing-candidates", o->pairing_candidates,
                  "With --pairing cheapest: nearest boundaries tried per boundary (0 = all pairs)")
      ->capture_default_str();
  sub->add_option("--cut-roots", o->cut_roots,
                  "Tree-cotree roots per cut-system cycle (0 = all vertices: exact shortest, slow)")
      ->capture_default_str();
  sub->add_option("--loops", o->loops_file,
                  "Use these g loops as the cut system (text: one loop of vertex ids per line)");
  sub->add_flag("--largest-component", o->largest_component,
                "Keep only the largest connected component");
  sub->add_flag("--reorient", o->reorient, "Fix inconsistent face orientation");
  sub->add_option("--threads", o->threads, "Worker threads (0 = all cores)")->capture_default_str();
  sub->add_flag("-q,--quiet", o->quiet, "No progress output");
  return [o, sub] { return run_decompose(*o, *sub); };
}

}  // namespace tailor::apps
