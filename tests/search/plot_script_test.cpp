// Tests of results/plot_trajectory.py on logs written by the C++ writer: it
// makes both plots and the summary CSV, reads an unfinished log, and fails
// with a one-line message on a missing or corrupt file. Skipped when Debian's
// /usr/bin/python3 lacks h5py, numpy or matplotlib.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "search/trajectory_log.h"
#include "test_support.h"

namespace tailor::search {
namespace {

namespace fs = std::filesystem;
using tailor::testing::scratch_dir;
using tailor::testing::write_text;

constexpr const char* kPython = "/usr/bin/python3";

using ScriptRun = tailor::testing::CommandResult;
using tailor::testing::run_shell;

std::string quoted(const fs::path& p) {
  std::string s = p.string();  // appended, not `"'" + ...`: GCC 12 warns falsely on that
  s.insert(s.begin(), '\'');
  s.push_back('\'');
  return s;
}

// Runs the plot script with a private matplotlib cache under `dir`.
ScriptRun run_plot(const fs::path& dir, const std::string& args) {
  const fs::path script = fs::path(TAILOR_SOURCE_DIR) / "results" / "plot_trajectory.py";
  return run_shell("MPLCONFIGDIR=" + quoted(dir / "mplconfig") + " " + kPython + " " +
                   quoted(script) + " " + args);
}

bool python_has_modules() {
  if (!fs::exists(kPython)) return false;
  return run_shell(std::string(kPython) + " -c 'import h5py, numpy, matplotlib'").exit_code == 0;
}

#define SKIP_WITHOUT_PYTHON()                                             \
  if (!python_has_modules())                                              \
  GTEST_SKIP() << kPython << " cannot import h5py, numpy and matplotlib " \
               << "(apt-get install python3-h5py python3-numpy python3-matplotlib)"

// A small but realistic search: an initial PD, then accepted A and S moves,
// each preceded by a batch of evaluated candidates (some failed, some
// already visited), the mesh growing now and then.
struct FakeRun {
  int steps = 0;
  int candidates = 0;
};

FakeRun write_run(const std::string& path, int n_steps, bool finish) {
  const RunInfo info{.input_path = "models/double_torus.off",
                     .input_sha256 = sha256_hex("double torus"),
                     .input_vertices = 8,
                     .input_faces = 12,
                     .genus = 2,
                     .boundaries = 0,
                     .config_json = R"({"search":"greedy","criterion":"length"})"};
  TrajectoryLog log(path, info);
  std::vector<Eigen::Vector3d> positions;
  for (int i = 0; i < 8; ++i) positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  std::vector<std::array<int, 3>> faces = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5},
                                           {0, 4, 5}, {0, 5, 1}, {2, 3, 7}, {2, 7, 6},
                                           {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  log.write_mesh(positions, faces);
  FakeRun run;
  double cost = 40.0, elapsed = 0.5;
  for (int s = 0; s < n_steps; ++s) {
    if (s > 0) {
      std::vector<CandidateRecord> rows;
      for (int c = 0; c < 9; ++c) {
        const bool failed = (c + s) % 7 == 0;
        const Outcome outcome =
            failed ? Outcome::Failed
                   : (c == 4 ? Outcome::Accepted
                             : (c % 5 == 1 ? Outcome::Visited
                                           : (c == 8 ? Outcome::Lookahead : Outcome::Rejected)));
        rows.push_back(
            {.step = s - 1,
             .cycle = c % 3,
             .move = c % 2 ? StepKind::S : StepKind::A,
             .alternative = c / 3,
             .cost = failed ? std::numeric_limits<double>::quiet_NaN() : cost - 1.0 + 0.75 * c,
             .seconds = 0.002 * (c + 1) * (c % 2 ? 3 : 1),
             .outcome = outcome});
      }
      log.append_candidates(rows);
      run.candidates += static_cast<int>(rows.size());
      cost -= 1.0 + 0.1 * s;
      if (s % 2 == 0) {  // refinement added a vertex
        positions.emplace_back(0.5, 0.5, -0.1 * s);
        faces.push_back({0, 1, static_cast<int>(positions.size()) - 1});
        log.write_mesh(positions, faces);
      }
    }
    StepRecord st;
    st.index = s;
    st.cycles = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 4, 6, 2 + s % 2}};
    st.cycle_costs = {cost / 3, cost / 3, cost / 3};
    st.total_cost = cost;
    st.move = s == 0 ? StepKind::Init : (s % 2 ? StepKind::A : StepKind::S);
    st.moved_cycle = s == 0 ? -1 : s % 3;
    st.alternative = s == 0 ? -1 : s % 2;
    st.parent = s - 1;
    st.seconds = s == 0 ? 0.5 : 0.05 * s;
    elapsed += st.seconds;
    st.elapsed = elapsed;
    st.pants = {{SlotRecord{.cycle = 0, .side = 1}, SlotRecord{.cycle = 1, .side = 1},
                 SlotRecord{.cycle = 2, .side = 1}},
                {SlotRecord{.cycle = 0, .side = -1}, SlotRecord{.cycle = 1, .side = -1},
                 SlotRecord{.cycle = 2, .side = -1}}};
    log.append_step(st);
    ++run.steps;
  }
  if (finish) log.finish(n_steps - 1, cost, SearchStatus::Converged);
  return run;
}

