// Issue 31 item 11: output folders are complete and of one run
// (apps/run_folder.h). A folder marked in progress (a run still going or
// killed), one whose parts carry different run ids, and one with run ids but
// no marker are refused in one line by validate, view, morph and map --from;
// a run killed over an older folder never leaves a folder they accept;
// stale temporary files of a killed run are removed by the next run; a
// folder of an older tailor (no marker, no run ids) is still read.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

class RunFolder : public ::testing::Test {
 protected:
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static void SetUpTestSuite() {
    // Per process: ctest runs each test of the suite in its own, in parallel.
    dir_ = scratch_dir(fmt::format("run_folder_{}", ::getpid()));
    a_ = generated_surface_file(dir_, 2, 1000);
    b_ = bent_surface_file(dir_, 2, 1100, 20, 0);
    ASSERT_EQ(run_cli("decompose -q " + a_.string() + " --out " + (dir_ / "d").string() +
                      " --max-steps 1")
                  .exit_code,
              0);
    const auto r = run_cli("map -q " + a_.string() + " " + b_.string() + " --out " +
                           (dir_ / "m").string() + " --max-steps 0");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static fs::path copy_of(const std::string& from, const std::string& name) {
    const fs::path copy = dir_ / name;
    fs::remove_all(copy);
    fs::copy(dir_ / from, copy, fs::copy_options::recursive);
    return copy;
  }
  // Every reader of a map folder refuses it in one line naming `fragment`.
  static void expect_map_folder_refused(const fs::path& m, const std::string& fragment) {
    SCOPED_TRACE(m.string());
    expect_one_line_refusal(run_cli("validate -q " + m.string()), fragment);
    expect_one_line_refusal(run_cli("view -q " + m.string() + " --out " + (m / "v.html").string()),
                            fragment);
    EXPECT_FALSE(fs::exists(m / "v.html"));
    expect_one_line_refusal(
        run_cli("morph " + m.string() + " --frames 2 --out " + (m / "frames").string()), fragment);
    expect_one_line_refusal(
        run_cli("map -q --from " + m.string() + " --out " + (m / "again").string()), fragment);
  }
  static fs::path dir_, a_, b_;
};
fs::path RunFolder::dir_, RunFolder::a_, RunFolder::b_;

TEST_F(RunFolder, CompleteFoldersOfOneRunAreRead) {
  const nlohmann::json marker = read_json(dir_ / "m" / ".tailor-run");
  EXPECT_EQ(marker["state"], "complete");
  const std::string id = marker["run_id"];
  EXPECT_EQ(read_json(dir_ / "m" / "metrics.json")["run_id"], id);
  EXPECT_EQ(read_json(dir_ / "m" / "consistent.json")["run_id"], id);
  EXPECT_EQ(read_json(dir_ / "m" / "correspondence.json")["run_id"], id);
  EXPECT_EQ(run_cli("validate -q " + (dir_ / "m").string()).exit_code, 0);
  EXPECT_EQ(run_cli("validate -q " + (dir_ / "d").string()).exit_code, 0);
  EXPECT_EQ(run_cli("view -q " + (dir_ / "d").string() + " --out " + (dir_ / "d.html").string())
                .exit_code,
            0);
}

TEST_F(RunFolder, AnInProgressFolderIsRefused) {
  const fs::path m = copy_of("m", "in_progress");
  nlohmann::json marker = read_json(m / ".tailor-run");
  marker["state"] = "in-progress";
  write_text(m / ".tailor-run", marker.dump());
  expect_map_folder_refused(m, "has not finished");
  // The trajectory log by itself is still read (a killed run keeps its history).
  EXPECT_EQ(run_cli("validate -q " + (m / "trajectory.h5").string()).exit_code, 0);
}

TEST_F(RunFolder, AFolderWithPartsOfAnotherRunIsRefused) {
  // A surface's decomposition of another run (the same surface, decomposed alone).
  const fs::path m = copy_of("m", "mixed");
  const nlohmann::json consistent = read_json(m / "consistent.json");
  const fs::path dec = m / consistent["surfaces"][0]["decomposition"].get<std::string>();
  nlohmann::json j = read_json(dec);
  j["run_id"] = read_json(dir_ / "d" / "decomposition.json")["run_id"];
  write_text(dec, j.dump(1));
  expect_map_folder_refused(m, "a mixed folder");
  // A decompose folder whose log is another run's.
  const fs::path d = copy_of("d", "mixed_log");
  fs::copy_file(dir_ / "m" / "trajectory.h5", d / "trajectory.h5",
                fs::copy_options::overwrite_existing);
  expect_one_line_refusal(run_cli("view -q " + d.string()), "trajectory.h5 comes from run");
  expect_one_line_refusal(run_cli("validate -q " + d.string()), "a mixed folder");
  // Run ids without a marker.
  const fs::path bare = copy_of("d", "no_marker");
  fs::remove(bare / ".tailor-run");
  expect_one_line_refusal(run_cli("validate -q " + bare.string()), "has no .tailor-run marker");
}

TEST_F(RunFolder, AnOlderTailorsFolderIsStillRead) {
  const fs::path d = copy_of("d", "legacy");
  fs::remove(d / ".tailor-run");
  nlohmann::json j = read_json(d / "decomposition.json");
  j.erase("run_id");
  write_text(d / "decomposition.json", j.dump(1));
  {
    const hid_t f = H5Fopen((d / "trajectory.h5").string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    EXPECT_GE(H5Adelete(f, "run_id"), 0);
    H5Fclose(f);
  }
  EXPECT_EQ(run_cli("validate -q " + d.string()).exit_code, 0);
  const auto r = run_cli("view -q " + d.string() + " --out " + (d / "v.html").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST_F(RunFolder, StaleTemporariesOfAKilledRunAreRemoved) {
  const fs::path m = copy_of("m", "stale");
  write_text(m / "flattening" / "pants_000.png.tmp.12345", "partial");
  write_text(m / "metrics.json.tmp.AbC123", "partial");
  fs::create_directories(m / "map_a_to_b.h5.tmp.XyZ789");
  write_text(m / "map_a_to_b.h5.tmp.XyZ789" / "file", "partial");
  write_text(m / "keep.txt", "not a temporary");
  const auto r = run_cli("map -q " + a_.string() + " " + b_.string() + " --out " + m.string() +
                         " --max-steps 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(m / "flattening" / "pants_000.png.tmp.12345"));
  EXPECT_FALSE(fs::exists(m / "metrics.json.tmp.AbC123"));
  EXPECT_FALSE(fs::exists(m / "map_a_to_b.h5.tmp.XyZ789"));
  EXPECT_TRUE(fs::exists(m / "keep.txt"));
  EXPECT_EQ(run_cli("validate -q " + m.string()).exit_code, 0);
}

// `map` killed at several moments over an older complete folder: the folder
// is then either still the older run's (killed before the marker) or
// refused; never a mix that validate accepts.
TEST_F(RunFolder, AMapKilledOverAnOlderFolderNeverLeavesAnAcceptedMix) {
  const fs::path big_a = generated_surface_file(dir_, 3, 6000);
  const fs::path big_b = bent_surface_file(dir_, 3, 6500, 20, 0);
  for (int delay_ms : {150, 400, 800, 1500}) {
    SCOPED_TRACE(delay_ms);
    const fs::path m = copy_of("m", "killed");
    const std::string old_id = read_json(m / ".tailor-run")["run_id"];
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const int null = ::open("/dev/null", 1);
      dup2(null, 1);
      dup2(null, 2);
      execl(TAILOR_CLI, TAILOR_CLI, "map", "-q", big_a.c_str(), big_b.c_str(), "--out", m.c_str(),
            "--max-steps", "3", static_cast<char*>(nullptr));
      _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    const auto r = run_cli("validate -q " + m.string());
    const std::string id = read_json(m / ".tailor-run")["run_id"];
    if (r.exit_code == 0)
      EXPECT_TRUE(id == old_id || read_json(m / ".tailor-run")["state"] == "complete")
          << "a killed run's folder was accepted";
    else
      expect_one_line_refusal(r, "has not finished");
  }
}

}  // namespace
}  // namespace tailor::testing
