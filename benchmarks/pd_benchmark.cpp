// Benchmarks of the initial pants decomposition (generated genus-3 surfaces
// of growing size, and real models when ../shared/models is present) and of
// the across-a-cut kernel, fast against the paper's reference, on the same
// large region.
#include <benchmark/benchmark.h>
#include <utility>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>

#include "criteria/builtin.h"
#include "framework/generate/genus_surface.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/across_cut.h"
#include "framework/pd/initial_decomposition.h"
#include "framework/pd/wall_refinement.h"

namespace tailor {
namespace {

std::filesystem::path models_dir() {
  return std::filesystem::path(TAILOR_SOURCE_DIR) / ".." / "shared" / "models";
}

const mesh::TriangleMesh& generated(int genus, std::int64_t n) {
  static std::map<std::pair<int, std::int64_t>, std::unique_ptr<mesh::TriangleMesh>> cache;
  auto& slot = cache[{genus, n}];
  if (!slot) {
    auto s = generate::generate_genus_surface({.genus = genus, .target_vertices = n});
    slot = std::make_unique<mesh::TriangleMesh>(std::move(s.positions), std::move(s.triangles));
  }
  return *slot;
}

void run_initial_pd(benchmark::State& state, const mesh::TriangleMesh& m) {
  criteria::LengthCriterion length;
  pd::Decomposition dec;
  for (auto _ : state) {
    dec = pd::initial_decomposition(m, length);
    // The const overload: the other (Debian's benchmark 1.7, asm "+r,m") garbles doubles.
    benchmark::DoNotOptimize(std::as_const(dec.total_cost));
  }
  state.counters["vertices"] = m.n_vertices();
  state.counters["genus"] = dec.genus;
  state.counters["refined"] = dec.refined_vertices();
  for (const auto& [phase, s] : dec.timings) state.counters[phase + "_s"] = s;
}

void BM_InitialPD_Generated(benchmark::State& state) {
  run_initial_pd(state, generated(static_cast<int>(state.range(0)), state.range(1)));
}
BENCHMARK(BM_InitialPD_Generated)
    ->ArgNames({"genus", "V"})
    ->Args({3, 10000})
    ->Args({3, 30000})
    ->Args({3, 100000})
    ->Args({3, 300000})
    ->Args({8, 30000})
    ->Args({24, 30000})
    ->Unit(benchmark::kMillisecond);

void BM_InitialPD_Model(benchmark::State& state, const char* name) {
  const auto path = models_dir() / name;
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("../shared/models not found");
    return;
  }
  static std::map<std::string, std::unique_ptr<mesh::TriangleMesh>> cache;
  auto& slot = cache[name];
  if (!slot) slot = std::make_unique<mesh::TriangleMesh>(mesh::load_mesh(path.string()));
  run_initial_pd(state, *slot);
}
BENCHMARK_CAPTURE(BM_InitialPD_Model, joint_21k, "joint.off")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_InitialPD_Model, cup_10k, "cup.off")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_InitialPD_Model, turbine_9k_genus11, "turbine.off")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_InitialPD_Model, eiffel_8k, "eiffel_tower.off")->Unit(benchmark::kMillisecond);

// High genus and many boundaries, where nested cycles used to make
// refinement explode: the walls made full by flips onto few splits (Arg 1,
// the default) against a split per wall-wall edge (Arg 0, the earlier way),
// in one run. Generated genus 64 at 100K vertices; elephant_holes.off (106
// boundaries) when ../shared/models is present; CGAL's cheese.off (genus
// 133) when TAILOR_CHEESE names it (extract it from Debian's libcgal-demo:
// tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz data/meshes/cheese.off).
void BM_InitialPD_HighGenus(benchmark::State& state, const char* key) {
  static std::map<std::string, std::unique_ptr<mesh::TriangleMesh>> cache;
  auto& slot = cache[key];
  if (!slot) {
    const std::string k = key;
    std::filesystem::path path;
    if (k == "gen64") {
      slot = std::make_unique<mesh::TriangleMesh>(generated(64, 100000));
    } else {
      path = k == "cheese" ? std::filesystem::path(
                                 std::getenv("TAILOR_CHEESE") ? std::getenv("TAILOR_CHEESE") : "")
                           : models_dir() / key;
      if (path.empty() || !std::filesystem::exists(path)) {
        state.SkipWithError("mesh not found (../shared/models, or TAILOR_CHEESE for cheese)");
        return;
      }
      slot = std::make_unique<mesh::TriangleMesh>(mesh::load_mesh(path.string()));
    }
  }
  const bool before = pd::sparse_wall_refinement();
  pd::set_sparse_wall_refinement(state.range(0) != 0);
  state.SetLabel(state.range(0) != 0 ? "flips onto few splits" : "a split per wall-wall edge");
  run_initial_pd(state, *slot);
  pd::set_sparse_wall_refinement(before);
}
BENCHMARK_CAPTURE(BM_InitialPD_HighGenus, genus64_100k, "gen64")
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_InitialPD_HighGenus, elephant_holes, "elephant_holes.off")
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_InitialPD_HighGenus, cheese, "cheese")
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The largest region the initial decomposition of a surface hands to the kernel.
const pd::SlicedGraph& largest_region(const mesh::TriangleMesh& m) {
  static std::map<const mesh::TriangleMesh*, pd::SlicedGraph> cache;
  auto it = cache.find(&m);
  if (it != cache.end()) return it->second;
  criteria::LengthCriterion length;
  pd::SlicedGraph best;
  pd::InitialDecompositionOptions options;
  options.on_sliced_graph = [&](const pd::SlicedGraph& g) {
    if (g.n_nodes() > best.n_nodes()) best = g;
  };
  pd::initial_decomposition(m, length, options);
  return cache[&m] = std::move(best);
}

void run_kernel(benchmark::State& state, const pd::SlicedGraph& g, pd::KernelKind kind) {
  pd::AcrossCutResult r;
  for (auto _ : state) {
    r = pd::shortest_across_cut(g, kind);
    // The const overload: the other (Debian's benchmark 1.7, asm "+r,m") garbles doubles.
    benchmark::DoNotOptimize(std::as_const(r.length));
  }
  state.counters["region_nodes"] = g.n_nodes();
  state.counters["cut_points"] = static_cast<double>(g.terminals.size());
  state.counters["settled"] = static_cast<double>(r.settled);
  state.counters["length"] = r.length;
  // pd::FastRoute: 0 reference, 1 one cut point, 2 meet stage, 3 meet stage
  // then strip, 4 strip, 5 closed gamma
  state.counters["route"] = static_cast<double>(r.route);
}

void BM_Kernel_Generated30K(benchmark::State& state) {
  run_kernel(state, largest_region(generated(3, 30000)),
             static_cast<pd::KernelKind>(state.range(0)));
}
BENCHMARK(BM_Kernel_Generated30K)->ArgName("fast")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_Kernel_Generated100K(benchmark::State& state) {
  run_kernel(state, largest_region(generated(3, 100000)),
             static_cast<pd::KernelKind>(state.range(0)));
}
BENCHMARK(BM_Kernel_Generated100K)->ArgName("fast")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_Kernel_Joint(benchmark::State& state) {
  const auto path = models_dir() / "joint.off";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("../shared/models not found");
    return;
  }
  static const mesh::TriangleMesh m = mesh::load_mesh(path.string());
  run_kernel(state, largest_region(m), static_cast<pd::KernelKind>(state.range(0)));
}
BENCHMARK(BM_Kernel_Joint)->ArgName("fast")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tailor
