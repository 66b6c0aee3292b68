// Child processes by posix_spawn, collected with wait4 for their peak RSS.
#include "apps/experiment_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/core/error.h"
#include "framework/io/atomic_file.h"
#include "framework/io/json_file.h"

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
    const nlohmann::json j = io::read_json_file(file.string(), "job record");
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

std::atomic<int> g_stop_signal{0};
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

// SIGINT/SIGTERM set a flag and interrupt wait4 (no SA_RESTART) while alive.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

}  // namespace

namespace {

// Opens (creating) a lock file of DIR without following a link there.
int open_lock_file(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InvalidInput(
        fmt::format("cannot open the lock file {}: {}", path.string(), std::strerror(errno)));
  return fd;
}

// The pid a lock file records ("" when none).
std::string recorded_pid(const fs::path& path) {
  std::ifstream in(path);
  long long pid = 0;
  return in >> pid && pid > 0 ? std::to_string(pid) : std::string();
}

// Records this process's pid in a lock file it holds exclusively.
void record_pid(int fd) {
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) == 0 && ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    // The pid is for messages only; the lock holds without it.
  }
}

// The pids recorded by the shard lock files of DIR, for a message.
std::string shard_pids(const fs::path& dir) {
  std::string pids;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().rfind(".lock.shard-", 0) == 0)
      if (const std::string pid = recorded_pid(e.path()); !pid.empty())
        pids += (pids.empty() ? "" : ", ") + pid;
  return pids;
}

}  // namespace

FolderLock::FolderLock(const std::string& dir, const std::string& shard) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InvalidInput(fmt::format("cannot create {}: {}", dir, ec.message()));
  const fs::path whole_path = fs::path(dir) / ".lock";
  whole_ = open_lock_file(whole_path);
  auto busy = [&](const std::string& pid) {
    const int fd = std::exchange(whole_, -1);
    ::close(fd);
    return InvalidInput(fmt::format(
        "{}: another `tailor experiment` ({}) is running into this folder; wait for it to end "
        "or stop it (a lock on {} held by a live process)",
        dir, pid.empty() ? std::string("pid unknown") : "pid " + pid, whole_path.string()));
  };
  if (shard.empty()) {
    if (::flock(whole_, LOCK_EX | LOCK_NB) != 0) {
      std::string pid = recorded_pid(whole_path);
      if (pid.empty()) pid = shard_pids(dir);
      throw busy(pid);
    }
    record_pid(whole_);
    return;
  }
  if (::flock(whole_, LOCK_SH | LOCK_NB) != 0) throw busy(recorded_pid(whole_path));
  std::string name = shard;  // "K/N" -> "K-of-N"
  if (const auto slash = name.find('/'); slash != std::string::npos) name.replace(slash, 1, "-of-");
  const fs::path shard_path = fs::path(dir) / (".lock.shard-" + name);
  shard_ = open_lock_file(shard_path);
  if (::flock(shard_, LOCK_EX | LOCK_NB) != 0) {
    ::close(std::exchange(shard_, -1));
    throw busy(recorded_pid(shard_path));
  }
  record_pid(shard_);
}

FolderLock::FolderLock(FolderLock&& other) noexcept
    : whole_(std::exchange(other.whole_, -1)), shard_(std::exchange(other.shard_, -1)) {}

FolderLock::~FolderLock() {
  if (shard_ >= 0) ::close(shard_);
  if (whole_ >= 0) ::close(whole_);
}

namespace {

void refuse_links_below(const fs::path& dir, int depth) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    if (it->is_symlink(ec)) {
      std::error_code ignored;
      throw InvalidInput(fmt::format(
          "{}: is a symbolic link (to {}); tailor experiment writes no output through a link: "
          "remove it, or use another --out",
          p.string(), fs::read_symlink(p, ignored).string()));
    }
    if (depth > 0 && it->is_directory(ec)) refuse_links_below(p, depth - 1);
  }
}

}  // namespace

void refuse_links_in_experiment_folder(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  refuse_links_below(dir, 2);  // DIR/*, DIR/*/*, DIR/*/*/*
}

