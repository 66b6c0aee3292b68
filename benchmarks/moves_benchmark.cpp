// Benchmarks of single A-moves and S-moves and of a full greedy search, on
// real models of ~20-30K vertices (when ../shared/models is present) and on
// generated surfaces. Reports per-move time; the paper reports 4.0 s per
// A-move and 0.2 s per S-move at 28K vertices.
#include <benchmark/benchmark.h>
#include <utility>

#include <filesystem>
#include <map>
#include <memory>

#include "criteria/builtin.h"
#include "framework/generate/genus_surface.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/homotopic_cycle.h"
#include "framework/pd/initial_decomposition.h"
#include "framework/pd/moves.h"
#include "search/search.h"

namespace tailor {
namespace {

const pd::Decomposition* initial_for(const std::string& key) {
  static std::map<std::string, std::unique_ptr<pd::Decomposition>> cache;
  auto& slot = cache[key];
  if (slot) return slot.get();
  criteria::LengthCriterion length;
  if (key.rfind("gen:", 0) == 0) {
    int genus = 0;
    long long n = 0;
    std::sscanf(key.c_str(), "gen:%d:%lld", &genus, &n);
    auto s = generate::generate_genus_surface({.genus = genus, .target_vertices = n});
    slot = std::make_unique<pd::Decomposition>(pd::initial_decomposition(
        mesh::TriangleMesh(std::move(s.positions), std::move(s.triangles)), length));
  } else {
    const auto path = std::filesystem::path(TAILOR_SOURCE_DIR) / ".." / "shared" / "models" / key;
    if (!std::filesystem::exists(path)) return nullptr;
    slot = std::make_unique<pd::Decomposition>(
        pd::initial_decomposition(mesh::load_mesh(path.string()), length));
  }
  return slot.get();
}

// Times every move of the given type on the initial decomposition, one per iteration.
void run_moves(benchmark::State& state, const std::string& key, pd::MoveType type) {
  const pd::Decomposition* dec = initial_for(key);
  if (!dec) {
    state.SkipWithError("../shared/models not found");
    return;
  }
  std::vector<pd::MoveSpec> moves;
  for (const auto& m : pd::available_moves(*dec))
    if (m.type == type) moves.push_back(m);
  if (moves.empty()) {
    state.SkipWithError("no move of this type in the initial decomposition");
    return;
  }
  criteria::LengthCriterion length;
  std::size_t k = 0;
  int failed = 0;
  for (auto _ : state) {
    const pd::MoveResult r = pd::apply_move(*dec, moves[k++ % moves.size()], length);
    failed += !r.ok;
    // The const overload: the other (Debian's benchmark 1.7, asm "+r,m") garbles doubles.
    benchmark::DoNotOptimize(std::as_const(r.result.total_cost));
  }
  state.counters["vertices"] = static_cast<double>(dec->positions.size());
  state.counters["moves"] = static_cast<double>(moves.size());
  state.counters["failed"] = failed;
}

void BM_AMove(benchmark::State& state, const char* key) { run_moves(state, key, pd::MoveType::A); }
void BM_SMove(benchmark::State& state, const char* key) { run_moves(state, key, pd::MoveType::S); }

BENCHMARK_CAPTURE(BM_AMove, joint_21k, "joint.off")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SMove, joint_21k, "joint.off")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AMove, generated_g3_28k, "gen:3:28000")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SMove, generated_g3_28k, "gen:3:28000")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AMove, fertility_4k, "fertility.off")->Unit(benchmark::kMillisecond);

// Moves in their region (issue 11, item 3): one A-move at 60K vertices for
// genus 3 and genus 12, cycles traced in the region's own mesh (Arg 1, the
// default) or on the whole mesh (Arg 0, the earlier way), in one run.
void BM_AMoveRegion(benchmark::State& state, const char* key) {
  const bool before = pd::region_tracing();
  pd::set_region_tracing(state.range(0) != 0);
  state.SetLabel(state.range(0) ? "region" : "whole mesh");
  run_moves(state, key, pd::MoveType::A);
  pd::set_region_tracing(before);
}
BENCHMARK_CAPTURE(BM_AMoveRegion, generated_g3_60k, "gen:3:60000")
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AMoveRegion, generated_g12_60k, "gen:12:60000")
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond);

