// End-to-end: `tailor decompose --search ...` writes a trajectory log whose
// every step validates (`tailor validate LOG.h5 [--step K]`), the plot script
// reads it, and bad search options are rejected before any work.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

TEST(SearchCli, GreedyRunLogsValidSteps) {
  const fs::path dir = scratch_dir("greedy");
  const fs::path mesh = dir / "g3.off";
  ASSERT_EQ(run_cli("generate --genus 3 --vertices 3000 --out " + mesh.string()).exit_code, 0);
  const auto r = run_cli("decompose " + mesh.string() + " --pairing order --search greedy --out " +
                         (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("step 1:"), std::string::npos) << r.output;  // progress lines
  const fs::path log = dir / "out" / "trajectory.h5";
  ASSERT_TRUE(fs::exists(log));
  const auto v = run_cli("validate " + log.string());
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_NE(v.output.find("step 0"), std::string::npos);
  EXPECT_EQ(run_cli("validate " + log.string() + " --step 1").exit_code, 0);
  EXPECT_EQ(run_cli("validate " + log.string() + " --step 999").exit_code, 1);
  std::ifstream in(dir / "out" / "decomposition.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_LE(j["total_cost"].get<double>(), j["search"]["initial_cost"].get<double>());
  EXPECT_EQ(j["search"]["strategy"], "greedy");
  if (std::system("/usr/bin/python3 -c 'import h5py, matplotlib' > /dev/null 2>&1") == 0) {
    const std::string cmd = std::string("/usr/bin/python3 ") + TAILOR_SOURCE_DIR +
                            "/results/plot_trajectory.py " + log.string() + " --out " +
                            (dir / "plot").string() + " > /dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    EXPECT_TRUE(fs::exists(dir / "plot_cost.png"));
  }
}

TEST(SearchCli, BeamLogValidatesEveryBranch) {
  const fs::path dir = scratch_dir("beam");
  const fs::path mesh = dir / "g2.off";
  ASSERT_EQ(run_cli("generate --genus 2 --vertices 2500 --out " + mesh.string()).exit_code, 0);
  const auto r = run_cli("decompose -q " + mesh.string() +
                         " --search beam --beam-width 3 --beam-depth 3 --criterion length2 --out " +
                         (dir / "out").string() + " --log " + (dir / "run.h5").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto v = run_cli("validate " + (dir / "run.h5").string());
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_EQ(run_cli("validate " + (dir / "out" / "decomposition.json").string()).exit_code, 0);
}

TEST(SearchCli, BadOptionsFailBeforeWork) {
  const fs::path dir = scratch_dir("bad");
  const fs::path mesh = dir / "g2.off";
  ASSERT_EQ(run_cli("generate --genus 2 --vertices 2000 --out " + mesh.string()).exit_code, 0);
  for (const char* opts :
       {"--search annealing", "--beam-width 0", "--max-steps -2", "--criterion curvy",
        "--symmetry-plane 0,0,0,0,0,0 --criterion symmetry", "--lookahead-depth 0"}) {
    SCOPED_TRACE(opts);
    const auto r =
        run_cli("decompose " + mesh.string() + " " + opts + " --out " + (dir / "out").string());
    EXPECT_NE(r.exit_code, 0);
    EXPECT_FALSE(fs::exists(dir / "out")) << "no output folder for rejected options";
  }
}

// The criterion and strategy flags come from the plugins' registrations:
// listed in --help with their plugins, checked, recorded, and ignored with a
// warning when the chosen plugin does not take them.
TEST(SearchCli, PluginOptionFlagsAreDerivedCheckedAndRecorded) {
  const auto help = run_cli("decompose --help");
  for (const char* f : {"--field-floor", "--alpha-m", "--symmetry-plane", "--beam-width",
                        "--beam-depth", "--lookahead-depth", "--max-states"})
    EXPECT_NE(help.output.find(f), std::string::npos) << f;
  EXPECT_NE(help.output.find("criterion minima, symmetry, combined"), std::string::npos)
      << help.output;
  const fs::path dir = scratch_dir("plugin_flags");
  const fs::path mesh = dir / "g2.off";
  ASSERT_EQ(run_cli("generate --genus 2 --vertices 2000 --out " + mesh.string()).exit_code, 0);
  // Options of other plugins: a warning, and the run goes on.
  const auto w = run_cli("decompose " + mesh.string() + " --no-log --alpha-m 2 --beam-width 3 " +
                         "--out " + (dir / "w").string());
  ASSERT_EQ(w.exit_code, 0) << w.output;
  EXPECT_NE(w.output.find("warning: --alpha-m is not an option of criterion 'length'"),
            std::string::npos)
      << w.output;
  EXPECT_NE(w.output.find("warning: --beam-width is not an option of search 'greedy'"),
            std::string::npos)
      << w.output;
  // The chosen plugins' options, defaults filled in, in decomposition.json.
  write_text(dir / "criterion.json", R"({"field_floor": 0.1, "alpha_m": 3})");
  const auto r =
      run_cli("decompose " + mesh.string() + " --no-log --criterion minima --criterion-config " +
              (dir / "criterion.json").string() +
              " --search beam --beam-width 2 --beam-depth 2 --out " + (dir / "r").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json d = read_json(dir / "r" / "decomposition.json");
  EXPECT_EQ(d["options"]["criterion_options"], (nlohmann::json{{"field_floor", 0.1}}));
  EXPECT_EQ(d["options"]["search_options"], (nlohmann::json{{"beam_width", 2}, {"beam_depth", 2}}));
  // Bad values and unknown keys: one line, exit 2, no output.
  write_text(dir / "bogus.json", R"({"bogus": 1})");
  for (const std::string& opts :
       {std::string("--field-floor 0"), std::string("--alpha-m x --criterion combined"),
        std::string("--max-states 0 --search exhaustive"),
        "--criterion-config " + (dir / "bogus.json").string()}) {
    SCOPED_TRACE(opts);
    const auto b =
        run_cli("decompose " + mesh.string() + " " + opts + " --out " + (dir / "bad").string());
    EXPECT_EQ(b.exit_code, 2) << b.output;
    EXPECT_NE(b.output.find("error: "), std::string::npos) << b.output;
    EXPECT_FALSE(fs::exists(dir / "bad"));
  }
}

}  // namespace
}  // namespace tailor::testing
