// Benchmarks of connectivity building (halfedge construction) and of the
// full input check (manifoldness, orientation, components) at 10K, 100K and
// 1M vertices, on generated surfaces.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "framework/generate/genus_surface.h"
#include "framework/mesh/mesh_check.h"
#include "framework/topology/topology.h"

namespace tailor {
namespace {

const generate::GeneratedSurface& surface(std::int64_t n) {
  static std::map<std::int64_t, std::unique_ptr<generate::GeneratedSurface>> cache;
  auto& slot = cache[n];
  if (!slot)
    slot = std::make_unique<generate::GeneratedSurface>(
        generate::generate_genus_surface({.genus = 3, .target_vertices = n}));
  return *slot;
}

void BM_BuildConnectivity(benchmark::State& state) {
  const auto& s = surface(state.range(0));
  for (auto _ : state) {
    mesh::TriangleMesh m(s.positions, s.triangles);
    benchmark::DoNotOptimize(m.n_edges());
  }
  state.counters["vertices"] = static_cast<double>(s.positions.size());
}
BENCHMARK(BM_BuildConnectivity)
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond);

void BM_CheckMesh(benchmark::State& state) {
  const auto& s = surface(state.range(0));
  mesh::PolygonSoup soup;
  for (const auto& p : s.positions) soup.points.push_back({p.x(), p.y(), p.z()});
  for (const auto& t : s.triangles) {
    const std::int64_t ids[3] = {t[0], t[1], t[2]};
    soup.add_face(ids, 3);
  }
  for (auto _ : state) {
    mesh::MeshCheckResult r = mesh::check_mesh(soup);
    benchmark::DoNotOptimize(r.ok());
  }
  state.counters["vertices"] = static_cast<double>(s.positions.size());
}
BENCHMARK(BM_CheckMesh)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

void BM_Topology(benchmark::State& state) {
  const auto& s = surface(state.range(0));
  const mesh::TriangleMesh m(s.positions, s.triangles);
  for (auto _ : state) benchmark::DoNotOptimize(topology::compute_topology(m).type.genus);
  state.counters["vertices"] = static_cast<double>(s.positions.size());
}
BENCHMARK(BM_Topology)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tailor
