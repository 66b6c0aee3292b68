// The options `decompose` and `consistent` share (criterion, search, kernel,
// pairing, cut system, threads, log, progress): one struct, registered on a
// CLI11 subcommand by one function, turned into the library's option structs
// by the functions below, so both commands accept and check them the same way.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <tbb/global_control.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "criteria/builtin.h"
#include "framework/pd/initial_decomposition.h"
#include "search/search.h"

namespace tailor::apps {

struct RunOptions {
  std::string criterion = "length";
  std::string criterion_config;  // JSON file with CriterionOptions
  double alpha_m = 1.0, alpha_s = 1.0;
  std::vector<double> symmetry_plane;
  std::string search = "greedy";
  search::SearchOptions search_options;
  std::string log_path;
  bool no_log = false;
  bool profile = false;  // DIR/profile.h5: every kernel call
  std::string kernel = "fast";
  std::string incremental = "on";
  std::string pairing = "nearest";
  int pairing_candidates = 3;
  int cut_roots = 4;
  std::string surgery_file;  // JSON surgery plan(s), see framework/consistent/surgery.h
  bool largest_component = false;
  bool reorient = false;
  int threads = 0;
  bool quiet = false;
};

/// Registers every shared option on `sub`, storing into `o`.
void add_run_options(CLI::App* sub, RunOptions& o);

/// The criterion options from --criterion-config and the flags (flags win).
/// \throw ReadError / InvalidInput with one line.
criteria::CriterionOptions criterion_options(const RunOptions& o, const CLI::App& app);
/// Search options (kernel included), checked. \throw InvalidInput.
search::SearchOptions search_options(const RunOptions& o);
/// Initial-decomposition options (kernel, pairing, cut roots), checked.
pd::InitialDecompositionOptions initial_options(const RunOptions& o);
/// The run's configuration as logged and written to the JSON outputs.
nlohmann::json run_config(const RunOptions& o, const criteria::Criterion& criterion,
                          const search::SearchOptions& sopts);
/// Limits TBB to --threads workers for its lifetime (none when 0).
std::unique_ptr<tbb::global_control> limit_threads(int threads);

}  // namespace tailor::apps
