// `mpirun -np N tailor experiment SUITE --out DIR`: the suite's jobs spread
// dynamically over N ranks (Open MPI). Rank 0 prepares DIR, hands out the
// pending jobs largest estimate first, runs jobs itself in between, gathers
// the results and prints the progress; every other rank asks for a job, runs
// it (the same child process as a local run) and asks again. Every rank reads
// the suite itself, so a job is named by its index. DIR must be on a file
// system all ranks share (each job writes its own folder). Without mpirun
// the command never touches MPI.
#pragma once

#include <string>

#include "apps/experiment_runner.h"

namespace tailor::apps {

/// Whether this process was started by mpirun/mpiexec (Open MPI or PMI
/// environment variables), so MPI must be initialized.
bool launched_by_mpirun();

/// MPI_Init / MPI_Finalize for its lifetime.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

/// Runs the suite over the session's ranks; the result is complete on rank
/// 0 (other ranks return what they ran). Call on every rank.
RunnerResult run_suite_mpi(ExperimentSuite& suite, const std::string& dir,
                           const RunnerOptions& options, const MpiSession& mpi);

}  // namespace tailor::apps
