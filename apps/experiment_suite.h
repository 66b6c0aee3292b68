// Experiment suites (`tailor experiment SUITE.json`): models and a grid (or
// an explicit list) of `tailor decompose` configurations; the jobs are their
// product, each with a stable id derived from its configuration and its
// input's SHA-256, so re-runs and partial runs line up. The format is
// documented in docs/experiments.md with a commented example in
// experiments/suites/.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tailor::apps {

struct ExperimentJob {
  std::string id;     // 12 hex digits of SHA-256(input sha, config, repeat)
  std::string model;  // absolute path
  std::string model_sha256;
  nlohmann::json config;  // the suite keys of this job (criterion, search, ...)
  int repeat = 0;
  /// The `tailor decompose` options of this job (without the model and --out).
  std::vector<std::string> arguments() const;
};

struct ExperimentSuite {
  std::string path;  // the suite file
  std::string name;
  int threads = 1;  // --threads of every job
  std::vector<ExperimentJob> jobs;
};

/// The configuration keys a suite may set, as `tailor decompose` options.
const std::vector<std::string>& experiment_config_keys();

/// Reads and checks the whole suite. \throw InvalidInput listing every problem
/// (one per line: unknown keys, missing models, bad values), ReadError when
/// the file cannot be read.
ExperimentSuite read_suite(const std::string& path);

}  // namespace tailor::apps
