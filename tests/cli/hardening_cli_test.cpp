// Regression tests of issue 31 (hostile or careless inputs and tampered
// outputs): every refusal is one "error:" line with exit 1 or 2, never a
// crash. A map .h5 with a face index off the mesh (view used to SIGSEGV),
// short or negative; metrics.json with markup where numbers belong; a model
// named with HTML and "<!--<script>" (the page must stay inert and load);
// JSON nested 10^5 deep in every JSON input; JSON numbers that used to be
// truncated (4294967296 -> 0, 5.7 -> 5) in surgery, correspondence, suite and
// decomposition.json; model names with '|', HTML, tab and newline in the
// experiment summary.
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// A refusal: the exit status, one "error:" line naming `fragment`.
void expect_refusal(const CommandResult& r, const std::string& fragment, int exit_code = -1) {
  if (exit_code >= 0)
    EXPECT_EQ(r.exit_code, exit_code) << r.output;
  else
    EXPECT_TRUE(r.exit_code == 1 || r.exit_code == 2) << r.exit_code << ": " << r.output;
  EXPECT_EQ(count(r.output, "error: "), 1) << r.output;
  EXPECT_NE(r.output.find(fragment), std::string::npos) << r.output;
}

TEST(HardeningCli, DeeplyNestedJsonIsOneLineEverywhere) {
  const fs::path dir = scratch_dir("hardening_deep");
  const fs::path m = generated_surface_file(dir, 2, 1500);
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  std::string deep_object;
  for (int i = 0; i < 100000; ++i) deep_object += "{\"a\":";
  deep_object += "1" + std::string(100000, '}');
  write_text(dir / "deep.json", deep);
  write_text(dir / "deep_object.json", deep_object);
  ASSERT_EQ(run_cli("decompose -q " + m.string() + " --out " + (dir / "d").string()).exit_code, 0);
  // A decomposition.json that deep (view and validate read it).
  fs::copy(dir / "d", dir / "deep_d", fs::copy_options::recursive);
  fs::remove(dir / "deep_d" / "trajectory.h5");
  write_text(dir / "deep_d" / "decomposition.json", deep_object);
  for (const std::string file : {"deep.json", "deep_object.json"}) {
    SCOPED_TRACE(file);
    const std::string f = (dir / file).string();
    expect_refusal(run_cli("decompose -q " + m.string() + " --out " + (dir / "o").string() +
                           " --criterion-config " + f),
                   "nested deeper than 256 levels", 1);
    expect_refusal(run_cli("decompose -q " + m.string() + " --out " + (dir / "o").string() +
                           " --surgery " + f),
                   "nested deeper than 256 levels", 1);
    expect_refusal(run_cli("experiment -q " + f + " --out " + (dir / "e").string() + " --dry-run"),
                   "nested deeper than 256 levels", 1);
    expect_refusal(run_cli("consistent -q " + m.string() + " " + m.string() + " --out " +
                           (dir / "c").string() + " --correspondence " + f),
                   "nested deeper than 256 levels", 1);
  }
  expect_refusal(run_cli("view " + (dir / "deep_d").string()), "nested deeper", 1);
  const auto v = run_cli("validate " + (dir / "deep_d").string());
  EXPECT_EQ(v.exit_code, 1) << v.output;
  EXPECT_NE(v.output.find("nested deeper"), std::string::npos) << v.output;
}

