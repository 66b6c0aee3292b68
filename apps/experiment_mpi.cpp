// The MPI job distribution (see experiment_mpi.h). Messages: a worker sends
// a JSON text {"index", "ok", "error", "seconds"} (index -1: ready, nothing
// finished) with tag kResult; rank 0 answers with one int, the next job's
// index or -1 (stop), tag kAssign. Rank 0 polls with MPI_Iprobe and a short
// sleep instead of a blocking receive, which would spin a core that the jobs
// need (Open MPI busy-waits in blocking calls).
#include "apps/experiment_mpi.h"

// The C API only: Open MPI's mpi.h would otherwise pull in the deprecated C++ bindings.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <deque>
#include <optional>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/core/error.h"
#include "framework/io/json_file.h"

namespace tailor::apps {

namespace {

constexpr int kResult = 1;
constexpr int kAssign = 2;
using Clock = std::chrono::steady_clock;

void send_result(int index, const JobOutcome& o) {
  const std::string text = nlohmann::json{
      {"index", index},
      {"ok", o.ok},
      {"error", o.error},
      {"seconds", o.seconds}}.dump();
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kResult, MPI_COMM_WORLD);
}

void worker(ExperimentSuite& suite, const std::string& dir, RunnerResult& result) {
  send_result(-1, {});
  for (;;) {
    int index = -1;
    MPI_Recv(&index, 1, MPI_INT, 0, kAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (index < 0) return;
    JobOutcome o;
    try {
      o = run_job(suite, suite.jobs[index], dir);
    } catch (const std::exception& e) {  // e.g. the job could not be started: a failed job
      o = {.ok = false, .error = e.what()};
    }
    ++result.ran;
    if (!o.ok) ++result.failed;
    send_result(index, o);
  }
}

}  // namespace

bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

MpiSession::MpiSession() {
  MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

RunnerResult run_suite_mpi(ExperimentSuite& suite, const std::string& dir,
                           const RunnerOptions& options, const MpiSession& mpi) {
  RunnerResult result;
  // Rank 0 prepares DIR and the generated models and tells the others
  // whether it could (so a bad DIR ends every rank, not just rank 0).
  int prepared = 1;
  std::string why;
  std::optional<FolderLock> lock;  // rank 0 holds it for the whole run
  if (mpi.rank() == 0) try {
      lock.emplace(prepare_run_folder(suite, dir, options.shard));
    } catch (const std::exception& e) {
      prepared = 0;
      why = e.what();
    }
  MPI_Bcast(&prepared, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!prepared) {
    if (mpi.rank() == 0) throw InvalidInput(why);
    result.failed = -1;  // nothing ran; rank 0 reports why
    return result;
  }
  if (mpi.rank() != 0) {
    prepare_models(suite, dir);  // only sets the paths: rank 0 wrote the files
    worker(suite, dir, result);
    return result;
  }
  auto say = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  const std::vector<const ExperimentJob*> todo =
      pending_jobs(suite, dir, options.retry_failed, &result);
  if (result.skipped > 0)
    say(fmt::format("experiment: {} of {} jobs already finished (skipped)", result.skipped,
                    result.total));
  std::deque<int> queue;
  for (const ExperimentJob* j : todo) queue.push_back(static_cast<int>(j - suite.jobs.data()));
  const auto t0 = Clock::now();
  auto finished = [&](int index, const JobOutcome& o) {
    say(count_finished(result, suite.jobs[index], o,
                       std::chrono::duration<double>(Clock::now() - t0).count()));
  };
  // Rank 0's own job, run alongside the hand-out.
  int own = -1;
  pid_t own_pid = 0;
  auto own_start = Clock::now();
  int workers = mpi.size() - 1;
  while (workers > 0 || own >= 0 || !queue.empty()) {
    bool busy = false;
    if (own < 0 && !queue.empty()) {
      own = queue.front();
      queue.pop_front();
      own_start = Clock::now();
      try {
        own_pid = start_job(suite, suite.jobs[own], dir);
      } catch (const std::exception& e) {  // a job that cannot start is a failed job
        finished(own, {.ok = false, .error = e.what()});
        own = -1;
        continue;
      }
    }
    if (own >= 0) {
      int status = 0;
      rusage usage{};
      if (wait4(own_pid, &status, WNOHANG, &usage) == own_pid) {
        finished(own, record_job(suite, suite.jobs[own], dir, status, usage.ru_maxrss,
                                 std::chrono::duration<double>(Clock::now() - own_start).count()));
        own = -1;
        busy = true;
      }
    }
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kResult, MPI_COMM_WORLD, &flag, &st);
    if (flag) {
      busy = true;
      int count = 0;
      MPI_Get_count(&st, MPI_CHAR, &count);
      std::string text(static_cast<std::size_t>(count), '\0');
      MPI_Recv(text.data(), count, MPI_CHAR, st.MPI_SOURCE, kResult, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      const nlohmann::json msg = io::parse_json(text, "a worker's result");
      const int index = msg.value("index", -1);
      if (index >= 0)
        finished(index, {.ok = msg.value("ok", false),
                         .error = msg.value("error", ""),
                         .seconds = msg.value("seconds", 0.0)});
      int next = -1;
      if (!queue.empty()) {
        next = queue.front();
        queue.pop_front();
      } else {
        --workers;
      }
      MPI_Send(&next, 1, MPI_INT, st.MPI_SOURCE, kAssign, MPI_COMM_WORLD);
    }
    if (!busy) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return result;
}

}  // namespace tailor::apps