FolderLock prepare_run_folder(ExperimentSuite& suite, const std::string& dir,
                              const std::string& shard) {
  refuse_links_in_experiment_folder(dir);
  FolderLock lock(dir, shard);
  refuse_links_in_experiment_folder(dir);  // none planted while it was not held
  const fs::path root(dir), jobs_dir = root / "jobs";
  std::error_code ec;
  fs::create_directories(jobs_dir, ec);
  if (ec) throw InvalidInput(fmt::format("cannot create {}: {}", jobs_dir.string(), ec.message()));
  std::ifstream in(suite.path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  io::write_text_atomically((root / "suite.json").string(), text);
  prepare_models(suite, dir);
  return lock;
}

void sort_largest_first(std::vector<const ExperimentJob*>& jobs) {
  std::stable_sort(jobs.begin(), jobs.end(), [](const ExperimentJob* a, const ExperimentJob* b) {
    const double ca = a->cost_estimate(), cb = b->cost_estimate();
    return ca != cb ? ca > cb : a->id < b->id;
  });
}

std::vector<const ExperimentJob*> pending_jobs(const ExperimentSuite& suite, const std::string& dir,
                                               bool retry_failed, RunnerResult* result) {
  const fs::path jobs_dir = fs::path(dir) / "jobs";
  result->total = static_cast<int>(suite.jobs.size());
  std::vector<const ExperimentJob*> todo;
  for (const ExperimentJob& job : suite.jobs) {
    const nlohmann::json rec = finished_record(jobs_dir / job.id, job);
    const bool failed = !rec.is_null() && rec.value("status", "") != "ok";
    if (!rec.is_null() && !(failed && retry_failed)) {
      ++result->skipped;
      if (failed) ++result->failed;
      continue;
    }
    todo.push_back(&job);
    result->pending_estimate += job.cost_estimate();
  }
  sort_largest_first(todo);  // so the last jobs to finish are short ones
  return todo;
}

pid_t start_job(const ExperimentSuite& suite, const ExperimentJob& job, const std::string& dir) {
  const fs::path partial = fs::path(dir) / "jobs" / (job.id + ".partial");
  std::error_code ec;
  fs::remove_all(partial, ec);
  fs::create_directories(partial);
  std::vector<std::string> args = {"tailor", job.command};
  for (const auto& in : job.inputs) args.push_back(in.path);
  for (const auto& a : {std::string("--out"), (partial / "out").string(), std::string("--threads"),
                        std::to_string(suite.threads)})
    args.push_back(a);
  if (job.command == "decompose") args.push_back("--cross-evaluate");
  for (const auto& a : job.arguments()) args.push_back(a);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log = (partial / "stderr.log").string();
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(),
                                   O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW,
                                   0644);  // in the fresh .partial folder
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  // The child gets the default SIGINT/SIGTERM dispositions back.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, "/proc/self/exe", &actions, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error(fmt::format("cannot start a job: {}", strerror(rc)));
  return pid;
}

JobOutcome record_job(const ExperimentSuite& suite, const ExperimentJob& job,
                      const std::string& dir, int status, long peak_rss_kb, double seconds) {
  const fs::path jobs_dir = fs::path(dir) / "jobs";
  const fs::path partial = jobs_dir / (job.id + ".partial");
  const int exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  JobOutcome out;
  out.ok = exit_code == 0;
  out.seconds = seconds;
  if (!out.ok)
    out.error = WIFEXITED(status) ? last_line(partial / "stderr.log")
                                  : fmt::format("killed by signal {}", WTERMSIG(status));
  nlohmann::json rec = {{"id", job.id},
                        {"suite", suite.name},
                        {"command", job.command},
                        {"model", job.label()},
                        {"model_sha256", job.model_sha256},
                        {"config", job.config},
                        {"repeat", job.repeat},
                        {"threads", suite.threads},
                        {"status", out.ok ? "ok" : "failed"},
                        {"exit_code", exit_code},
                        {"error", out.error},
                        {"seconds", seconds},
                        {"peak_rss_kb", peak_rss_kb}};
  rec["models"] = nlohmann::json::array();
  for (const auto& in : job.inputs) {
    rec["models"].push_back(in.path);
    if (!in.generate.is_null()) rec["generate"].push_back(in.generate);
  }
  io::write_text_atomically((partial / "job.json").string(), rec.dump(1) + "\n");
  const fs::path final_dir = jobs_dir / job.id;
  std::error_code ec;
  fs::remove_all(final_dir, ec);
  fs::rename(partial, final_dir);
  return out;
}

