// Experiment suites (`tailor experiment SUITE.json`): models (or tuples of
// models for `consistent` and `map` suites) and a grid (or an explicit list)
// of configurations; the jobs are their product, each with a stable id
// derived from its configuration and its inputs' SHA-256, so re-runs and
// partial runs line up. The format is
// documented in docs/experiments.md with a commented example in
// experiments/suites/.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tailor::apps {

/// One input mesh of a job.
struct JobInput {
  std::string path;  // absolute (of a generated model: set by prepare_models)
  /// A file's SHA-256; for a generated model, the SHA-256 of its generator
  /// parameters (the generator is deterministic), known before it exists.
  std::string sha256;
  /// Generated models: the `tailor generate` parameters (genus, vertices,
  /// bend, taper) and the file name under DIR/models/; null for files.
  nlohmann::json generate;
  std::string generated_name;
  /// Work estimate: V x max(1, genus), from the generator parameters or the
  /// file's header (OFF, PLY), else its size.
  double cost_estimate = 0;
  std::string name() const;  // the file name
};

struct ExperimentJob {
  std::string id;  // 12 hex digits of SHA-256(input sha, config, repeat)
  /// The `tailor` command a job runs: decompose (one input), consistent
  /// (two or more), map (two).
  std::string command = "decompose";
  std::vector<JobInput> inputs;
  /// The input's SHA-256; for several inputs the SHA-256 of theirs, joined.
  std::string model_sha256;
  nlohmann::json config;  // the suite keys of this job (criterion, search, ...)
  int repeat = 0;
  /// The inputs' file names, joined by '+' (the summary's model column).
  std::string label() const;
  /// Largest-first scheduling: the sum of the inputs' estimates.
  double cost_estimate() const;
  /// The command's options of this job (without the inputs and --out).
  std::vector<std::string> arguments() const;
};

struct ExperimentSuite {
  std::string path;  // the suite file
  std::string name;
  std::string command = "decompose";  // of every job
  int threads = 1;                    // --threads of every job
  std::vector<ExperimentJob> jobs;
};

/// Writes every generated model of the suite into DIR/models/ (atomically;
/// an existing file is kept) and sets the jobs' model paths.
void prepare_models(ExperimentSuite& suite, const std::string& dir);

/// The configuration keys a suite may set (every command's), as options.
const std::vector<std::string>& experiment_config_keys();

/// The most jobs a suite may make unless it sets "max_jobs" (or the command
/// line --max-jobs): each listed job takes about 1.3 KB before anything runs.
inline constexpr int kMaxSuiteJobs = 100000;
/// The largest "max_jobs" / --max-jobs accepted (about 13 GB of job list).
inline constexpr int kMaxSuiteJobsCeiling = 10000000;

/// Reads and checks the whole suite. The number of jobs (models x
/// configurations x repeats) is counted before any is formed and refused
/// above `max_jobs` (0: the suite's "max_jobs", default kMaxSuiteJobs).
/// \throw InvalidInput listing the problems (one per line: unknown keys,
/// missing models, bad values; the first 10, then "... and K more problems"),
/// or one line for too many jobs; ReadError when the file cannot be read.
ExperimentSuite read_suite(const std::string& path, int max_jobs = 0);

}  // namespace tailor::apps