std::vector<std::string> read_lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

bool is_png(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::array<char, 8> sig{};
  in.read(sig.data(), sig.size());
  return in && std::string(sig.data(), 8) == "\x89PNG\r\n\x1a\n";
}

int count_lines(const std::string& s) {
  int n = 0;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) ++n;
  return n;
}

TEST(PlotScript, PlotsAFinishedRun) {
  SKIP_WITHOUT_PYTHON();
  const fs::path dir = scratch_dir("plot");
  const fs::path log = dir / "run.h5";
  const FakeRun run = write_run(log.string(), 7, true);
  ASSERT_EQ(run.candidates, 54);
  const fs::path prefix = dir / "out" / "run";
  const ScriptRun r = run_plot(dir, quoted(log) + " --out " + quoted(prefix));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("status converged"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("candidates: 54"), std::string::npos) << r.output;
  EXPECT_TRUE(is_png(prefix.string() + "_cost.png"));
  EXPECT_TRUE(is_png(prefix.string() + "_moves.png"));
  const auto csv = read_lines(prefix.string() + "_summary.csv");
  ASSERT_EQ(csv.size(), 1u + run.steps);
  EXPECT_EQ(csv[0], "step,move,moved_cycle,total_cost,seconds");
  EXPECT_EQ(csv[1].rfind("0,init,-1,40.0,", 0), 0u) << csv[1];
  EXPECT_EQ(csv[2].rfind("1,A,1,", 0), 0u) << csv[2];
  EXPECT_EQ(csv[3].rfind("2,S,2,", 0), 0u) << csv[3];
}

TEST(PlotScript, DefaultPrefixAndUnfinishedRun) {
  SKIP_WITHOUT_PYTHON();
  const fs::path dir = scratch_dir("plot");
  const fs::path log = dir / "live.h5";
  {
    // Destroyed without finish(), like a run that threw; the script still
    // plots whatever was flushed.
    const FakeRun run = write_run(log.string(), 3, false);
    EXPECT_EQ(run.steps, 3);
  }
  const ScriptRun r = run_plot(dir, quoted(log));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("status aborted"), std::string::npos) << r.output;
  EXPECT_TRUE(is_png(dir / "live_cost.png"));
  EXPECT_TRUE(is_png(dir / "live_moves.png"));
  EXPECT_EQ(read_lines(dir / "live_summary.csv").size(), 4u);
}

TEST(PlotScript, AnInitialDecompositionAloneHasNoCandidates) {
  SKIP_WITHOUT_PYTHON();
  const fs::path dir = scratch_dir("plot");
  const fs::path log = dir / "init.h5";
  write_run(log.string(), 1, true);
  const ScriptRun r = run_plot(dir, quoted(log) + " --out " + quoted(dir / "init"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("candidates: none"), std::string::npos) << r.output;
  EXPECT_EQ(read_lines(dir / "init_summary.csv").size(), 2u);
  EXPECT_TRUE(is_png(dir / "init_moves.png"));
}

TEST(PlotScript, MissingOrCorruptFilesFailWithOneLine) {
  SKIP_WITHOUT_PYTHON();
  const fs::path dir = scratch_dir("plot");
  const ScriptRun missing = run_plot(dir, quoted(dir / "nope.h5"));
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_EQ(count_lines(missing.output), 1) << missing.output;
  EXPECT_NE(missing.output.find("no such file"), std::string::npos) << missing.output;

  const fs::path text = dir / "corrupt.h5";
  write_text(text, "not an HDF5 file at all\n");
  const ScriptRun corrupt = run_plot(dir, quoted(text));
  EXPECT_NE(corrupt.exit_code, 0);
  EXPECT_EQ(count_lines(corrupt.output), 1) << corrupt.output;
  EXPECT_NE(corrupt.output.find("corrupt.h5"), std::string::npos) << corrupt.output;

  // A valid log cut short (as by a full disk): still one line.
  const fs::path log = dir / "whole.h5";
  write_run(log.string(), 4, true);
  const fs::path cut = dir / "cut.h5";
  {
    std::ifstream in(log, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    write_text(cut, bytes.substr(0, bytes.size() / 3));
  }
  const ScriptRun truncated = run_plot(dir, quoted(cut));
  EXPECT_NE(truncated.exit_code, 0);
  EXPECT_EQ(count_lines(truncated.output), 1) << truncated.output;
}

}  // namespace
}  // namespace tailor::search
