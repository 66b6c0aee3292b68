// `tailor decompose M --out DIR`: the initial pants decomposition, then a
// search over isotopy classes under a criterion; the whole trajectory goes
// to an HDF5 log and the best decomposition to DIR.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "apps/commands.h"
#include "apps/cross_evaluation.h"
#include "apps/profile_output.h"
#include "apps/run_folder.h"
#include "apps/run_options.h"
#include "criteria/builtin.h"
#include "framework/consistent/extremity_surgery.h"
#include "framework/consistent/surgery.h"
#include "framework/core/error.h"
#include "framework/io/atomic_file.h"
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
  std::string loops_file;
  bool cross_evaluate = false;
  RunOptions run;
};

int run_decompose(const DecomposeOptions& d, const CLI::App& app) {
  const RunOptions& o = d.run;
  const auto threads = limit_threads(o.threads);
  auto log = [&](const std::string& s) {
    if (!o.quiet) std::cerr << s << "\n";
  };
  // Everything that can be checked before work starts is checked here.
  const nlohmann::json strategy_opts = strategy_options(o, app);
  std::unique_ptr<search::SearchStrategy> strategy = search::make_strategy(o.search, strategy_opts);
  search::SearchOptions sopts = search_options(o);
  const nlohmann::json copts = criterion_options(o, app);
  pd::InitialDecompositionOptions opts = initial_options(o);
  if (!d.loops_file.empty()) opts.given_loops = pd::read_loops_file(d.loops_file);
  std::optional<consistent::SurgeryPlan> surgery;
  const int auto_points = consistent::parse_auto_surgery(o.surgery_file);
  if (!o.surgery_file.empty() && auto_points == 0)
    surgery = consistent::read_surgery_file(o.surgery_file, 1)[0];

  // Every phase and hot spot below adds to this profile (framework/core/profile.h).
  core::Profile profile(o.profile);
  const core::ProfileScope profile_scope(&profile);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<mesh::MeshProblem> warnings;
  const mesh::TriangleMesh m = mesh::load_mesh(
      d.input, {.keep_largest_component = o.largest_component, .reorient = o.reorient}, &warnings);
  for (const auto& w : warnings) log("warning: " + w.message);
  if (auto_points > 0) surgery = consistent::extremity_surgery_plans({&m}, auto_points)[0];
  const topology::Topology topo = topology::compute_topology(m);
  if (!surgery && !topo.type.admits_pants_decomposition())
    throw InvalidInput(fmt::format("{}: {} (surgery points, --surgery, would make it decomposable)",
                                   d.input, topo.type.why_no_decomposition()));
  log(fmt::format(
      "{}: {} vertices, {} faces, genus {}, {} boundaries{}", d.input, m.n_vertices(), m.n_faces(),
      topo.type.genus, topo.type.boundaries,
      surgery ? fmt::format(", {} surgery points ({} pairs)", surgery->points.size(),
                            surgery->pairs.size())
              : fmt::format(" -> {} cycles, {} pants", topo.type.n_cycles(), topo.type.n_pants())));
  const double read_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const auto tc = std::chrono::steady_clock::now();
  std::unique_ptr<criteria::Criterion> criterion = criteria::make_criterion(o.criterion, copts);
  opts.progress = [&](const std::string& s) { log("  " + s); };
  pd::InitialDecompositionStats stats;
  const double criterion_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - tc).count();
  pd::Decomposition initial;
  nlohmann::json surgery_json;
  if (surgery) {
    consistent::SurgeryDecomposition sd;
    try {
      sd = consistent::decompose_with_surgery(m, *criterion, opts, *surgery, &stats);
    } catch (const InvalidInput& e) {
      throw InvalidInput(fmt::format("{}: {}", d.input, e.what()));
    }
    initial = std::move(sd.decomposition);
    sopts.frozen_cycles = sd.pair_cycles;  // each pair stays one pants with its two holes
    surgery_json = {{"plan", surgery->to_json()},
                    {"vertices", sd.surgery.vertex_of_point},
                    {"snap_distance", sd.surgery.snap_distance},
                    {"rings_refined", sd.surgery.rings_refined},
                    {"hole_boundaries", sd.hole_boundaries},
                    {"pairs", surgery->to_json()["pairs"]},
                    {"pair_cycles", sd.pair_cycles}};
  } else {
    initial = pd::initial_decomposition(m, *criterion, opts, &stats);
  }
  // "read" is the file's parsing, "checks" the mesh checks and topology.
  const double parse_seconds = profile.counters()["read_file_seconds"];
  initial.timings.insert(initial.timings.begin(), {"read", parse_seconds});
  initial.timings.insert(initial.timings.begin() + 1,
                         {"checks", std::max(0.0, read_seconds - parse_seconds)});
  initial.timings.insert(initial.timings.begin() + 2, {"criterion_setup", criterion_seconds});
  log(fmt::format("initial decomposition: {} cycles, total {} {:.6g}", initial.cycles.size(),
                  initial.criterion, initial.total_cost));

  // The full configuration, as logged and written to the JSON.
  nlohmann::json config = run_config(o, *criterion, copts, strategy_opts, sopts);
  config["loops"] = d.loops_file;

  // Search, logged step by step. The output folder is created now (the
  // input is known to be usable) so an interrupted run keeps its log.
  std::unique_ptr<search::TrajectoryLog> trajectory;
  std::unique_ptr<search::LoggingObserver> observer;
  std::string log_path;
  // Marked in progress before anything is written, complete last (apps/run_folder.h).
  pd::prepare_output_folder(d.out);
  begin_run_folder(d.out, "decompose");
  if (!o.no_log) {
    log_path =
        o.log_path.empty() ? (std::filesystem::path(d.out) / "trajectory.h5").string() : o.log_path;
    pd::prepare_output_folder(d.out);
    if (auto parent = std::filesystem::path(log_path).parent_path(); !parent.empty())
      std::filesystem::create_directories(parent);
    search::RunInfo info{.input_path = std::filesystem::absolute(d.input).string(),
                         .input_sha256 = search::sha256_of_file(d.input),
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
  pd::Decomposition dec = sr.best_surface();
  dec.timings = initial.timings;
  dec.timings.push_back({"search", search_seconds});
  if (o.search != "none")
    log(fmt::format(
        "search {}: {} after {} accepted steps, {} moves evaluated ({} reused); best is step {} "
        "with total {:.6g} "
        "({:.2f} s)",
        o.search, search::to_string(sr.status), sr.accepted_steps, sr.evaluated, sr.reused,
        sr.best_step, dec.total_cost, search_seconds));

  // Self-check before the outputs are written.
  const auto tv = std::chrono::steady_clock::now();
  const mesh::TriangleMesh refined(dec.positions.to_vector(), dec.triangles.to_vector());
  const pd::ValidationReport report =
      pd::validate_decomposition(refined, dec.cycles, &dec.pants, &dec.boundary_loops);
  if (!report.valid) throw AlgorithmError("internal check failed: " + report.reason);
  const pd::PdGraph graph =
      pd::build_pd_graph(dec.pants, static_cast<int>(dec.cycles.size()), dec.boundaries);
  dec.timings.push_back(
      {"self_check", std::chrono::duration<double>(std::chrono::steady_clock::now() - tv).count()});
  if (trajectory) observer->write_final_mesh(dec);
  core::profile_count("moves_evaluated", sr.evaluated);
  const std::map<std::string, double> profile_values_now = profile_values(profile, dec.timings);
  if (trajectory) {
    trajectory->write_profile(profile_values_now);
    trajectory->finish(sr.best_step, dec.total_cost, sr.status);
  }

  nlohmann::json extra;
  extra["input"] = std::filesystem::absolute(d.input).string();
  if (!surgery_json.is_null()) extra["surgery"] = surgery_json;
  extra["search"] = {{"strategy", o.search},
                     {"status", search::to_string(sr.status)},
                     {"accepted_steps", sr.accepted_steps},
                     {"evaluated", sr.evaluated},
                     {"reused", sr.reused},
                     {"best_step", sr.best_step},
                     {"initial_cost", initial.total_cost},
                     {"seconds", search_seconds}};
  extra["trajectory"] = log_path.empty() ? nlohmann::json() : nlohmann::json(log_path);
  extra["pd_graph"] = graph.to_string();
  extra["self_loops"] = graph.n_self_loops();
  extra["options"] = config;
  extra["profile"] = profile_json(profile_values_now);
  extra["stats"] = {{"kernel_searches", stats.kernel_searches},
                    {"kernel_settled", stats.kernel_settled},
                    {"refinement_splits", stats.refinement_splits}};
  pd::write_decomposition_folder(d.out, dec, extra);
  if (o.profile) write_profile_table(d.out, profile, profile_values_now);
  if (d.cross_evaluate)
    io::write_text_atomically((std::filesystem::path(d.out) / "evaluation.json").string(),
                              cross_evaluation(refined, dec.cycles, dec.face_patch.to_vector(),
                                               static_cast<int>(dec.pants.size()))
                                      .dump(1) +
                                  "\n");
  finish_run_folder(d.out);
  double total = 0;
  for (const auto& [k, s] : dec.timings) total += s;
  log(fmt::format(
      "decomposition: {} cycles, {} pants, total {} {:.6g}, {} vertices added by refinement, "
      "{:.3f} s",
      dec.cycles.size(), dec.pants.size(), dec.criterion, dec.total_cost, dec.refined_vertices(),
      total));
  log(fmt::format("wrote {}/decomposition.json, mesh.off, patches.ply, cycles.obj{}{}", d.out,
                  o.profile ? ", profile.h5" : "",
                  log_path.empty() ? "" : ", and the trajectory " + log_path));
  return 0;
}

}  // namespace

Runner add_decompose_command(CLI::App& app) {
  auto o = std::make_shared<DecomposeOptions>();
  CLI::App* sub = app.add_subcommand("decompose", "Compute a pants decomposition of a mesh");
  sub->add_option("mesh", o->input, "Input mesh file (OFF, OBJ, PLY, STL)")->required();
  sub->add_option("--out", o->out, "Output folder")->required();
  sub->add_option("--loops", o->loops_file,
                  "Use these g loops as the cut system (text: one loop of vertex ids per line)");
  sub->add_flag(
      "--cross-evaluate", o->cross_evaluate,
      "Also write DIR/evaluation.json: the result's cost under every built-in criterion "
      "(default parameters) and the spread of its pants' areas (experiment jobs do this)");
  add_run_options(sub, o->run);
  return [o, sub] { return run_decompose(*o, *sub); };
}

}  // namespace tailor::apps
