// Running an experiment suite's jobs: each job is a `tailor decompose` child
// process (so a crash or a bad model stays that job's failure), at most
// `parallel` at a time, writing DIR/jobs/<id>.partial/ and renaming it to
// DIR/jobs/<id>/ once its job.json (status, exit code, error, seconds, peak
// RSS) is written. A re-run skips the jobs whose job.json says finished with
// the same configuration and input SHA-256, and redoes interrupted ones.
// The same pieces run a job on an MPI rank (experiment_mpi.h).
#pragma once

#include <sys/types.h>

#include <functional>
#include <string>
#include <vector>

#include "apps/experiment_suite.h"

namespace tailor::apps {

struct RunnerOptions {
  int parallel = 1;                                  // jobs at a time
  bool retry_failed = false;                         // run recorded failures again
  std::function<void(const std::string&)> progress;  // one line per event; may be empty
  /// "K/N" for `--shard K/N` (shards share DIR, see FolderLock), else "".
  std::string shard;
};

/// The lock a runner holds on its output folder for the whole run, so two
/// runners never run the same jobs: flock(2) on DIR/.lock, exclusive for a
/// whole suite, shared for a shard, which also holds DIR/.lock.shard-K-of-N
/// exclusively (different shards may share DIR, the same shard twice may
/// not). Released by the kernel when the process ends, even when killed; the
/// files (holding the holder's pid) stay. Under MPI only rank 0 holds it.
class FolderLock {
 public:
  /// \throw InvalidInput "DIR: another `tailor experiment` (pid P) is running into this
  /// folder ..." when it is held.
  FolderLock(const std::string& dir, const std::string& shard);
  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&&) = delete;
  FolderLock(const FolderLock&) = delete;
  ~FolderLock();

 private:
  int whole_ = -1, shard_ = -1;
};

struct RunnerResult {
  int total = 0, skipped = 0, ran = 0, failed = 0;  // failed: among all jobs, recorded or new
  bool interrupted = false;                         // SIGINT / SIGTERM stopped the run
  double seconds = 0;
  /// Cost estimates (ExperimentJob::cost_estimate) of the pending jobs and of
  /// those finished in this run, for the ETA.
  double pending_estimate = 0, finished_estimate = 0;
};

/// Refuses an experiment folder DIR holding a symbolic link anywhere an
/// experiment writes (DIR/jobs, a job's folder or a file in it, summary.tsv,
/// summary.md, suite.json, .lock, models/, pictures/: every entry down to
/// DIR/*/*/*, links not followed): an experiment writes no output through a
/// link, so a planted DIR/jobs -> elsewhere cannot make it write elsewhere.
/// DIR itself may be a link (the user's choice). Nothing when DIR is absent.
/// \throw InvalidInput "DIR/jobs: is a symbolic link (to T); ..." (one line).
void refuse_links_in_experiment_folder(const std::string& dir);

/// Locks DIR (FolderLock), creates DIR/jobs, writes DIR/suite.json (the
/// suite as run) and the generated models; the lock is held until the result
/// is destroyed. \throw InvalidInput when DIR cannot be used (holds a link,
/// refuse_links_in_experiment_folder) or is locked.
FolderLock prepare_run_folder(ExperimentSuite& suite, const std::string& dir,
                              const std::string& shard);

/// The jobs still to run, largest cost estimate first (ties by id); counts
/// the total, the skipped ones and the recorded failures among them into
/// *result.
std::vector<const ExperimentJob*> pending_jobs(const ExperimentSuite& suite, const std::string& dir,
                                               bool retry_failed, RunnerResult* result);

/// A finished job as recorded in its job.json.
struct JobOutcome {
  bool ok = false;
  std::string error;
  double seconds = 0;
};

/// Starts a job's process (its output in DIR/jobs/<id>.partial/).
pid_t start_job(const ExperimentSuite& suite, const ExperimentJob& job, const std::string& dir);
/// Records a job whose process ended with wait status `status` and usage
/// `peak_rss_kb`: writes job.json and renames the .partial folder into place.
JobOutcome record_job(const ExperimentSuite& suite, const ExperimentJob& job,
                      const std::string& dir, int status, long peak_rss_kb, double seconds);
/// start_job, wait, record_job.
JobOutcome run_job(const ExperimentSuite& suite, const ExperimentJob& job, const std::string& dir);

/// Counts a job finished in this run into `counts` and returns its progress
/// line. The ETA scales the elapsed time by the cost estimates of the jobs
/// left over those finished, so largest-first order does not inflate it.
std::string count_finished(RunnerResult& counts, const ExperimentJob& job,
                           const JobOutcome& outcome, double elapsed);

/// Orders jobs largest cost estimate first (ties by id): the run order.
void sort_largest_first(std::vector<const ExperimentJob*>& jobs);

/// Runs every pending job locally, `options.parallel` at a time. On SIGINT
/// or SIGTERM the running jobs are stopped and left as .partial folders
/// (redone by the next run), and the result says interrupted.
RunnerResult run_suite(ExperimentSuite& suite, const std::string& dir,
                       const RunnerOptions& options);

}  // namespace tailor::apps
