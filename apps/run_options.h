// The options `decompose` and `consistent` share (criterion, search, kernel,
// pairing, cut system, threads, log, progress): one struct, registered on a
// CLI11 subcommand by one function, turned into the library's option structs
// by the functions below, so both commands accept and check them the same way.
#pragma once

#include <map>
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
  std::string criterion_config;  // JSON file with criterion options
  /// Text of every plugin option flag given (key -> value); the flags are
  /// derived from the criteria's and strategies' registrations.
  std::map<std::string, std::string> plugin_flags;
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

/// The chosen criterion's options from --criterion-config and the flags
/// (flags win), complete with defaults. A file may hold options of other
/// criteria (ignored); a flag of an option the criterion does not have is
/// ignored with a warning. \throw ReadError / InvalidInput with one line.
nlohmann::json criterion_options(const RunOptions& o, const CLI::App& app);
/// The chosen strategy's options from the flags, complete with defaults
/// (flags of other strategies' options: ignored with a warning).
nlohmann::json strategy_options(const RunOptions& o, const CLI::App& app);
/// Search options (kernel included), checked. \throw InvalidInput.
search::SearchOptions search_options(const RunOptions& o);

/// The value of an on|off flag. \throw InvalidInput (one line, naming the flag) otherwise.
bool parse_on_off(const std::string& value, const std::string& flag);
/// Initial-decomposition options (kernel, pairing, cut roots), checked.
pd::InitialDecompositionOptions initial_options(const RunOptions& o);
/// The run's configuration as logged and written to the JSON outputs.
nlohmann::json run_config(const RunOptions& o, const criteria::Criterion& criterion,
                          const nlohmann::json& criterion_options,
                          const nlohmann::json& strategy_options,
                          const search::SearchOptions& sopts);
/// Limits TBB to --threads workers for its lifetime (none when 0).
std::unique_ptr<tbb::global_control> limit_threads(int threads);

}  // namespace tailor::apps
