// Tests of results/plot_kernel_regions.py on a small table in the format
// build/tailor_kernel_regions writes: it makes the plot, and a missing file,
// a table without the expected columns or a bad number each give one error
// line and exit 1. Skipped when Debian's /usr/bin/python3 lacks matplotlib.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "test_support.h"

namespace tailor::pd {
namespace {

namespace fs = std::filesystem;
using tailor::testing::CommandResult;
using tailor::testing::run_shell;
using tailor::testing::scratch_dir;
using tailor::testing::write_text;

constexpr const char* kPython = "/usr/bin/python3";
const std::string kHeader =
    "surface\tnodes\tcut_points\troute\treference_ms\tfast_ms\tratio\treference_settled\t"
    "fast_settled\n";

std::string quoted(const fs::path& p) {
  std::string q(1, '\'');  // (not "'" + ...: GCC 12 warns wrongly about that, -Wrestrict)
  q += p.string();
  q += '\'';
  return q;
}

CommandResult run_plot(const fs::path& dir, const std::string& args) {
  const fs::path script = fs::path(TAILOR_SOURCE_DIR) / "results" / "plot_kernel_regions.py";
  return run_shell("MPLCONFIGDIR=" + quoted(dir / "mplconfig") + " " + kPython + " " +
                   quoted(script) + " " + args);
}

bool have_matplotlib() {
  return fs::exists(kPython) &&
         run_shell(std::string(kPython) + " -c 'import matplotlib'").exit_code == 0;
}

TEST(KernelRegionsPlot, PlotsATable) {
  if (!have_matplotlib()) GTEST_SKIP() << kPython << " cannot import matplotlib";
  const fs::path dir = scratch_dir("kernel_plot");
  write_text(dir / "k.tsv", kHeader +
                                "a\t30000\t8\tmeet\t10.0\t0.2\t50.00\t100000\t5000\n"
                                "a\t5000\t1\tsingle\t0.1\t0.08\t1.25\t900\t700\n"
                                "b\t20000\t39\tstrip\t54.0\t1.5\t36.00\t600000\t25000\n");
  const CommandResult r = run_plot(dir, quoted(dir / "k.tsv") + " --out " + quoted(dir / "k.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(dir / "k.png"));
  EXPECT_GT(fs::file_size(dir / "k.png"), 1000u);
  EXPECT_FALSE(fs::exists(dir / "k.png.tmp.png"));  // written atomically
}

TEST(KernelRegionsPlot, BadInputGivesOneLine) {
  if (!have_matplotlib()) GTEST_SKIP() << kPython << " cannot import matplotlib";
  const fs::path dir = scratch_dir("kernel_plot_bad");
  write_text(dir / "columns.tsv", "surface\tnodes\n a\t1\n");
  write_text(dir / "number.tsv", kHeader + "a\tmany\t8\tmeet\t10\t0.2\t50\t1\t1\n");
  write_text(dir / "empty.tsv", kHeader);
  for (const auto& [file, says] : {std::pair{"missing.tsv", "cannot read"},
                                   {"columns.tsv", "missing columns"},
                                   {"number.tsv", ":2: bad number"},
                                   {"empty.tsv", "no regions"}}) {
    const CommandResult r = run_plot(dir, quoted(dir / file));
    EXPECT_EQ(r.exit_code, 1) << file << ": " << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << file << ": " << r.output;
    EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << file << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "number.png"));
}

}  // namespace
}  // namespace tailor::pd
