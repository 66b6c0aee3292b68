// Regression tests of issue 31 item 8: a given input that holds nothing is an
// error, never "not given". `--loops` (decompose and consistent) with an
// empty or comment-only file, a folder or /dev/zero; a correspondence whose
// surface has "cut_loops": [] (its own loops used to be computed and the run
// recorded as "given"), "surfaces": [] or "landmarks": []. And a surgery
// mismatch message that names the surface that differs.
#include <filesystem>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "framework/core/error.h"
#include "framework/pd/cut_system.h"
#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

TEST(GivenInputs, LoopsFilesThatHoldNothingAreRefused) {
  const fs::path dir = scratch_dir("given_loops");
  write_text(dir / "empty.txt", "");
  write_text(dir / "comments.txt", "# loops of the handles\n\n   # none yet\n,\t,\n");
  fs::create_directories(dir / "folder");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {(dir / "empty.txt").string(), "lists no loops"},
      {(dir / "comments.txt").string(), "lists no loops"},
      {(dir / "folder").string(), "is a folder, not the loops file"},
      {"/dev/zero", "is not text"},
      {(dir / "missing.txt").string(), "cannot open the loops file"}};
  for (const auto& [file, fragment] : cases)
    EXPECT_THROW(pd::read_loops_file(file), ReadError) << file;

  const fs::path a = generated_surface_file(dir, 2, 2000), b = generated_surface_file(dir, 2, 2500);
  for (const auto& [file, fragment] : cases) {
    SCOPED_TRACE(file);
    expect_one_line_refusal(run_cli(fmt::format("decompose -q {} --out {} --loops {}", a.string(),
                                                (dir / "d").string(), file)),
                            fragment);
    expect_one_line_refusal(
        run_cli(fmt::format("consistent -q {} {} --out {} --loops {} {}", a.string(), b.string(),
                            (dir / "c").string(), file, file)),
        fragment);
  }
  EXPECT_FALSE(fs::exists(dir / "d"));
  EXPECT_FALSE(fs::exists(dir / "c"));
}

TEST(GivenInputs, CorrespondencesThatGiveNothingAreRefused) {
  const fs::path dir = scratch_dir("given_correspondence");
  const fs::path a = generated_surface_file(dir, 2, 2000), b = generated_surface_file(dir, 2, 2500);
  const fs::path out = dir / "out";
  ASSERT_EQ(
      run_cli(fmt::format("consistent -q {} {} --out {}", a.string(), b.string(), out.string()))
          .exit_code,
      0);
  const nlohmann::json corr = read_json(out / "correspondence.json");
  ASSERT_EQ(corr["surfaces"].size(), 2u);
  auto refused = [&](const nlohmann::json& j, const std::string& fragment) {
    write_text(dir / "c.json", j.dump());
    expect_one_line_refusal(
        run_cli(fmt::format("consistent -q {} {} --out {} --correspondence {}", a.string(),
                            b.string(), (dir / "again").string(), (dir / "c.json").string())),
        fragment);
    EXPECT_FALSE(fs::exists(dir / "again"));
  };
  nlohmann::json j = corr;
  j["surfaces"][1]["cut_loops"] = nlohmann::json::array();
  refused(j, "surface 1: the cut loops are given, but there are none (the surface has genus 2");
  j = corr;
  j["surfaces"] = nlohmann::json::array();
  refused(j, "\"surfaces\" is empty and there are no landmarks");
  j = corr;
  j["landmarks"] = nlohmann::json::array();
  refused(j, "given empty, it holds nothing");
}

// Issue 31 item 10: the message named surface 0 twice ("surface 0 has 2
// surgery points, surface 0 has 2"); it names the surface that differs.
TEST(GivenInputs, MismatchedSurgeryPlansNameTheSurfaceThatDiffers) {
  const fs::path dir = scratch_dir("given_surgery");
  const fs::path a = generated_surface_file(dir, 2, 2000), b = generated_surface_file(dir, 2, 2500);
  write_text(dir / "plan.json", R"({"surfaces": [{"points": [10, 500], "pairs": [[0, 1]]},
                                                 {"points": [10, 500, 900], "pairs": [[0, 1]]}]})");
  const auto r =
      run_cli(fmt::format("consistent -q {} {} --out {} --surgery {}", a.string(), b.string(),
                          (dir / "o").string(), (dir / "plan.json").string()));
  expect_one_line_refusal(r, "surface 1 has 3 surgery points and 1 pairs, surface 0 has 2 and 1");
  EXPECT_EQ(r.output.find("surface 0 has 2 surgery points, surface 0"), std::string::npos);
}

}  // namespace
}  // namespace tailor::testing
