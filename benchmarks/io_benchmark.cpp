// Benchmarks of the mesh readers: a torus grid of ~10K, ~100K and ~1M
// vertices is written once as binary PLY and ASCII OFF into a temporary
// folder, then read_ply and read_off are timed on each.
#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>
#include <system_error>

#include <benchmark/benchmark.h>

#include "framework/io/read_mesh.h"
#include "framework/io/write_mesh.h"

namespace {

/// A closed torus of nu x nv vertices (2 nu nv triangles).
void torus_grid(int nu, int nv, std::vector<Eigen::Vector3d>& positions,
                std::vector<std::array<tailor::mesh::Index, 3>>& triangles) {
  constexpr double kMajor = 3.0, kMinor = 1.0;
  positions.clear();
  triangles.clear();
  positions.reserve(static_cast<std::size_t>(nu) * nv);
  triangles.reserve(2 * static_cast<std::size_t>(nu) * nv);
  for (int i = 0; i < nu; ++i) {
    const double a = 2 * std::numbers::pi * i / nu;
    for (int j = 0; j < nv; ++j) {
      const double b = 2 * std::numbers::pi * j / nv;
      positions.emplace_back((kMajor + kMinor * std::cos(b)) * std::cos(a),
                             (kMajor + kMinor * std::cos(b)) * std::sin(a), kMinor * std::sin(b));
    }
  }
  auto id = [&](int i, int j) { return static_cast<tailor::mesh::Index>((i % nu) * nv + j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
}

/// Writes the test files on first use and removes the folder at exit.
class BenchFiles {
 public:
  BenchFiles()
      : dir_(std::filesystem::temp_directory_path() /
             ("tailor-io-bench-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(dir_);
  }
  ~BenchFiles() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  /// Path of the file for a mesh of about n vertices; ext is ".ply" or ".off".
  std::string get(std::int64_t n, const std::string& ext) {
    const std::string key = std::to_string(n) + ext;
    if (auto it = paths_.find(key); it != paths_.end()) return it->second;
    const int nu = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
    const int nv = static_cast<int>(n / nu);
    std::vector<Eigen::Vector3d> positions;
    std::vector<std::array<tailor::mesh::Index, 3>> triangles;
    torus_grid(nu, nv, positions, triangles);
    const std::string path = (dir_ / ("torus_" + key)).string();
    if (ext == ".ply")
      tailor::io::write_ply(path, positions, triangles);
    else
      tailor::io::write_off(path, positions, triangles);
    paths_[key] = path;
    return path;
  }

 private:
  std::filesystem::path dir_;
  std::map<std::string, std::string> paths_;
};

BenchFiles& files() {
  static BenchFiles f;
  return f;
}

void report(benchmark::State& state, const tailor::mesh::PolygonSoup& soup) {
  state.counters["vertices"] = static_cast<double>(soup.points.size());
  state.counters["faces"] = static_cast<double>(soup.n_faces());
}

void BM_ReadPlyBinary(benchmark::State& state) {
  const std::string path = files().get(state.range(0), ".ply");
  tailor::mesh::PolygonSoup soup;
  for (auto _ : state) {
    soup = tailor::io::read_ply(path);
    benchmark::DoNotOptimize(soup.points.data());
  }
  report(state, soup);
}
BENCHMARK(BM_ReadPlyBinary)
    ->Arg(10'000)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Unit(benchmark::kMillisecond);

void BM_ReadOffAscii(benchmark::State& state) {
  const std::string path = files().get(state.range(0), ".off");
  tailor::mesh::PolygonSoup soup;
  for (auto _ : state) {
    soup = tailor::io::read_off(path);
    benchmark::DoNotOptimize(soup.points.data());
  }
  report(state, soup);
}
BENCHMARK(BM_ReadOffAscii)
    ->Arg(10'000)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