// The whole default greedy search (incremental, every thread) on the
// generated genus-12 60K surface, moves in their region or on the whole
// mesh, in one run; the same final cost either way.
void BM_GreedyRegion(benchmark::State& state, const char* key) {
  const pd::Decomposition* dec = initial_for(key);
  const bool before = pd::region_tracing();
  pd::set_region_tracing(state.range(0) != 0);
  state.SetLabel(state.range(0) ? "region" : "whole mesh");
  criteria::LengthCriterion length;
  search::SearchResult r;
  for (auto _ : state) {
    r = search::make_strategy("greedy")->run(*dec, length, {}, nullptr);
    // The const overload: the other (Debian's benchmark 1.7, asm "+r,m") garbles doubles.
    benchmark::DoNotOptimize(std::as_const(r.best.total_cost));
  }
  pd::set_region_tracing(before);
  state.counters["steps"] = r.accepted_steps;
  state.counters["final_cost"] = r.best.total_cost;
}
BENCHMARK_CAPTURE(BM_GreedyRegion, generated_g12_60k, "gen:12:60000")
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

// End to end (initial decomposition, then the default greedy search) on the
// generated genus-12 60K surface: today's way (moves in their region,
// incremental search; Arg 1) against the way before both (whole-mesh moves,
// every candidate re-evaluated every step; Arg 0), in one run.
void BM_EndToEndGreedy(benchmark::State& state) {
  static const mesh::TriangleMesh m = [] {
    auto s = generate::generate_genus_surface({.genus = 12, .target_vertices = 60000});
    return mesh::TriangleMesh(std::move(s.positions), std::move(s.triangles));
  }();
  const bool now = state.range(0) != 0;
  const bool before = pd::region_tracing();
  pd::set_region_tracing(now);
  state.SetLabel(now ? "region moves, incremental" : "whole-mesh moves, full re-evaluation");
  criteria::LengthCriterion length;
  search::SearchOptions options;
  options.incremental = now;
  search::SearchResult r;
  for (auto _ : state) {
    const pd::Decomposition dec = pd::initial_decomposition(m, length);
    r = search::make_strategy("greedy")->run(dec, length, options, nullptr);
    // The const overload: the other (Debian's benchmark 1.7, asm "+r,m") garbles doubles.
    benchmark::DoNotOptimize(std::as_const(r.best.total_cost));
  }
  pd::set_region_tracing(before);
  state.counters["steps"] = r.accepted_steps;
  state.counters["final_cost"] = r.best.total_cost;
}
BENCHMARK(BM_EndToEndGreedy)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_GreedySearch(benchmark::State& state, const char* key) {
  const pd::Decomposition* dec = initial_for(key);
  if (!dec) {
    state.SkipWithError("../shared/models not found");
    return;
  }
  criteria::LengthCriterion length;
  search::SearchResult r;
  for (auto _ : state) {
    r = search::make_strategy("greedy")->run(*dec, length, {}, nullptr);
    // The const overload: the other (Debian's benchmark 1.7, asm "+r,m") garbles doubles.
    benchmark::DoNotOptimize(std::as_const(r.best.total_cost));
  }
  state.counters["steps"] = r.accepted_steps;
  state.counters["evaluated"] = r.evaluated;
  state.counters["initial_cost"] = dec->total_cost;
  state.counters["final_cost"] = r.best.total_cost;
}
BENCHMARK_CAPTURE(BM_GreedySearch, joint_21k, "joint.off")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_GreedySearch, generated_g3_28k, "gen:3:28000")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_GreedySearch, fertility_4k, "fertility.off")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace tailor
