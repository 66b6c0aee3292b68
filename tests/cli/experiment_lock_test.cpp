// Regression test of issue 31 item 12: two `tailor experiment` runs on one
// --out used to run the same jobs twice (one exited 3, a stale .partial was
// left). A runner holds flock(2) on OUT/.lock for the whole run: a second
// runner is refused with one line naming the holder's pid; shards of one
// suite share the folder (shared lock, plus one exclusive lock per shard);
// the lock ends with the process (never inherited by the job processes).
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

// A lock held by this (test) process, as a runner would hold it.
class HeldLock {
 public:
  HeldLock(const fs::path& file, int how) : fd_(::open(file.c_str(), O_RDWR | O_CREAT, 0644)) {
    EXPECT_GE(fd_, 0);
    EXPECT_EQ(::flock(fd_, how | LOCK_NB), 0) << file;
    if (how == LOCK_EX) {
      const std::string pid = std::to_string(::getpid()) + "\n";
      EXPECT_EQ(::ftruncate(fd_, 0), 0);
      EXPECT_EQ(::pwrite(fd_, pid.data(), pid.size(), 0), static_cast<ssize_t>(pid.size()));
    }
  }
  ~HeldLock() { ::close(fd_); }

 private:
  int fd_;
};

// Whether this process can take `file` exclusively right now.
bool free_lock(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_RDWR);
  if (fd < 0) return false;
  const bool ok = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);
  return ok;
}

TEST(ExperimentLock, ASecondRunnerIsRefusedNamingTheHolder) {
  const fs::path dir = scratch_dir("experiment_lock");
  write_text(dir / "suite.json", R"({"name": "lock", "models": [{"generate": {"genus": 2,
      "vertices": 1000}}], "grid": {"search": ["none", "greedy"]}, "threads": 1})");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  const std::string run =
      "experiment -q --no-plots " + (dir / "suite.json").string() + " --out " + out.string();
  const std::string holder = fmt::format("pid {}", ::getpid());
  {
    const HeldLock whole(out / ".lock", LOCK_EX);
    for (const char* shard : {"", " --shard 1/2"}) {
      SCOPED_TRACE(shard);
      const auto r = run_cli(run + shard);
      EXPECT_EQ(r.exit_code, 2) << r.output;
      EXPECT_EQ(count_occurrences(r.output, "error: "), 1) << r.output;
      EXPECT_EQ(count_occurrences(r.output, "\n"), 1) << r.output;
      EXPECT_NE(r.output.find("another `tailor experiment` (" + holder + ")"), std::string::npos)
          << r.output;
    }
    EXPECT_FALSE(fs::exists(out / "jobs")) << "nothing was run";
  }
  {
    // A shard running: the same shard and a whole run are refused, another shard runs.
    const HeldLock shared(out / ".lock", LOCK_SH);
    const HeldLock shard(out / ".lock.shard-1-of-2", LOCK_EX);
    auto r = run_cli(run + " --shard 1/2");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(holder), std::string::npos) << r.output;
    r = run_cli(run);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(holder), std::string::npos) << r.output;
    r = run_cli(run + " --shard 2/2");
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  // Free again: a whole run goes through, and leaves the lock free (its job
  // processes did not inherit it).
  const auto r = run_cli(run);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(free_lock(out / ".lock"));
  int jobs = 0;
  for (const auto& e : fs::directory_iterator(out / "jobs")) jobs += e.is_directory();
  EXPECT_EQ(jobs, 2);
}

}  // namespace
}  // namespace tailor::testing
