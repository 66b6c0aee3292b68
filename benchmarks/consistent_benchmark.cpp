// Benchmarks of consistent decomposition (paper §4): the consistent initial
// decomposition plus a joint greedy search of two ~30K-vertex genus-3
// surfaces (the paper: 15.5 s for the PD alone and 4.0 s per A-move at 28K),
// and one round of simultaneous moves (every move of a joint state on both
// surfaces) against the same moves of the two single-surface states run in
// parallel and one after the other.
#include <benchmark/benchmark.h>
#include <utility>

#include <memory>

#include <tbb/parallel_invoke.h>
#include <Eigen/Geometry>

#include "criteria/builtin.h"
#include "framework/consistent/consistent_decomposition.h"
#include "framework/generate/genus_surface.h"
#include "search/search.h"
#include "search/search_driver.h"

namespace tailor {
namespace {

// Two genus-3 surfaces of ~28K and ~32K vertices, the second rotated and scaled.
const std::vector<mesh::TriangleMesh>& surfaces() {
  static const std::vector<mesh::TriangleMesh> ms = [] {
    std::vector<mesh::TriangleMesh> out;
    for (long long n : {28000LL, 32000LL}) {
      auto s = generate::generate_genus_surface({.genus = 3, .target_vertices = n});
      if (!out.empty()) {
        const Eigen::Matrix3d r =
            Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
        for (auto& p : s.positions) p = 1.8 * (r * p) + Eigen::Vector3d(2, -1, 0.5);
      }
      out.emplace_back(std::move(s.positions), std::move(s.triangles));
    }
    return out;
  }();
  return ms;
}

const consistent::ConsistentResult& initial() {
  static const consistent::ConsistentResult r = [] {
    criteria::LengthCriterion length;
    return consistent::consistent_initial_decomposition({&surfaces()[0], &surfaces()[1]}, length);
  }();
  return r;
}

void BM_ConsistentInitialAndGreedy(benchmark::State& state) {
  criteria::LengthCriterion length;
  search::SearchResult r;
  double initial_seconds = 0;
  for (auto _ : state) {
    const consistent::ConsistentResult init =
        consistent::consistent_initial_decomposition({&surfaces()[0], &surfaces()[1]}, length);
    initial_seconds = init.seconds;
    search::SearchOptions options;
    options.move_guide = consistent::move_guides(init);  // as `tailor consistent`
    r = search::make_strategy("greedy")->run(search::make_state(init.decompositions), length,
                                             options, nullptr);
    // The const overload: the other (Debian's benchmark 1.7, asm "+r,m") garbles doubles.
    benchmark::DoNotOptimize(std::as_const(r.best.total_cost));
  }
  state.counters["vertices"] =
      static_cast<double>(surfaces()[0].n_vertices() + surfaces()[1].n_vertices());
  state.counters["initial_pd_s"] = initial_seconds;
  state.counters["search_s"] = r.seconds;
  state.counters["steps"] = r.accepted_steps;
  state.counters["evaluated"] = r.evaluated;
}
BENCHMARK(BM_ConsistentInitialAndGreedy)->Unit(benchmark::kMillisecond)->Iterations(2);

// Evaluates every move of `s` once (as a search step does); returns the count.
int evaluate_all(const search::SearchState& s) {
  criteria::LengthCriterion length;
  search::SearchDriver d(length, {}, nullptr);
  d.start(s);
  return static_cast<int>(d.expand(0).size());
}

// Moves per round, and seconds per move (summed over the surfaces' tasks).
void report_moves(benchmark::State& state, int moves) {
  state.counters["moves"] = moves;
  state.counters["seconds_per_move"] = benchmark::Counter(
      moves, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_SimultaneousMoves(benchmark::State& state) {
  const search::SearchState joint = search::make_state(initial().decompositions);
  int moves = 0;
  for (auto _ : state) moves = evaluate_all(joint);
  report_moves(state, moves);
}
BENCHMARK(BM_SimultaneousMoves)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_TwoSingleSurfaceMovesInParallel(benchmark::State& state) {
  const search::SearchState a = search::make_state({initial().decompositions[0]});
  const search::SearchState b = search::make_state({initial().decompositions[1]});
  int moves = 0;
  for (auto _ : state)
    tbb::parallel_invoke([&] { moves = evaluate_all(a); }, [&] { evaluate_all(b); });
  report_moves(state, moves);
}
BENCHMARK(BM_TwoSingleSurfaceMovesInParallel)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_TwoSingleSurfaceMovesInSequence(benchmark::State& state) {
  const search::SearchState a = search::make_state({initial().decompositions[0]});
  const search::SearchState b = search::make_state({initial().decompositions[1]});
  int moves = 0;
  for (auto _ : state) {
    moves = evaluate_all(a);
    evaluate_all(b);
  }
  report_moves(state, moves);
}
BENCHMARK(BM_TwoSingleSurfaceMovesInSequence)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace tailor