JobOutcome run_job(const ExperimentSuite& suite, const ExperimentJob& job, const std::string& dir) {
  const auto start = Clock::now();
  const pid_t pid = start_job(suite, job, dir);
  int status = 0;
  rusage usage{};
  while (wait4(pid, &status, 0, &usage) < 0)
    if (errno != EINTR) throw std::runtime_error(fmt::format("wait4: {}", strerror(errno)));
  return record_job(suite, job, dir, status, usage.ru_maxrss,
                    std::chrono::duration<double>(Clock::now() - start).count());
}

std::string count_finished(RunnerResult& counts, const ExperimentJob& job,
                           const JobOutcome& outcome, double elapsed) {
  ++counts.ran;
  if (!outcome.ok) ++counts.failed;
  counts.finished_estimate += job.cost_estimate();
  const int ran_here = counts.ran, done = counts.skipped + counts.ran;
  const double left = counts.pending_estimate - counts.finished_estimate;
  const double eta = counts.finished_estimate > 0 ? elapsed * left / counts.finished_estimate
                     : ran_here > 0               ? elapsed / ran_here * (counts.total - done)
                                                  : 0;
  return fmt::format("[{}/{}] {} {} {}: {} ({:.2f} s){}; {} failed, elapsed {:.1f} s, ETA {:.1f} s",
                     done, counts.total, job.id, job.label(), job.config.dump(),
                     outcome.ok ? "ok" : "FAILED", outcome.seconds,
                     outcome.ok ? "" : ": " + outcome.error, counts.failed, elapsed, eta);
}

RunnerResult run_suite(ExperimentSuite& suite, const std::string& dir,
                       const RunnerOptions& options) {
  auto say = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  const FolderLock lock = prepare_run_folder(suite, dir, options.shard);
  RunnerResult result;
  const std::vector<const ExperimentJob*> todo =
      pending_jobs(suite, dir, options.retry_failed, &result);
  if (result.skipped > 0)
    say(fmt::format("experiment: {} of {} jobs already finished (skipped)", result.skipped,
                    result.total));
  const StopSignals signals;
  const auto t0 = Clock::now();
  struct Running {
    const ExperimentJob* job;
    Clock::time_point start;
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  const int parallel = std::max(1, options.parallel);
  while (next < todo.size() || !running.empty()) {
    while (g_stop_signal == 0 && next < todo.size() &&
           static_cast<int>(running.size()) < parallel) {
      const ExperimentJob& job = *todo[next++];
      running[start_job(suite, job, dir)] = {&job, Clock::now()};
    }
    if (g_stop_signal != 0 && !result.interrupted) {
      // Stop: the running jobs are ended and stay .partial (redone next time).
      result.interrupted = true;
      say(fmt::format("experiment: interrupted (signal {}); stopping {} running jobs",
                      g_stop_signal.load(), running.size()));
      for (const auto& [pid, r] : running) kill(pid, SIGTERM);
      next = todo.size();
    }
    if (running.empty()) break;
    int status = 0;
    rusage usage{};
    const pid_t pid = wait4(-1, &status, 0, &usage);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Running r = it->second;
    running.erase(it);
    if (result.interrupted) continue;  // an ended job is not a result
    const JobOutcome outcome =
        record_job(suite, *r.job, dir, status, usage.ru_maxrss,
                   std::chrono::duration<double>(Clock::now() - r.start).count());
    say(count_finished(result, *r.job, outcome,
                       std::chrono::duration<double>(Clock::now() - t0).count()));
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return result;
}

}  // namespace tailor::apps
