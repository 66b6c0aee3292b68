// End-to-end, defaults first: every search strategy, every criterion, every
// kernel and every pairing runs through `tailor decompose` with the default
// trajectory log on, and the log validates (`tailor validate LOG.h5`), holds
// only outcomes of the search vocabulary, and records the run's status.
// Choices come from the registries, so a new strategy or criterion is
// covered without editing this file.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "criteria/builtin.h"
#include "search/search.h"
#include "search/trajectory_log.h"
#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

const fs::path& shared_mesh() {
  static const fs::path mesh = [] {
    const fs::path p = scratch_dir("every_choice_mesh") / "g2.off";
    EXPECT_EQ(run_cli("generate --genus 2 --vertices 1500 --out " + p.string()).exit_code, 0);
    return p;
  }();
  return mesh;
}

// Runs decompose with `options` into a fresh folder and checks the outputs and the log.
void run_and_check(const std::string& name, const std::string& options) {
  SCOPED_TRACE(options);
  const fs::path out = scratch_dir("every_choice_" + name) / "out";
  const auto r =
      run_cli("decompose -q " + shared_mesh().string() + " --out " + out.string() + " " + options);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path log = out / "trajectory.h5";
  ASSERT_TRUE(fs::exists(log)) << "the default log is on";
  const auto v = run_cli("validate -q " + log.string());
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_EQ(run_cli("validate -q " + (out / "decomposition.json").string()).exit_code, 0);
  const search::TrajectoryContents c = search::read_trajectory_mesh(log.string());
  EXPECT_TRUE(search::parse_search_status(c.status)) << "status " << c.status;
  int accepted = 0;
  for (const auto& row : search::read_trajectory_candidates(log.string())) {
    EXPECT_NE(search::to_string(row.outcome), "unknown");
    accepted += row.outcome == search::Outcome::Accepted;
  }
  EXPECT_EQ(accepted, c.n_steps - 1) << "one accepted candidate per step after the initial one";
  std::ifstream in(out / "decomposition.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["search"]["status"].get<std::string>(), c.status);
}

TEST(EveryChoiceCli, EveryStrategyWithTheDefaultLog) {
  for (const std::string& s : cli_strategies())
    run_and_check("strategy_" + s,
                  "--search " + s + " --max-steps 3 --max-states 6 --beam-depth 2");
}

TEST(EveryChoiceCli, EveryCriterionWithTheDefaultLog) {
  for (const std::string& c : cli_criteria())
    run_and_check("criterion_" + c, "--criterion " + c + " --max-steps 2");
}

TEST(EveryChoiceCli, EveryKernelAndPairingWithTheDefaultLog) {
  for (const char* k : {"fast", "reference"})
    run_and_check(std::string("kernel_") + k, std::string("--max-steps 2 --kernel ") + k);
  for (const char* p : {"nearest", "order", "cheapest"})
    run_and_check(std::string("pairing_") + p, std::string("--max-steps 2 --pairing ") + p);
}

TEST(EveryChoiceCli, IncrementalOnAndOffWithTheDefaultLogAndProfile) {
  for (const char* i : {"on", "off"})
    for (const char* s : {"greedy", "lookahead", "beam"})
      run_and_check(std::string("incremental_") + i + "_" + s,
                    std::string("--max-steps 3 --beam-depth 2 --profile --cross-evaluate "
                                "--incremental ") +
                        i + " --search " + s);
  const auto bad =
      run_cli("decompose -q " + shared_mesh().string() + " --out " +
              (scratch_dir("every_choice_bad") / "out").string() + " --incremental maybe");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--incremental must be on or off"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace tailor::testing
