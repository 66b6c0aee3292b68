// Running an experiment suite's jobs: each job is a `tailor decompose` child
// process (so a crash or a bad model stays that job's failure), at most
// `parallel` at a time, writing DIR/jobs/<id>.partial/ and renaming it to
// DIR/jobs/<id>/ once its job.json (status, exit code, error, seconds, peak
// RSS) is written. A re-run skips the jobs whose job.json says finished with
// the same configuration and input SHA-256, and redoes interrupted ones.
#pragma once

#include <functional>
#include <string>

#include "apps/experiment_suite.h"

namespace tailor::apps {

struct RunnerOptions {
  int parallel = 1;                                  // jobs at a time
  bool retry_failed = false;                         // run recorded failures again
  std::function<void(const std::string&)> progress;  // one line per event; may be empty
};

struct RunnerResult {
  int total = 0, skipped = 0, ran = 0, failed = 0;  // failed: among all jobs, recorded or new
  double seconds = 0;
};

/// \throw InvalidInput when DIR cannot be used.
RunnerResult run_suite(const ExperimentSuite& suite, const std::string& dir,
                       const RunnerOptions& options);

}  // namespace tailor::apps
