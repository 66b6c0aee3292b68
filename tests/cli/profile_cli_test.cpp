// Profiling from the CLI: decompose records per-phase seconds and counts in
// decomposition.json and the log's root attributes; --profile adds
// profile.h5 with one row per kernel call, as many as the counters say;
// consistent does the same for a joint run; --cross-evaluate writes every
// criterion's cost of the result.
#include <filesystem>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "criteria/builtin.h"
#include "framework/io/hdf5_file.h"
#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

TEST(ProfileCli, DecomposeRecordsPhasesCountsAndKernelCalls) {
  const fs::path dir = scratch_dir("profile_cli");
  const fs::path mesh = dir / "g3.off";
  ASSERT_EQ(
      run_cli(fmt::format("generate --genus 3 --vertices 3000 --out {}", mesh.string())).exit_code,
      0);
  const fs::path out = dir / "out";
  const auto r = run_cli(
      fmt::format("decompose {} --out {} --profile --cross-evaluate", mesh.string(), out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto dec = read_json(out / "decomposition.json");
  const auto& p = dec.at("profile");
  for (const char* key :
       {"phase_read_seconds", "phase_checks_seconds", "phase_cut_system_seconds",
        "phase_pants_cycles_seconds", "phase_search_seconds", "kernel_calls", "kernel_seconds",
        "kernel_settled", "trace_cycle_calls", "cut_along_edges_calls", "refinement_splits",
        "moves_evaluated", "log_writing_seconds", "read_file_seconds", "checks_seconds"})
    EXPECT_TRUE(p.contains(key)) << key;
  EXPECT_GT(p.at("kernel_calls").get<double>(), 0);
  EXPECT_EQ(p.at("moves_evaluated").get<int>(), dec.at("search").at("evaluated").get<int>());
  EXPECT_GT(p.at("refinement_splits").get<double>(), 0);

  // profile.h5: one row per kernel call; its attributes repeat the counters.
  const io::H5Reader h5((out / "profile.h5").string());
  EXPECT_EQ(h5.attr_string("/", "schema"), "tailor-profile");
  std::size_t rows = 0, cols = 0;
  const auto nodes = h5.read_i32("kernel_calls/nodes", &rows, &cols);
  EXPECT_EQ(static_cast<double>(rows), p.at("kernel_calls").get<double>());
  const auto seconds = h5.read_f64("kernel_calls/seconds", &rows, &cols);
  double sum = 0;
  for (double s : seconds) sum += s;
  EXPECT_NEAR(sum, p.at("kernel_seconds").get<double>(), 1e-9);
  for (int n : nodes) EXPECT_GT(n, 0);
  EXPECT_DOUBLE_EQ(h5.attr_f64("/", "kernel_calls"), p.at("kernel_calls").get<double>());

  // The log's root attributes carry the same values.
  const io::H5Reader log((out / "trajectory.h5").string());
  EXPECT_DOUBLE_EQ(log.attr_f64("/", "profile_kernel_calls"), p.at("kernel_calls").get<double>());
  EXPECT_GT(log.attr_f64("/", "profile_phase_search_seconds"), 0);

  // Cross-evaluation: every criterion; under `length` (no patch term, no
  // fields) its own value is the decomposition's total.
  const auto ev = read_json(out / "evaluation.json");
  for (const auto& name : cli_criteria()) EXPECT_TRUE(ev.contains("eval_" + name));
  EXPECT_NEAR(ev.at("eval_length").get<double>(), dec.at("total_cost").get<double>(),
              1e-9 * dec.at("total_cost").get<double>());
  EXPECT_GE(ev.at("pants_area_cv").get<double>(), 0);

  // Without --profile: the counters, but no table.
  const fs::path plain = dir / "plain";
  ASSERT_EQ(
      run_cli(fmt::format("decompose {} --out {} -q", mesh.string(), plain.string())).exit_code, 0);
  EXPECT_TRUE(read_json(plain / "decomposition.json").at("profile").contains("kernel_calls"));
  EXPECT_FALSE(fs::exists(plain / "profile.h5"));
  EXPECT_FALSE(fs::exists(plain / "evaluation.json"));
}

TEST(ProfileCli, ConsistentProfilesTheJointRun) {
  const fs::path dir = scratch_dir("profile_cli_consistent");
  for (const auto& [name, n] : {std::pair{"a.off", 1500}, std::pair{"b.off", 1800}})
    ASSERT_EQ(
        run_cli(fmt::format("generate --genus 2 --vertices {} --out {}", n, (dir / name).string()))
            .exit_code,
        0);
  const fs::path out = dir / "out";
  const auto r =
      run_cli(fmt::format("consistent {} {} --out {} --profile -q", (dir / "a.off").string(),
                          (dir / "b.off").string(), out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = read_json(out / "consistent.json");
  ASSERT_TRUE(summary.contains("profile"));
  const double calls = summary.at("profile").at("kernel_calls").get<double>();
  EXPECT_GT(calls, 0);
  const io::H5Reader h5((out / "profile.h5").string());
  std::size_t rows = 0, cols = 0;
  h5.read_i32("kernel_calls/settled", &rows, &cols);
  EXPECT_EQ(static_cast<double>(rows), calls);
}

}  // namespace
}  // namespace tailor::testing
