// `tailor decompose M --out DIR`: the initial pants decomposition (and, in
// later versions, a search over isotopy classes), written atomically to DIR.
#include <chrono>
#include <filesystem>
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

namespace tailor::apps {
namespace {

struct DecomposeOptions {
  std::string input, out;
  std::string criterion = "length";
  std::string search = "none";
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

int run_decompose(const DecomposeOptions& o) {
  std::unique_ptr<tbb::global_control> threads;
  if (o.threads > 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, o.threads);
  if (o.search != "none")
    throw InvalidInput(fmt::format("--search {}: only 'none' (initial decomposition) is available in this "
                                   "version",
                                   o.search));
  auto log = [&](const std::string& s) {
    if (!o.quiet) std::cerr << s << "\n";
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<mesh::MeshProblem> warnings;
  const mesh::TriangleMesh m =
      mesh::load_mesh(o.input, {.keep_largest_component = o.largest_component, .reorient = o.reorient}, &warnings);
  for (const auto& w : warnings) log("warning: " + w.message);
  const topology::Topology topo = topology::compute_topology(m);
  if (!topo.type.admits_pants_decomposition())
    throw InvalidInput(fmt::format("{}: {}", o.input, topo.type.why_no_decomposition()));
  log(fmt::format("{}: {} vertices, {} faces, genus {}, {} boundaries -> {} cycles, {} pants", o.input,
                  m.n_vertices(), m.n_faces(), topo.type.genus, topo.type.boundaries, topo.type.n_cycles(),
                  topo.type.n_pants()));
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::unique_ptr<criteria::Criterion> criterion = criteria::make_criterion(o.criterion);
  pd::InitialDecompositionOptions opts;
  opts.kernel = pd::parse_kernel(o.kernel);
  opts.pairing = pd::parse_pairing(o.pairing);
  opts.pairing_candidates = o.pairing_candidates;
  opts.cut_system.roots = o.cut_roots;
  if (!o.loops_file.empty()) opts.given_loops = pd::read_loops_file(o.loops_file);
  opts.progress = [&](const std::string& s) { log("  " + s); };
  pd::InitialDecompositionStats stats;
  pd::Decomposition dec = pd::initial_decomposition(m, *criterion, opts, &stats);
  dec.timings.insert(dec.timings.begin(), {"read", read_seconds});

  // Self-check before anything is written.
  const auto tv = std::chrono::steady_clock::now();
  const mesh::TriangleMesh refined(dec.positions, dec.triangles);
  const pd::ValidationReport report = pd::validate_decomposition(refined, dec.cycles, &dec.pants);
  if (!report.valid) throw AlgorithmError("internal check failed: " + report.reason);
  const pd::PdGraph graph = pd::build_pd_graph(dec.pants, static_cast<int>(dec.cycles.size()), dec.boundaries);
  dec.timings.push_back({"self_check", std::chrono::duration<double>(std::chrono::steady_clock::now() - tv).count()});

  nlohmann::json extra;
  extra["input"] = std::filesystem::absolute(o.input).string();
  extra["search"] = o.search;
  extra["pd_graph"] = graph.to_string();
  extra["self_loops"] = graph.n_self_loops();
  extra["options"] = {{"kernel", o.kernel},         {"pairing", o.pairing},
                      {"pairing_candidates", o.pairing_candidates},
                      {"cut_roots", o.cut_roots},   {"loops", o.loops_file},
                      {"threads", o.threads}};
  extra["stats"] = {{"kernel_searches", stats.kernel_searches},
                    {"kernel_settled", stats.kernel_settled},
                    {"refinement_splits", stats.refinement_splits}};
  pd::write_decomposition_folder(o.out, dec, extra);
  double total = 0;
  for (const auto& [k, s] : dec.timings) total += s;
  log(fmt::format("decomposition: {} cycles, {} pants, total {} {:.6g}, {} vertices added by refinement, "
                  "{:.3f} s",
                  dec.cycles.size(), dec.pants.size(), dec.criterion, dec.total_cost, dec.refined_vertices(),
                  total));
  log(fmt::format("wrote {}/decomposition.json, mesh.off, patches.ply, cycles.obj", o.out));
  return 0;
}

}  // namespace

Runner add_decompose_command(CLI::App& app) {
  auto o = std::make_shared<DecomposeOptions>();
  CLI::App* sub = app.add_subcommand("decompose", "Compute a pants decomposition of a mesh");
  sub->add_option("mesh", o->input, "Input mesh file (OFF, OBJ, PLY, STL)")->required();
  sub->add_option("--out", o->out, "Output folder")->required();
  sub->add_option("--criterion", o->criterion, "Edge-weight criterion: length | length2")->capture_default_str();
  sub->add_option("--search", o->search, "Search strategy after the initial decomposition: none")
      ->capture_default_str();
  sub->add_option("--kernel", o->kernel, "Shortest-path-across-a-cut kernel: fast | reference")
      ->capture_default_str();
  sub->add_option("--pairing", o->pairing,
                  "Which two boundaries Algorithm 1 joins next: nearest (smallest estimated new cycle, balanced) | order (fixed order, for consistency) | "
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
  sub->add_flag("--largest-component", o->largest_component, "Keep only the largest connected component");
  sub->add_flag("--reorient", o->reorient, "Fix inconsistent face orientation");
  sub->add_option("--threads", o->threads, "Worker threads (0 = all cores)")->capture_default_str();
  sub->add_flag("-q,--quiet", o->quiet, "No progress output");
  return [o] { return run_decompose(*o); };
}

}  // namespace tailor::apps
