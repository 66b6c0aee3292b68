// Benchmarks of the criteria's per-vertex fields: the principal-curvature fit
// behind the minima rule (a data-parallel OpenMP loop over vertices, 100K
// vertices) and vertex normals (an OpenMP loop over faces, 1M vertices), each
// at 1 thread (the serial loop) and at every core.
#include <benchmark/benchmark.h>

#include <omp.h>

#include "criteria/curvature.h"
#include "framework/generate/genus_surface.h"

namespace tailor {
namespace {

const mesh::TriangleMesh& surface_100k() {
  static const mesh::TriangleMesh m = [] {
    auto s = generate::generate_genus_surface({.genus = 3, .target_vertices = 100000});
    return mesh::TriangleMesh(std::move(s.positions), std::move(s.triangles));
  }();
  return m;
}

void BM_PrincipalCurvatures(benchmark::State& state) {
  const int threads = state.range(0) > 0 ? static_cast<int>(state.range(0)) : omp_get_num_procs();
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  const mesh::TriangleMesh& m = surface_100k();
  for (auto _ : state) {
    const criteria::PrincipalCurvatures k = criteria::principal_curvatures(m, {});
    benchmark::DoNotOptimize(k.k_min.data());
  }
  omp_set_num_threads(before);
  state.counters["threads"] = threads;
  state.counters["vertices"] = m.n_vertices();
}
BENCHMARK(BM_PrincipalCurvatures)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// Per-face area vectors (OpenMP) accumulated into vertex normals, at 1M vertices.
void BM_VertexNormals(benchmark::State& state) {
  static const mesh::TriangleMesh m = [] {
    auto s = generate::generate_genus_surface({.genus = 3, .target_vertices = 1000000});
    return mesh::TriangleMesh(std::move(s.positions), std::move(s.triangles));
  }();
  const int threads = state.range(0) > 0 ? static_cast<int>(state.range(0)) : omp_get_num_procs();
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  for (auto _ : state) benchmark::DoNotOptimize(criteria::vertex_normals(m).data());
  omp_set_num_threads(before);
  state.counters["threads"] = threads;
  state.counters["vertices"] = m.n_vertices();
}
BENCHMARK(BM_VertexNormals)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tailor
