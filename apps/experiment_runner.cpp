// Child processes by posix_spawn, collected with wait4 for their peak RSS.
#include "apps/experiment_runner.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/core/error.h"
#include "framework/io/atomic_file.h"

extern char** environ;

namespace tailor::apps {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// The recorded job.json of a finished job with this id, configuration and
// input, or null.
nlohmann::json finished_record(const fs::path& dir, const ExperimentJob& job) {
  const fs::path file = dir / "job.json";
  if (!fs::exists(file)) return nullptr;
  try {
    std::ifstream in(file);
    nlohmann::json j = nlohmann::json::parse(in);
    if (j.value("id", "") == job.id && j.value("model_sha256", "") == job.model_sha256 &&
        j.value("config", nlohmann::json()) == job.config)
      return j;
  } catch (const std::exception&) {
  }
  return nullptr;
}

// The job's error: the last line of its stderr, without the "error: " prefix.
std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  if (last.rfind("error: ", 0) == 0) last = last.substr(7);
  return last;
}

struct Running {
  const ExperimentJob* job;
  fs::path partial;
  Clock::time_point start;
};

}  // namespace

RunnerResult run_suite(const ExperimentSuite& suite, const std::string& dir,
                       const RunnerOptions& options) {
  auto say = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  const fs::path root(dir), jobs_dir = root / "jobs";
  std::error_code ec;
  fs::create_directories(jobs_dir, ec);
  if (ec) throw InvalidInput(fmt::format("cannot create {}: {}", jobs_dir.string(), ec.message()));
  // The suite as run, for provenance.
  {
    std::ifstream in(suite.path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    io::write_text_atomically((root / "suite.json").string(), text);
  }
  RunnerResult result;
  result.total = static_cast<int>(suite.jobs.size());
  std::vector<const ExperimentJob*> todo;
  for (const ExperimentJob& job : suite.jobs) {
    const nlohmann::json rec = finished_record(jobs_dir / job.id, job);
    const bool failed = !rec.is_null() && rec.value("status", "") != "ok";
    if (!rec.is_null() && !(failed && options.retry_failed)) {
      ++result.skipped;
      if (failed) ++result.failed;
      continue;
    }
    todo.push_back(&job);
  }
  if (result.skipped > 0)
    say(fmt::format("experiment: {} of {} jobs already finished (skipped)", result.skipped,
                    result.total));
  const char* self = "/proc/self/exe";
  const auto t0 = Clock::now();
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  int done = result.skipped;
  const int parallel = std::max(1, options.parallel);
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < parallel) {
      const ExperimentJob& job = *todo[next++];
      const fs::path partial = jobs_dir / (job.id + ".partial");
      fs::remove_all(partial, ec);
      fs::create_directories(partial);
      std::vector<std::string> args = {"tailor",
                                       "decompose",
                                       job.model,
                                       "--out",
                                       (partial / "out").string(),
                                       "--threads",
                                       std::to_string(suite.threads)};
      for (const auto& a : job.arguments()) args.push_back(a);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      posix_spawn_file_actions_t actions;
      posix_spawn_file_actions_init(&actions);
      const std::string log = (partial / "stderr.log").string();
      posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                       0644);
      posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
      pid_t pid = 0;
      const int rc = posix_spawn(&pid, self, &actions, nullptr, argv.data(), environ);
      posix_spawn_file_actions_destroy(&actions);
      if (rc != 0) throw std::runtime_error(fmt::format("cannot start a job: {}", strerror(rc)));
      running[pid] = {&job, partial, Clock::now()};
    }
    int status = 0;
    rusage usage{};
    const pid_t pid = wait4(-1, &status, 0, &usage);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Running r = it->second;
    running.erase(it);
    const double seconds = std::chrono::duration<double>(Clock::now() - r.start).count();
    const int exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const bool ok = exit_code == 0;
    nlohmann::json rec = {
        {"id", r.job->id},          {"suite", suite.name},
        {"model", r.job->model},    {"model_sha256", r.job->model_sha256},
        {"config", r.job->config},  {"repeat", r.job->repeat},
        {"threads", suite.threads}, {"status", ok ? "ok" : "failed"},
        {"exit_code", exit_code},   {"error", ok ? "" : last_line(r.partial / "stderr.log")},
        {"seconds", seconds},       {"peak_rss_kb", usage.ru_maxrss}};
    if (!WIFEXITED(status)) rec["error"] = fmt::format("killed by signal {}", WTERMSIG(status));
    io::write_text_atomically((r.partial / "job.json").string(), rec.dump(1) + "\n");
    const fs::path final_dir = jobs_dir / r.job->id;
    fs::remove_all(final_dir, ec);
    fs::rename(r.partial, final_dir);
    ++result.ran;
    ++done;
    if (!ok) ++result.failed;
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    const int ran_here = done - result.skipped;
    const double eta = ran_here > 0 ? elapsed / ran_here * (result.total - done) : 0;
    say(fmt::format("[{}/{}] {} {} {}: {} ({:.2f} s){}; {} failed, elapsed {:.1f} s, ETA {:.1f} s",
                    done, result.total, r.job->id, fs::path(r.job->model).filename().string(),
                    r.job->config.dump(), ok ? "ok" : "FAILED", seconds,
                    ok ? "" : ": " + rec["error"].get<std::string>(), result.failed, elapsed, eta));
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return result;
}

}  // namespace tailor::apps