TEST(HardeningCli, JsonNumbersAreNeverTruncated) {
  const fs::path dir = scratch_dir("hardening_numbers");
  const fs::path m = generated_surface_file(dir, 2, 1500);
  const fs::path b = bent_surface_file(dir, 2, 1500, 20, 0);
  struct Case {
    std::string file, text, command, fragment;
  };
  const std::string decompose =
      "decompose -q " + m.string() + " --out " + (dir / "o").string() + " --surgery ";
  const std::string consistent = "consistent -q " + m.string() + " " + b.string() + " --out " +
                                 (dir / "c").string() + " --correspondence ";
  const std::string experiment = "experiment -q --dry-run --out " + (dir / "e").string() + " ";
  const std::vector<Case> cases = {
      {"s1.json", R"({"points": [4294967296, 10], "pairs": [[0, 1]]})", decompose,
       "surgery point 0: a vertex id must be an integer in 0..2147483647, got 4294967296"},
      {"s2.json", R"({"points": [{"vertex": 5.7}, 10], "pairs": [[0, 1]]})", decompose,
       "\"vertex\" must be an integer in 0..2147483647, got 5.7"},
      {"s3.json", R"({"points": [3, 10], "pairs": [[0, 4294967297]]})", decompose,
       "surgery: pair 0 must be an integer"},
      {"c1.json", R"({"landmarks": [[1, 2, 5.7], [1, 2, 3]]})", consistent,
       "landmark 2 of surface 0: a vertex id must be an integer"},
      {"c2.json", R"({"pairing": [[0, 1.5]], "surfaces": [{"cut_loops": []}, {"cut_loops": []}]})",
       consistent, "pairing step 0 must be an integer"},
      {"c3.json", R"({"surfaces": [{"cut_loops": [[1, 2, 4294967296]]}, {"cut_loops": []}]})",
       consistent, "surface 0 cut_loops[0][2] must be an integer in 0..2147483647, got 4294967296"},
      {"c4.json", R"({"surfaces": [{"cut_loops": [[1, 2, 3]], "boundary_loops": [[0.5]]}]})",
       consistent, "surface 0 boundary_loops[0][0]"},
      {"e1.json", R"({"models": [{"generate": {"genus": 4294967299, "vertices": 1000}}]})",
       experiment, "'genus' must be an integer in 0..2147483647, got 4294967299"},
      {"e2.json", R"({"models": ["m.off"], "threads": 4294967297})", experiment,
       "'threads' must be an integer in 0..2147483647, got 4294967297"},
      {"e3.json", R"({"models": ["m.off"], "repeats": 2.5})", experiment,
       "'repeats' must be an integer in 1..1000, got 2.5"},
      {"e4.json", R"({"models": ["m.off"], "grid": {"max_steps": [4294967297]}})", experiment,
       "'max_steps' values must be an integer in 0..2147483647, got 4294967297"},
      {"e5.json", R"({"models": ["m.off"], "jobs": [{"max_steps": 5.5}]})", experiment,
       "'max_steps' values must be an integer"},
      {"e6.json", R"({"models": ["m.off"], "name": 5})", experiment, "'name' is a string, got 5"},
  };
  fs::copy_file(m, dir / "m.off");
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    write_text(dir / c.file, c.text);
    expect_refusal(run_cli(c.command + (dir / c.file).string()), c.fragment, 2);
  }
  EXPECT_FALSE(fs::exists(dir / "o" / "decomposition.json"));
  EXPECT_FALSE(fs::exists(dir / "c" / "consistent.json"));
  // decomposition.json: validate and view refuse a cycle vertex 5.7 or 2^32.
  ASSERT_EQ(run_cli("decompose -q " + m.string() + " --out " + (dir / "d").string()).exit_code, 0);
  for (const std::string value : {"4294967296", "5.7"}) {
    SCOPED_TRACE(value);
    const fs::path copy = dir / ("d_" + value);
    fs::copy(dir / "d", copy, fs::copy_options::recursive);
    fs::remove(copy / "trajectory.h5");
    nlohmann::json j = read_json(copy / "decomposition.json");
    j.erase("trajectory");
    j["cycles"][0][0] = nlohmann::json::parse(value);
    write_text(copy / "decomposition.json", j.dump());
    const auto v = run_cli("validate " + copy.string());
    EXPECT_EQ(v.exit_code, 1) << v.output;
    EXPECT_NE(v.output.find("cycles[0][0] must be an integer"), std::string::npos) << v.output;
    expect_refusal(run_cli("view " + copy.string()), "cycles[0][0] must be an integer", 1);
  }
}

}  // namespace
}  // namespace tailor::testing
