// Experiment: the across-a-cut kernels on every region the initial
// decomposition hands them, over generated surfaces and a folder of real
// models. For each region it times the reference and the fast kernel (best of
// --repeat runs each), checks that they agree, and records the fast kernel's
// route; it writes one TSV row per region and prints a summary per route.
//
//   build/tailor_kernel_regions [--models DIR] [--out FILE.tsv] [--repeat N]
//                               [--min-nodes N] [--meet-max-cut-points K]
//                               [--meet-min-nodes N]
// (the last two set the fast kernel's FastKernelOptions, for ablations).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "criteria/builtin.h"
#include "framework/core/allocator_tuning.h"
#include "framework/core/error.h"
#include "framework/generate/genus_surface.h"
#include "framework/io/atomic_file.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/across_cut.h"
#include "framework/pd/initial_decomposition.h"
#include "framework/topology/topology.h"

namespace {

using namespace tailor;

struct Row {
  std::string surface;
  pd::Index nodes = 0;
  std::size_t cut_points = 0;
  pd::FastRoute route = pd::FastRoute::None;
  double reference_ms = 0, fast_ms = 0;
  std::int64_t reference_settled = 0, fast_settled = 0;
};

const char* route_name(pd::FastRoute r) {
  switch (r) {
    case pd::FastRoute::Single:
      return "single";
    case pd::FastRoute::Meet:
      return "meet";
    case pd::FastRoute::MeetThenStrip:
      return "meet+strip";
    case pd::FastRoute::Strip:
      return "strip";
    case pd::FastRoute::Closed:
      return "closed";
    default:
      return "none";
  }
}

template <class F>
double best_ms(int repeat, F&& f) {
  double best = 1e300;
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(
        best,
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

void measure(const std::string& name, const mesh::TriangleMesh& m, int repeat, int min_nodes,
             const pd::FastKernelOptions& kernel, std::vector<Row>& rows) {
  criteria::LengthCriterion length;
  std::vector<pd::SlicedGraph> regions;
  pd::InitialDecompositionOptions options;
  options.on_sliced_graph = [&](const pd::SlicedGraph& g) {
    if (g.n_nodes() >= min_nodes) regions.push_back(g);
  };
  pd::initial_decomposition(m, length, options);
  for (const auto& g : regions) {
    Row row{name, g.n_nodes(), g.terminals.size()};
    pd::AcrossCutResult ref, fast;
    row.reference_ms = best_ms(repeat, [&] { ref = pd::shortest_across_cut_reference(g); });
    row.fast_ms = best_ms(repeat, [&] { fast = pd::shortest_across_cut_fast(g, kernel); });
    if (std::abs(ref.length - fast.length) > 1e-9 * ref.length)
      throw AlgorithmError(
          fmt::format("{}: kernels disagree ({} vs {})", name, ref.length, fast.length));
    row.route = fast.route;
    row.reference_settled = ref.settled;
    row.fast_settled = fast.settled;
    rows.push_back(row);
  }
  std::cerr << fmt::format("{}: {} regions\n", name, regions.size());
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  tailor::tune_allocator_for_batch_runs();
  CLI::App app{"across-a-cut kernels, reference against fast, on every region"};
  std::string models =
      (std::filesystem::path(TAILOR_SOURCE_DIR) / ".." / "shared" / "models").string();
  std::string out =
      (std::filesystem::path(TAILOR_SOURCE_DIR) / "results" / "kernel_regions.tsv").string();
  int repeat = 3, min_nodes = 2000;
  pd::FastKernelOptions kernel;
  app.add_option("--models", models, "folder of real models (skipped when absent)");
  app.add_option("--out", out, "TSV to write");
  app.add_option("--repeat", repeat, "runs per kernel and region (the best is kept)")
      ->check(CLI::Range(1, 100));
  app.add_option("--min-nodes", min_nodes, "smallest region measured")
      ->check(CLI::Range(1, 100000000));
  app.add_option("--meet-max-cut-points", kernel.meet_max_cut_points,
                 "fast kernel: try the meet stage up to this many cut points")
      ->capture_default_str();
  app.add_option("--meet-min-nodes", kernel.meet_min_nodes,
                 "fast kernel: try the meet stage on regions of at least this many nodes")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<Row> rows;
    for (auto [genus, n] : {std::pair{2, 30000}, {3, 30000}, {3, 100000}, {5, 30000}, {8, 30000}}) {
      auto s = generate::generate_genus_surface({.genus = genus, .target_vertices = n});
      measure(fmt::format("generated_g{}_{}k", genus, n / 1000),
              mesh::TriangleMesh(std::move(s.positions), std::move(s.triangles)), repeat, min_nodes,
              kernel, rows);
    }
    if (std::filesystem::is_directory(models)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::directory_iterator(models))
        if (e.path().extension() == ".off") files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) {
        const mesh::TriangleMesh m = mesh::load_mesh(f.string());
        if (!topology::compute_topology(m).type.admits_pants_decomposition()) continue;
        measure(f.filename().string(), m, repeat, min_nodes, kernel, rows);
      }
    } else {
      std::cerr << models << ": not found, real models skipped\n";
    }
    std::ostringstream tsv;
    tsv << "surface\tnodes\tcut_points\troute\treference_ms\tfast_ms\tratio\treference_settled"
           "\tfast_settled\n";
    for (const Row& r : rows)
      tsv << fmt::format("{}\t{}\t{}\t{}\t{:.4f}\t{:.4f}\t{:.2f}\t{}\t{}\n", r.surface, r.nodes,
                         r.cut_points, route_name(r.route), r.reference_ms, r.fast_ms,
                         r.reference_ms / r.fast_ms, r.reference_settled, r.fast_settled);
    io::write_text_atomically(out, tsv.str());
    // Summary per route and by number of cut points, also written as
    // Markdown next to the TSV.
    auto summarize = [&](const std::string& label, auto&& keep) {
      std::vector<double> ratios;
      for (const Row& r : rows)
        if (keep(r)) ratios.push_back(r.reference_ms / r.fast_ms);
      if (ratios.empty()) return std::string();
      return fmt::format("| {} | {} | {:.1f}x | {:.1f}x | {:.1f}x |\n", label, ratios.size(),
                         *std::min_element(ratios.begin(), ratios.end()), median(ratios),
                         *std::max_element(ratios.begin(), ratios.end()));
    };
    std::string table = "| regions | count | min | median | max |\n|---|---|---|---|---|\n" +
                        summarize("all", [](const Row&) { return true; });
    for (auto route : {pd::FastRoute::Single, pd::FastRoute::Meet, pd::FastRoute::MeetThenStrip,
                       pd::FastRoute::Strip})
      table += summarize(fmt::format("route {}", route_name(route)),
                         [&](const Row& r) { return r.route == route; });
    for (auto [lo, hi] : {std::pair{1, 1}, {2, 5}, {6, 15}, {16, 1000000}})
      table += summarize(fmt::format("{}..{} cut points", lo,
                                     hi == 1000000 ? std::string("") : std::to_string(hi)),
                         [&](const Row& r) {
                           return r.cut_points >= static_cast<std::size_t>(lo) &&
                                  r.cut_points <= static_cast<std::size_t>(hi);
                         });
    table += summarize(">= 20K nodes", [](const Row& r) { return r.nodes >= 20000; });
    table += summarize(">= 20K nodes and >= 6 cut points",
                       [](const Row& r) { return r.nodes >= 20000 && r.cut_points >= 6; });
    const std::string md =
        fmt::format(
            "Reference kernel time / fast kernel time (best of {} runs each) on every "
            "region of at least {} nodes that the initial decomposition hands to the "
            "kernel, on generated surfaces and the models of {}. Written by "
            "build/tailor_kernel_regions; rows in {}.\n\n",
            repeat, min_nodes, std::filesystem::path(models).filename().string(),
            std::filesystem::path(out).filename().string()) +
        table;
    const std::string md_path = std::filesystem::path(out).replace_extension(".md").string();
    io::write_text_atomically(md_path, md);
    std::cout << fmt::format("{} regions of >= {} nodes -> {}, {}\n", rows.size(), min_nodes, out,
                             md_path)
              << table;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
