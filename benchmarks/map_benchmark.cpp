// Benchmarks of the cross-surface map (paper §5; Table 2 gives 47.5 s for the
// whole genus-3 pipeline at ~28K vertices per surface): the whole pipeline
// (consistent initial decomposition, joint greedy search, both maps with
// Ceres-optimized hexagons, smoothing) for a generated genus-3 chain of ~30K
// vertices and a bent, tapered one of ~28K; the map alone on the searched
// decompositions per hexagon layout; and the corner optimization per
// half-patch pair (counters: mean and max seconds of the pairs), the map with
// the composed refinement off and on (its seconds, the certificate); the
// per-triangle map metrics at 1 thread and at every core.
#include <benchmark/benchmark.h>
#include <utility>

#include <algorithm>

#include <omp.h>
#include <Eigen/Geometry>

#include "criteria/builtin.h"
#include "framework/consistent/consistent_decomposition.h"
#include "framework/generate/genus_surface.h"
#include "framework/map/cross_map.h"
#include "framework/map/map_metrics.h"
#include "search/search.h"

namespace tailor {
namespace {

const std::vector<mesh::TriangleMesh>& pair_of_surfaces() {
  static const std::vector<mesh::TriangleMesh> ms = [] {
    std::vector<mesh::TriangleMesh> out;
    for (const generate::GenusSurfaceOptions& o :
         {generate::GenusSurfaceOptions{.genus = 3, .target_vertices = 30000},
          generate::GenusSurfaceOptions{
              .genus = 3, .target_vertices = 28000, .bend_degrees = 45, .taper = 0.15}}) {
      auto s = generate::generate_genus_surface(o);
      out.emplace_back(std::move(s.positions), std::move(s.triangles));
    }
    return out;
  }();
  return ms;
}

struct Decomposed {
  std::vector<pd::Decomposition> decompositions;
  consistent::Similarity b_to_a;
  bool guided = false;  // B arc-guided: its seams follow A's, as in `tailor map`
};

Decomposed decompose_and_search() {
  criteria::LengthCriterion length;
  const auto& ms = pair_of_surfaces();
  consistent::ConsistentResult init =
      consistent::consistent_initial_decomposition({&ms[0], &ms[1]}, length);
  search::SearchOptions options;
  options.move_guide = consistent::move_guides(init);  // as `tailor consistent`
  const search::SearchResult r = search::make_strategy("greedy")->run(
      search::make_state(std::move(init.decompositions)), length, options, nullptr);
  return {{r.best_surface(0), r.best_surface(1)},
          init.correspondence.surfaces[1].to_first,
          init.correspondence.surfaces[1].arc_guided};
}

const Decomposed& searched() {
  static const Decomposed d = decompose_and_search();
  return d;
}

map::CrossMap run_map(const Decomposed& d, map::HexagonLayout layout,
                      int composed_iterations = -1) {
  const auto& ms = pair_of_surfaces();
  map::MapSurface a{.decomposition = &d.decompositions[0], .input = &ms[0]};
  map::MapSurface b{.decomposition = &d.decompositions[1], .input = &ms[1]};
  map::CrossMapOptions options;
  options.layout = layout;
  if (composed_iterations >= 0) options.composed.max_iterations = composed_iterations;
  options.guide_seams = d.guided;
  return map::compute_cross_map(a, b, d.b_to_a, options);
}

void report(benchmark::State& state, const map::CrossMap& m) {
  state.counters["flipped"] = m.a_to_b.metrics.flipped + m.b_to_a.metrics.flipped;
  state.counters["unmapped"] = m.a_to_b.metrics.unmapped + m.b_to_a.metrics.unmapped;
  state.counters["sym_dirichlet"] = m.a_to_b.metrics.symmetric_dirichlet;
  double sum = 0, worst = 0;
  int n = 0;
  for (const auto& h : m.half_patches)
    if (!h.optimization.termination.empty()) {
      sum += h.optimization.seconds;
      worst = std::max(worst, h.optimization.seconds);
      ++n;
    }
  if (n > 0) {
    state.counters["ceres_mean_s"] = sum / n;
    state.counters["ceres_max_s"] = worst;
  }
  // The composed refinement (its seconds per half-patch) and the certificate.
  double composed = 0, composed_worst = 0, overlap = 0;
  for (const auto& h : m.half_patches) {
    composed += h.composed.seconds;
    composed_worst = std::max(composed_worst, h.composed.seconds);
    overlap = std::max(overlap, h.domain_overlap);
  }
  if (!m.half_patches.empty()) {
    state.counters["composed_mean_s"] = composed / static_cast<double>(m.half_patches.size());
    state.counters["composed_max_s"] = composed_worst;
  }
  state.counters["domain_overlap"] = overlap;
  state.counters["sym_dirichlet_b_to_a"] = m.b_to_a.metrics.symmetric_dirichlet;
}

void BM_MapPipelineGenus3(benchmark::State& state) {
  map::CrossMap m;
  for (auto _ : state) {
    const Decomposed d = decompose_and_search();
    m = run_map(d, map::HexagonLayout::Optimized);
    benchmark::DoNotOptimize(m.a_to_b.position.data());
  }
  state.counters["vertices"] =
      static_cast<double>(pair_of_surfaces()[0].n_vertices() + pair_of_surfaces()[1].n_vertices());
  report(state, m);
}
BENCHMARK(BM_MapPipelineGenus3)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_MapOnlyGenus3(benchmark::State& state) {
  const auto layout = map::kAllHexagonLayouts[state.range(0)];
  state.SetLabel(map::to_string(layout));
  map::CrossMap m;
  for (auto _ : state) {
    m = run_map(searched(), layout);
    benchmark::DoNotOptimize(m.a_to_b.position.data());
  }
  report(state, m);
}
BENCHMARK(BM_MapOnlyGenus3)->Unit(benchmark::kMillisecond)->DenseRange(0, 2)->Iterations(2);

// The map alone with the composed refinement off (0) and at its default
// (30 iterations per half-patch): its cost and its effect, in one run.
void BM_MapComposedGenus3(benchmark::State& state) {
  const int iterations = static_cast<int>(state.range(0));
  state.SetLabel(iterations == 0 ? "composed off" : "composed on");
  map::CrossMap m;
  for (auto _ : state) {
    m = run_map(searched(), map::HexagonLayout::Optimized, iterations);
    benchmark::DoNotOptimize(m.a_to_b.position.data());
  }
  report(state, m);
}
BENCHMARK(BM_MapComposedGenus3)->Unit(benchmark::kMillisecond)->Arg(0)->Arg(30)->Iterations(2);

// The per-triangle map metrics (an OpenMP loop over faces) at 1M vertices, at
// 1 thread (the serial loop) and at every core: a generated surface mapped
// onto a rotated, anisotropically scaled copy of itself.
void BM_MapMetrics(benchmark::State& state) {
  static const mesh::TriangleMesh m = [] {
    auto s = generate::generate_genus_surface({.genus = 3, .target_vertices = 1000000});
    return mesh::TriangleMesh(std::move(s.positions), std::move(s.triangles));
  }();
  static const std::vector<Eigen::Vector3d> image = [] {
    const Eigen::Matrix3d a = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                              Eigen::Vector3d(1.3, 0.9, 1.1).asDiagonal();
    std::vector<Eigen::Vector3d> out;
    for (const auto& p : m.positions()) out.push_back(a * p);
    return out;
  }();
  static const std::vector<mesh::Index> image_face = [] {
    std::vector<mesh::Index> out(m.n_vertices());
    for (mesh::Index v = 0; v < m.n_vertices(); ++v)
      out[v] = mesh::TriangleMesh::face(m.vertex_halfedge(v));
    return out;
  }();
  const int threads = state.range(0) > 0 ? static_cast<int>(state.range(0)) : omp_get_num_procs();
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  map::MapMetrics metrics;
  for (auto _ : state) {
    metrics =
        map::map_metrics(m.positions(), m.triangles(), image, image_face, image, m.triangles());
    // The const overload: the other (Debian's benchmark 1.7, asm "+r,m") garbles doubles.
    benchmark::DoNotOptimize(std::as_const(metrics.symmetric_dirichlet));
  }
  omp_set_num_threads(before);
  state.counters["threads"] = threads;
  state.counters["faces"] = m.n_faces();
  state.counters["flipped"] = metrics.flipped;
}
BENCHMARK(BM_MapMetrics)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tailor
