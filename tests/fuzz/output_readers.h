// The readers of Tailor's own formats as the CLI calls them, one function per
// reader taking a file: shared by the libFuzzer targets (output_fuzz.cpp) and
// the regular test that reads every seed of tests/fuzz/corpus/ (tests/io/
// fuzz_corpus_test.cpp). Each returns normally or throws tailor::ReadError or
// tailor::InvalidInput; anything else is a bug.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>

#include "apps/experiment_suite.h"
#include "apps/map_file_checks.h"
#include "framework/consistent/consistent_decomposition.h"
#include "framework/consistent/surgery.h"
#include "framework/core/error.h"
#include "framework/io/guarded_read.h"
#include "framework/io/hdf5_file.h"
#include "framework/io/json_file.h"
#include "framework/pd/cut_system.h"
#include "framework/pd/decomposition_io.h"
#include "search/trajectory_log.h"

namespace tailor::fuzz {

/// The readers, in the order of TAILOR_FUZZ_READER (1-based) and of the
/// folders of tests/fuzz/corpus/; `file` is the name the input is given.
struct OutputReader {
  std::string_view name;
  std::string_view file;
  void (*read)(const std::string& path);
};

// The guarded child's limits here: well inside the fuzzers' 3 s per input
// and their memory limit (the CLI's are 60 s of CPU, 6 GiB).
inline constexpr io::GuardLimits kGuardLimits{
    .extra_address_space = std::uint64_t{2} << 30, .cpu_seconds = 1, .wall_seconds = 2};

inline void read_decomposition(const std::string& path) { (void)pd::read_decomposition_json(path); }

// As `consistent --correspondence` reads it.
inline void read_correspondence(const std::string& path) {
  const nlohmann::json j = io::read_json_file(path, "correspondence file");
  (void)consistent::Correspondence::from_json(j);
}

// One plan for one surface, or one per surface of two.
inline void read_surgery(const std::string& path) {
  for (int n : {1, 2}) {
    try {
      (void)consistent::read_surgery_file(path, n);
    } catch (const InvalidInput&) {
      if (n == 2) throw;  // the other surface count may still read
    }
  }
}

inline void read_loops(const std::string& path) { (void)pd::read_loops_file(path); }

// A small job limit: the suite's own "max_jobs" is what is read, and a large
// grid must be refused before it is listed.
inline void read_suite(const std::string& path) {
  const apps::ExperimentSuite s = apps::read_suite(path, 2000);
  for (const auto& job : s.jobs) (void)job.arguments();
}

// The mesh and attributes of up to 4 surfaces, up to 4 steps of 2, and the
// candidates, as `tailor validate FILE.h5` reads them.
inline void read_trajectory(const std::string& path) {
  io::guard_hdf5_file(path, kGuardLimits);  // as the CLI: libhdf5 may crash on a corrupt file
  const search::TrajectoryContents t = search::read_trajectory_mesh(path, 0);
  for (int s = 1; s < std::min(t.n_surfaces, 4); ++s) (void)search::read_trajectory_mesh(path, s);
  for (int k = 0; k < std::min(t.n_steps, 4); ++k)
    for (int s = 0; s < std::min(t.n_surfaces, 2); ++s)
      (void)search::read_trajectory_step(path, k, s);
  (void)search::read_trajectory_candidates(path);
}

// Both directions, as view / morph / validate read them, against meshes of
// the size the file suggests (rows of a_to_b/position) so that the face and
// value checks are reached; every direction is tried, the first refusal is
// thrown.
inline void read_map(const std::string& path) {
  io::guard_hdf5_file(path, kGuardLimits);
  const io::H5Reader h5(path);
  std::size_t rows = 4, cols = 0;
  if (h5.has("a_to_b/position")) (void)h5.read_f64("a_to_b/position", &rows, &cols);
  const auto source = static_cast<std::int64_t>(rows);
  std::exception_ptr first;
  for (const char* group : {"a_to_b", "b_to_a"})
    for (bool barycentric : {true, false}) {
      try {
        (void)apps::read_map_direction(h5, path, group, source, 2 * source + 4, barycentric);
      } catch (const ReadError&) {
        if (!first) first = std::current_exception();
      }
    }
  if (first) std::rethrow_exception(first);
}

inline constexpr std::array<OutputReader, 7> kOutputReaders = {{
    {"decomposition", "decomposition.json", read_decomposition},
    {"correspondence", "correspondence.json", read_correspondence},
    {"surgery", "surgery.json", read_surgery},
    {"loops", "loops.txt", read_loops},
    {"suite", "suite.json", read_suite},
    {"trajectory", "trajectory.h5", read_trajectory},
    {"map", "map.h5", read_map},
}};

}  // namespace tailor::fuzz
