// ConsistentBackup: a consistent run's outputs moved aside while `tailor map`
// runs the stage again, then put back (restore) or dropped (discard).
#include "apps/consistent_backup.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fake run's files in dir, each holding `tag`; the log outside it.
struct FakeRun {
  apps::ConsistentCliOptions options;
  apps::ConsistentOutputs outputs;
  std::vector<fs::path> files;
};

FakeRun fake_run(const fs::path& dir, const fs::path& log) {
  FakeRun r;
  r.options.out = dir.string();
  r.options.run.log_path = log.string();
  r.outputs.folders = {(dir / "0-a").string(), (dir / "1-b").string()};
  r.files = {dir / "0-a" / "decomposition.json", dir / "1-b" / "decomposition.json",
             dir / "correspondence.json", dir / "consistent.json", log};
  return r;
}

void write_all(const FakeRun& r, const std::string& tag) {
  for (const fs::path& f : r.files) {
    fs::create_directories(f.parent_path());
    write_text(f, tag);
  }
}

void expect_all(const FakeRun& r, const std::string& tag) {
  for (const fs::path& f : r.files) EXPECT_EQ(read_all(f), tag) << f;
}

void expect_no_leftovers(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".first"), std::string::npos) << e.path();
}

TEST(ConsistentBackup, RestorePutsTheFirstRunBackAndDiscardKeepsTheSecond) {
  const fs::path root = scratch_dir("consistent_backup");
  const fs::path dir = root / "out", logs = root / "logs";
  fs::remove_all(dir);
  fs::remove_all(logs);
  const FakeRun r = fake_run(dir, logs / "trajectory.h5");
  write_all(r, "first");
  write_text(dir / "metrics.json", "map");  // not the consistent stage's: stays
  {
    apps::ConsistentBackup backup(r.options, r.outputs);
    EXPECT_FALSE(fs::exists(dir / "0-a")) << "folders are moved aside";
    EXPECT_TRUE(fs::exists(dir / "consistent.json")) << "the folder stays a tailor folder";
    write_all(r, "second");
    write_text(dir / "1-b" / "extra.ply", "second");
    backup.restore();
  }
  expect_all(r, "first");
  EXPECT_FALSE(fs::exists(dir / "1-b" / "extra.ply")) << "the second run's files go";
  EXPECT_EQ(read_all(dir / "metrics.json"), "map");
  expect_no_leftovers(root);
  {
    apps::ConsistentBackup backup(r.options, r.outputs);
    write_all(r, "second");
    backup.discard();
  }
  expect_all(r, "second");
  expect_no_leftovers(root);
  {
    // Neither called (an exception on the way): the destructor restores.
    apps::ConsistentBackup backup(r.options, r.outputs);
    write_all(r, "third");
  }
  expect_all(r, "second");
  expect_no_leftovers(root);
  {
    // Two runs aside at once (`tailor map`'s second tries): the first run's
    // files, then a better second run's while a third runs; the third is
    // worse, so the second comes back and the first is dropped.
    apps::ConsistentBackup first(r.options, r.outputs, ".first");
    write_all(r, "better");
    {
      apps::ConsistentBackup best(r.options, r.outputs, ".best");
      write_all(r, "worse");
      best.restore();
    }
    expect_all(r, "better");
    first.discard();
  }
  expect_all(r, "better");
  expect_no_leftovers(root);
}

}  // namespace
}  // namespace tailor::testing
