// Issue 31: a corrupt .h5 file on which libhdf5 1.10 itself crashes
// (tests/fuzz/known_hdf5/validate_sigsegv.h5: SIGSEGV in H5F__accum_read)
// is read first in a guarded child (framework/io/guarded_read.h), so every
// reader of a user-given .h5 refuses it in one line instead of dying: validate
// and view of the file itself, and validate, view and morph of a map folder
// or a decompose folder whose .h5 was replaced by it.
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

const fs::path& reproducer() {
  static const fs::path p =
      fs::path(TAILOR_SOURCE_DIR) / "tests" / "fuzz" / "known_hdf5" / "validate_sigsegv.h5";
  return p;
}

constexpr const char* kRefusal = "corrupt or unreadable HDF5 file";

TEST(Hdf5GuardCli, TheLibhdf5CrashReproducerIsOneLine) {
  ASSERT_TRUE(fs::exists(reproducer()));
  expect_one_line_refusal(run_cli("validate " + reproducer().string()), kRefusal);
  const fs::path dir = scratch_dir("hdf5_guard_file");
  expect_one_line_refusal(
      run_cli("view " + reproducer().string() + " --out " + (dir / "v.html").string()), kRefusal);
  EXPECT_FALSE(fs::exists(dir / "v.html"));
  // Under another name (a log's or a map's): the same.
  fs::copy_file(reproducer(), dir / "trajectory.h5");
  expect_one_line_refusal(run_cli("validate " + (dir / "trajectory.h5").string() + " --step 0"),
                          kRefusal);
}

TEST(Hdf5GuardCli, FoldersWhoseH5IsTheReproducerAreRefused) {
  const fs::path dir = scratch_dir("hdf5_guard_folders");
  const fs::path a = generated_surface_file(dir, 2, 1000);
  const fs::path b = bent_surface_file(dir, 2, 1100, 20, 0);
  ASSERT_EQ(
      run_cli("decompose -q " + a.string() + " --out " + (dir / "d").string() + " --max-steps 1")
          .exit_code,
      0);
  fs::copy_file(reproducer(), dir / "d" / "trajectory.h5", fs::copy_options::overwrite_existing);
  expect_one_line_refusal(run_cli("view " + (dir / "d").string()), kRefusal);

  const auto r = run_cli("map -q " + a.string() + " " + b.string() + " --out " +
                         (dir / "m").string() + " --max-steps 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json metrics = read_json(dir / "m" / "metrics.json");
  const fs::path map_file = dir / "m" / metrics["files"]["map"].get<std::string>();
  fs::copy_file(reproducer(), map_file, fs::copy_options::overwrite_existing);
  expect_one_line_refusal(run_cli("validate -q " + (dir / "m").string()), kRefusal);
  expect_one_line_refusal(run_cli("view " + (dir / "m").string() + " --no-search"), kRefusal);
  expect_one_line_refusal(
      run_cli("morph " + (dir / "m").string() + " --frames 2 --out " + (dir / "frames").string()),
      kRefusal);
  EXPECT_FALSE(fs::exists(dir / "frames" / "frame_000.ply"));
}

}  // namespace
}  // namespace tailor::testing
