// `tailor experiment SUITE.json --out DIR [--jobs K] [--shard K/N] [--retry-failed]`: runs
// every job of a suite (models x configurations, see experiment_suite.h) as
// its own `tailor decompose`, K at a time (or over the ranks of `mpirun`,
// experiment_mpi.h), resumably, then writes DIR/summary.tsv and summary.md;
// `tailor experiment --summarize DIR` rebuilds the summary from the jobs
// alone. The exit status is 0 when all jobs succeeded, else 10 + the number
// of failed jobs (at most 110).
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <fmt/format.h>

#include "apps/commands.h"
#include "apps/experiment_mpi.h"
#include "apps/experiment_pictures.h"
#include "apps/experiment_runner.h"
#include "apps/experiment_suite.h"
#include "apps/experiment_summary.h"
#include "framework/core/error.h"

extern char** environ;

namespace tailor::apps {
namespace {

struct ExperimentOptions {
  std::string suite;
  std::string out;
  std::string summarize;
  int jobs = 1;
  std::string shard;  // "K/N"
  bool retry_failed = false;
  bool no_plots = false;
  int renders = 0;  // models whose best job is rendered into the summary
  bool dry_run = false;
  bool quiet = false;
  int max_jobs = 0;  // 0: the suite's "max_jobs", else kMaxSuiteJobs
};

// The plots of results/plot_experiment.py (matplotlib on Debian's python3)
// into DIR; a missing python or matplotlib is a warning, not a failure.
void plot(const std::string& dir, bool quiet) {
  const std::string python = "/usr/bin/python3";
  const std::filesystem::path script =
      std::filesystem::path(TAILOR_SOURCE_DIR) / "results" / "plot_experiment.py";
  if (!std::filesystem::exists(python) || !std::filesystem::exists(script)) {
    std::cerr << fmt::format("warning: no plots ({} or {} missing)\n", python, script.string());
    return;
  }
  pid_t pid = 0;
  std::vector<std::string> args = {python, script.string(), dir};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    std::cerr << "warning: no plots (cannot start python)\n";
    return;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    std::cerr << fmt::format("warning: {} failed: no plots\n", script.string());
  else if (!quiet)
    std::cerr << fmt::format(
        "plots: {}/reduction.png, cross_eval.png, time_vs_size.png, time_vs_genus.png, "
        "cost_vs_time.png (those the jobs give data for)\n",
        dir);
}

// 0 when every job succeeded, else 10 + the number of failed jobs (at most
// 110), apart from the error statuses 1 (unreadable), 2 (bad input), 3.
int failed_status(int failed) { return failed == 0 ? 0 : 10 + std::min(failed, 100); }

int run_experiment(const ExperimentOptions& o) {
  // Under mpirun every rank runs this; only rank 0 talks and summarizes.
  std::unique_ptr<MpiSession> mpi;
  if (launched_by_mpirun() && o.summarize.empty()) mpi = std::make_unique<MpiSession>();
  const bool rank0 = !mpi || mpi->rank() == 0;
  auto log = [&](const std::string& s) {
    if (!o.quiet && rank0) std::cerr << s << "\n";
  };
  if (!o.summarize.empty()) {
    if (!o.suite.empty() || !o.out.empty())
      throw InvalidInput("--summarize DIR takes no suite and no --out");
    const SummaryCounts c = write_experiment_summary(o.summarize);
    if (!o.no_plots) plot(o.summarize, o.quiet);
    add_summary_pictures(o.summarize, o.renders, o.quiet);
    log(fmt::format("summary of {} jobs ({} ok, {} failed): {}/summary.tsv, summary.md", c.jobs,
                    c.ok, c.failed, o.summarize));
    return failed_status(c.failed);
  }
  if (o.suite.empty() || (o.out.empty() && !o.dry_run))
    throw InvalidInput(
        "experiment needs SUITE.json and --out DIR (or --dry-run, or --summarize DIR)");
  if (o.jobs < 1 || o.jobs > 256)
    throw InvalidInput(fmt::format("--jobs must be in 1..256, not {}", o.jobs));
  ExperimentSuite suite;
  try {
    suite = read_suite(o.suite, o.max_jobs);  // checked whole before anything runs
  } catch (const std::exception&) {
    if (!rank0) return 2;  // rank 0 reports it
    throw;
  }
  if (!o.shard.empty()) {
    // The K-th of N deterministic slices: every N-th job in id order.
    int k = 0, n = 0;
    char slash = 0;
    std::istringstream in(o.shard);
    if (!(in >> k >> slash >> n) || slash != '/' || !in.eof() || n < 1 || k < 1 || k > n)
      throw InvalidInput(fmt::format("--shard must be K/N with 1 <= K <= N, not '{}'", o.shard));
    std::vector<ExperimentJob> all = std::move(suite.jobs);
    std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    suite.jobs.clear();
    for (std::size_t i = 0; i < all.size(); ++i)
      if (static_cast<int>(i % n) == k - 1) suite.jobs.push_back(std::move(all[i]));
    log(fmt::format("experiment {}: shard {} of {}: {} of {} jobs", suite.name, k, n,
                    suite.jobs.size(), all.size()));
  }
  if (o.dry_run) {
    // The jobs as they would run (largest first), and nothing written.
    std::vector<const ExperimentJob*> order;
    for (const ExperimentJob& j : suite.jobs) order.push_back(&j);
    sort_largest_first(order);
    if (rank0)
      for (const ExperimentJob* j : order)
        std::cout << fmt::format("{}\t{}\t{}\t{}\t{:.3g}\n", j->id, j->command, j->label(),
                                 j->config.dump(), j->cost_estimate());
    log(
        fmt::format("experiment {}: {} jobs (id, command, models, configuration, work estimate "
                    "V x genus); nothing run",
                    suite.name, suite.jobs.size()));
    return 0;
  }
  const RunnerOptions ropts{
      .parallel = o.jobs, .retry_failed = o.retry_failed, .progress = log, .shard = o.shard};
  RunnerResult r;
  if (mpi && mpi->size() > 1) {
    if (o.jobs > 1)
      log(
          fmt::format("warning: under mpirun every rank runs one job at a time; --jobs {} is "
                      "ignored (start more ranks instead)",
                      o.jobs));
    log(fmt::format("experiment {}: {} jobs over {} MPI ranks, into {}", suite.name,
                    suite.jobs.size(), mpi->size(), o.out));
    r = run_suite_mpi(suite, o.out, ropts, *mpi);
    if (!rank0) return 0;  // rank 0 has the results and writes the summary
  } else {
    log(fmt::format("experiment {}: {} jobs, {} at a time, into {}", suite.name, suite.jobs.size(),
                    o.jobs, o.out));
    r = run_suite(suite, o.out, ropts);
  }
  if (r.interrupted) {
    log(
        fmt::format("experiment {}: interrupted after {} jobs; run the same command again to "
                    "resume",
                    suite.name, r.ran + r.skipped));
    return 130;
  }
  const SummaryCounts c = write_experiment_summary(o.out);
  if (!o.no_plots) plot(o.out, o.quiet);
  add_summary_pictures(o.out, o.renders, o.quiet);
  log(
      fmt::format("experiment {}: {} jobs ({} run now, {} skipped), {} failed, {:.1f} s; wrote "
                  "{}/summary.tsv and summary.md",
                  suite.name, r.total, r.ran, r.skipped, r.failed, r.seconds, o.out));
  (void)c;
  return failed_status(r.failed);
}

}  // namespace

Runner add_experiment_command(CLI::App& app) {
  auto o = std::make_shared<ExperimentOptions>();
  CLI::App* sub = app.add_subcommand(
      "experiment", "Run an experiment suite (models x configurations) resumably, with a summary");
  sub->add_option("suite", o->suite, "Suite file (JSON, see docs/experiments.md)");
  sub->add_option("--out", o->out, "Output folder (jobs/<id>/, summary.tsv, summary.md)");
  sub->add_option("--jobs", o->jobs, "Jobs run at the same time")->capture_default_str();
  sub->add_flag("--retry-failed", o->retry_failed, "Run the recorded failures again");
  sub->add_option("--shard", o->shard,
                  "Run only the K-th of N deterministic slices of the jobs (K/N), e.g. one per "
                  "task of a batch-scheduler job array; shards may share DIR");
  sub->add_option("--summarize", o->summarize,
                  "Only rebuild DIR's summary from its jobs (no suite, no --out)");
  sub->add_flag("--no-plots", o->no_plots,
                "Do not draw the summary's plots (results/plot_experiment.py, matplotlib)");
  sub->add_option("--renders", o->renders,
                  "Render the best job of the first N models before and after its search into "
                  "DIR/pictures/ and show them in summary.md (headless chromium; 0 = none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  sub->add_flag("--dry-run", o->dry_run,
                "Check the suite and list its jobs (largest first: id, command, models, "
                "configuration, work estimate) on stdout without running anything");
  sub->add_option("--max-jobs", o->max_jobs,
                  fmt::format("Refuse a suite of more jobs (counted before any is listed; "
                              "default the suite's \"max_jobs\", else {})",
                              kMaxSuiteJobs))
      ->check(CLI::Range(1, kMaxSuiteJobsCeiling));
  sub->add_flag("-q,--quiet", o->quiet, "No progress output");
  return [o] { return run_experiment(*o); };
}

}  // namespace tailor::apps
