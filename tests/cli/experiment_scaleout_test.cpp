// One suite, run every way `tailor experiment` can run it, gives the same
// summary (all columns but timings): serially, with --jobs 2, over 3 MPI
// ranks (mpirun, oversubscribed on a 2-core machine), as two --shard halves
// into one folder, and after the run was killed mid-way (its whole process
// group, SIGKILL) or stopped (SIGTERM to the runner) and then resumed. The
// suite is a few shared models x 2 criteria x 2 strategies when ../shared is
// there, else generated surfaces.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

// The suite file (its models are shared ones when present) and its number of jobs.
std::pair<fs::path, std::size_t> write_suite(const fs::path& dir) {
  std::string models;
  std::size_t n_models = 2;
  const auto shared = shared_models_dir();
  if (shared && fs::exists(*shared / "eight.off") && fs::exists(*shared / "joint_small.off") &&
      fs::exists(*shared / "double_torus_coarse.off")) {
    for (const char* m : {"eight.off", "joint_small.off", "double_torus_coarse.off"})
      models += fmt::format("{}\"{}\"", models.empty() ? "" : ", ", (*shared / m).string());
    n_models = 3;
  } else {
    models = R"({"generate": {"genus": [2, 3], "vertices": 1500}})";
  }
  const fs::path suite = dir / "suite.json";
  write_text(suite, fmt::format(R"({{"name": "scaleout", "models": [{}],
      "grid": {{"criterion": ["length", "minima"], "search": ["greedy", "beam"]}},
      "threads": 1}})",
                                models));
  return {suite, n_models * 4};
}

std::string experiment(const fs::path& suite, const fs::path& out, const std::string& extra) {
  return fmt::format("{} experiment {} --out {} --no-plots {}", TAILOR_CLI, suite.string(),
                     out.string(), extra);
}

int finished_jobs(const fs::path& out) {
  int n = 0;
  if (!fs::exists(out / "jobs")) return 0;
  for (const auto& e : fs::directory_iterator(out / "jobs"))
    if (e.path().extension() != ".partial" && fs::exists(e.path() / "job.json")) ++n;
  return n;
}

// Starts the run in its own process group; returns the group (= its pid).
pid_t start_background(const std::string& command, const fs::path& log) {
  const fs::path pidfile = log.string() + ".pid";
  const auto r = run_shell(fmt::format("setsid sh -c 'echo $$ > {}; exec {}' > {} 2>&1 &",
                                       pidfile.string(), command, log.string()));
  EXPECT_EQ(r.exit_code, 0);
  for (int i = 0; i < 500 && !fs::exists(pidfile); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::ifstream in(pidfile);
  pid_t pid = 0;
  in >> pid;
  return pid;
}

// Waits until `out` has at least `n` finished jobs (or the run ended).
void wait_for_jobs(const fs::path& out, int n, pid_t pid) {
  for (int i = 0; i < 3000 && finished_jobs(out) < n && kill(pid, 0) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

TEST(ExperimentScaleOut, EveryWayOfRunningGivesTheSameSummary) {
  const fs::path dir = scratch_dir("experiment_scaleout");
  const auto [suite, n_jobs] = write_suite(dir);
  const fs::path serial = dir / "serial";
  const auto r = run_shell(experiment(suite, serial, "--jobs 1"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto reference = without_timings(read_tsv(serial / "summary.tsv"));
  ASSERT_EQ(reference.size(), n_jobs);  // models x 2 criteria x 2 strategies
  for (const auto& row : reference) {
    EXPECT_EQ(row.at("status"), "ok") << row.at("model") << ": " << row.at("error");
    EXPECT_FALSE(row.at("kernel_calls").empty());  // the profile reached the summary
  }

  // --jobs 2
  const fs::path parallel = dir / "parallel";
  ASSERT_EQ(run_shell(experiment(suite, parallel, "--jobs 2")).exit_code, 0);
  EXPECT_EQ(without_timings(read_tsv(parallel / "summary.tsv")), reference);

  // Two shards into one folder, then its summary rebuilt from the jobs.
  const fs::path sharded = dir / "sharded";
  ASSERT_EQ(run_shell(experiment(suite, sharded, "--shard 1/2")).exit_code, 0);
  EXPECT_LT(read_tsv(sharded / "summary.tsv").size(), reference.size());
  ASSERT_EQ(run_shell(experiment(suite, sharded, "--shard 2/2")).exit_code, 0);
  EXPECT_EQ(without_timings(read_tsv(sharded / "summary.tsv")), reference);

  // Killed mid-way (the whole process group: runner and jobs), then resumed.
  const fs::path killed = dir / "killed";
  const pid_t group = start_background(experiment(suite, killed, "--jobs 1"), dir / "killed.log");
  ASSERT_GT(group, 0);
  wait_for_jobs(killed, 3, group);
  kill(-group, SIGKILL);
  const int before = finished_jobs(killed);
  EXPECT_GE(before, 3);
  EXPECT_LT(before, static_cast<int>(n_jobs)) << "the run finished before it could be killed";
  const auto resumed = run_shell(experiment(suite, killed, "--jobs 2"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find(fmt::format("{} of {} jobs already finished", before, n_jobs)),
            std::string::npos)
      << resumed.output;
  EXPECT_EQ(without_timings(read_tsv(killed / "summary.tsv")), reference);

  // Stopped by SIGTERM to the runner alone: it ends its jobs, exits 130,
  // leaves no job folder without its record; a re-run completes the suite.
  const fs::path stopped = dir / "stopped";
  const pid_t runner = start_background(experiment(suite, stopped, "--jobs 2"), dir / "stop.log");
  wait_for_jobs(stopped, 2, runner);
  kill(runner, SIGTERM);
  for (int i = 0; i < 1000 && kill(runner, 0) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_NE(kill(runner, 0), 0) << "the runner did not stop on SIGTERM";
  for (const auto& e : fs::directory_iterator(stopped / "jobs")) {
    if (e.path().extension() != ".partial") {
      EXPECT_TRUE(fs::exists(e.path() / "job.json")) << e.path();
    }
  }
  ASSERT_EQ(run_shell(experiment(suite, stopped, "")).exit_code, 0);
  EXPECT_EQ(without_timings(read_tsv(stopped / "summary.tsv")), reference);

  // Over 3 MPI ranks (Open MPI refuses root without --allow-run-as-root and
  // more ranks than cores without --oversubscribe).
  if (run_shell("command -v mpirun").exit_code != 0) GTEST_SKIP() << "no mpirun";
  const fs::path mpi = dir / "mpi";
  const auto m =
      run_shell("mpirun --allow-run-as-root --oversubscribe -np 3 " + experiment(suite, mpi, ""));
  ASSERT_EQ(m.exit_code, 0) << m.output;
  EXPECT_NE(m.output.find("over 3 MPI ranks"), std::string::npos) << m.output;
  EXPECT_EQ(without_timings(read_tsv(mpi / "summary.tsv")), reference);
}

}  // namespace
}  // namespace tailor::testing
