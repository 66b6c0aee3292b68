// Regression tests of issue 31 item 13 (suite size): a grid of 10^6 jobs was
// accepted (1.1 GB to list them), 10^9 ended in bad_alloc, and 10^6 invalid
// generated models printed one error line each. The job count (models x
// configurations x repeats) is counted before any job is formed and refused
// above "max_jobs" / --max-jobs (default 100000) with one line saying how to
// raise it; a suite's problems are shown 10 at most, then "... and K more".
#include <chrono>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

nlohmann::json range(int n) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < n; ++i) a.push_back(i);
  return a;
}

// A decompose suite of one generated model and a grid of 1000^keys configurations.
fs::path grid_suite(const fs::path& dir, const std::string& name, int keys) {
  nlohmann::json grid = nlohmann::json::object();
  const char* names[] = {"max_steps", "cut_roots", "time_limit"};
  for (int k = 0; k < keys; ++k) grid[names[k]] = range(1000);
  const nlohmann::json suite = {{"models", {{{"generate", {{"genus", 2}, {"vertices", 1000}}}}}},
                                {"grid", grid}};
  write_text(dir / name, suite.dump());
  return dir / name;
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif
#else
constexpr bool kAsan = false;
#endif

TEST(SuiteLimits, HugeGridsAreRefusedInOneLineBeforeListing) {
  const fs::path dir = scratch_dir("suite_limits_grid");
  for (int keys : {2, 3}) {
    const fs::path suite = grid_suite(dir, fmt::format("grid{}.json", keys), keys);
    const auto t0 = std::chrono::steady_clock::now();
    // 10^9 jobs would take ~1.3 TB to list: with 3 GB of address space an
    // attempt fails as bad_alloc (exit 3). AddressSanitizer reserves more
    // address space than that up front, so a sanitized build goes unlimited.
    const std::string limit = kAsan ? "" : "ulimit -v 3000000; ";
    const auto r =
        run_shell(fmt::format("{}{} experiment {} --dry-run", limit, TAILOR_CLI, suite.string()));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(count_occurrences(r.output, "\n"), 1) << r.output;
    EXPECT_EQ(count_occurrences(r.output, "error: "), 1) << r.output;
    EXPECT_NE(r.output.find(fmt::format("at least {} jobs", keys == 2 ? "1000000" : "1000000000")),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("more than the limit of 100000"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("\"max_jobs\""), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--max-jobs"), std::string::npos) << r.output;
    EXPECT_LT(seconds_since(t0), 5.0);
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

TEST(SuiteLimits, TheLimitIsRaisedBySuiteKeyOrFlag) {
  const fs::path dir = scratch_dir("suite_limits_raise");
  nlohmann::json suite = {{"models", {{{"generate", {{"genus", 2}, {"vertices", 1000}}}}}},
                          {"grid", {{"max_steps", range(4)}, {"cut_roots", range(3)}}},
                          {"repeats", 2}};
  suite["max_jobs"] = 23;
  write_text(dir / "s.json", suite.dump());
  auto r = run_cli("experiment " + (dir / "s.json").string() + " --dry-run");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(count_occurrences(r.output, "\n"), 1) << r.output;
  EXPECT_NE(r.output.find("at least 24 jobs (1 model x 12 configurations x 2 repeats), more than "
                          "the limit of 23"),
            std::string::npos)
      << r.output;
  // --max-jobs wins over the suite's key.
  r = run_cli("experiment " + (dir / "s.json").string() + " --dry-run --max-jobs 24");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(": 24 jobs"), std::string::npos) << r.output;
  suite["max_jobs"] = 24;
  write_text(dir / "s.json", suite.dump());
  EXPECT_EQ(run_cli("experiment " + (dir / "s.json").string() + " --dry-run").exit_code, 0);
  // The limit itself is checked first, exactly (no truncation, no 0).
  for (const nlohmann::json& bad : {nlohmann::json(0), nlohmann::json(24.5),
                                    nlohmann::json(4294967320LL), nlohmann::json("24")}) {
    suite["max_jobs"] = bad;
    write_text(dir / "s.json", suite.dump());
    r = run_cli("experiment " + (dir / "s.json").string() + " --dry-run");
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
    EXPECT_EQ(count_occurrences(r.output, "\n"), 1) << r.output;
    EXPECT_NE(r.output.find("'max_jobs' must be an integer in 1..10000000"), std::string::npos)
        << r.output;
  }
  suite.erase("max_jobs");
  write_text(dir / "s.json", suite.dump());
  for (const char* bad : {"0", "10000001", "x"}) {
    r = run_cli("experiment " + (dir / "s.json").string() + " --dry-run --max-jobs " + bad);
    EXPECT_TRUE(r.exit_code == 1 || r.exit_code == 2) << r.output;
    EXPECT_NE(r.output.find("--max-jobs"), std::string::npos) << r.output;
  }
}

TEST(SuiteLimits, ManyInvalidGeneratedModelsGiveAtMostElevenLines) {
  const fs::path dir = scratch_dir("suite_limits_models");
  // 10^6 generated models (every one invalid: genus 0, too few vertices) are
  // over the limit: one line, at once.
  nlohmann::json suite = {
      {"models", {{{"generate", {{"genus", range(1000)}, {"vertices", range(1000)}}}}}}};
  write_text(dir / "m6.json", suite.dump());
  const auto t0 = std::chrono::steady_clock::now();
  auto r = run_cli("experiment " + (dir / "m6.json").string() + " --dry-run");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(count_occurrences(r.output, "\n"), 1) << r.output;
  EXPECT_NE(r.output.find("at least 1000000 jobs"), std::string::npos) << r.output;
  EXPECT_LT(seconds_since(t0), 5.0);
  // Within the limit, each is a problem: the first 10 are shown, then a count.
  r = run_cli("experiment " + (dir / "m6.json").string() + " --dry-run --max-jobs 1000000");
  EXPECT_EQ(r.exit_code, 2) << r.output.substr(0, 2000);
  EXPECT_EQ(count_occurrences(r.output, "\n"), 11) << r.output.substr(0, 2000);
  EXPECT_EQ(count_occurrences(r.output, "error: "), 11) << r.output.substr(0, 2000);
  EXPECT_NE(r.output.find("genus must be between 1 and"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("... and 999990 more problems"), std::string::npos) << r.output;
  // A few problems are all shown, with no count line.
  suite["models"][0]["generate"]["genus"] = range(3);
  suite["models"][0]["generate"]["vertices"] = 1000;
  write_text(dir / "m3.json", suite.dump());
  r = run_cli("experiment " + (dir / "m3.json").string() + " --dry-run");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(count_occurrences(r.output, "\n"), 1) << r.output;  // genus 1 and 2 are fine
  EXPECT_EQ(count_occurrences(r.output, "more problem"), 0) << r.output;
}

}  // namespace
}  // namespace tailor::testing
