// End-to-end `tailor experiment`: a suite of generated models (one a torus,
// which fails) x criteria x strategies runs with --jobs 2; every job has its
// record and outputs, failures are recorded and counted in the exit status;
// a re-run skips finished jobs, redoes deleted and interrupted ones; serial
// and parallel runs give the same summary (timings aside); --summarize
// rebuilds it; --retry-failed reruns failures; a bad suite is refused whole,
// one line per problem, before anything runs.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "framework/mesh/mesh_check.h"
#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

TEST(ExperimentCli, RunsResumesSummarizesAndRefusesBadSuites) {
  const fs::path dir = scratch_dir("experiment_cli");
  for (const auto& [genus, vertices, name] : std::vector<std::tuple<int, int, std::string>>{
           {2, 2000, "g2.off"}, {3, 3000, "g3.off"}, {1, 1000, "torus.off"}})
    ASSERT_EQ(run_cli(fmt::format("generate --genus {} --vertices {} --out {}", genus, vertices,
                                  (dir / name).string()))
                  .exit_code,
              0);
  write_text(dir / "suite.json", R"({"name": "small", "models": ["g*.off", "torus.off"],
      "grid": {"criterion": ["length", "minima"], "search": ["greedy", "none"]},
      "threads": 1, "comment": "4 configurations x 3 models; the torus fails"})");
  const fs::path out = dir / "out";
  const auto r = run_cli("experiment " + (dir / "suite.json").string() + " --out " + out.string() +
                         " --jobs 2");
  EXPECT_EQ(r.exit_code, 14) << r.output;  // 10 + the torus' four jobs
  EXPECT_NE(r.output.find("[12/12]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ETA"), std::string::npos) << r.output;
  auto rows = read_tsv(out / "summary.tsv");
  ASSERT_EQ(rows.size(), 12u);
  int ok = 0;
  for (const auto& row : rows) {
    const fs::path job = out / "jobs" / row.at("id");
    EXPECT_TRUE(fs::exists(job / "job.json")) << row.at("id");
    EXPECT_TRUE(fs::exists(job / "stderr.log"));
    if (row.at("status") == "ok") {
      ++ok;
      EXPECT_TRUE(fs::exists(job / "out" / "decomposition.json"));
      EXPECT_NE(row.at("final_cost"), "");
      EXPECT_EQ(row.at("genus"), row.at("model") == "g2.off" ? "2" : "3");
      // Cross-evaluation: every criterion's cost; the length of a length-optimized
      // decomposition is its final cost (field-based criteria are re-evaluated
      // with fields computed on the refined mesh, so they differ slightly).
      for (const char* col : {"eval_length", "eval_minima", "eval_symmetry", "pants_area_cv"})
        EXPECT_NE(row.at(col), "") << col;
      if (row.at("criterion") == "length") {
        const double own = std::stod(row.at("eval_length"));
        EXPECT_NEAR(own, std::stod(row.at("final_cost")), 1e-4 * std::abs(own) + 1e-9);
      }
    } else {
      EXPECT_EQ(row.at("model"), "torus.off");
      EXPECT_NE(row.at("error").find("admits no pants decomposition"), std::string::npos);
    }
  }
  EXPECT_EQ(ok, 8);
  EXPECT_TRUE(fs::exists(out / "summary.md"));
  for (const char* png : {"reduction.png", "cross_eval.png", "time_vs_size.png",
                          "time_vs_genus.png", "cost_vs_time.png"})
    EXPECT_TRUE(fs::exists(out / png)) << png << "\n" << r.output;
  EXPECT_TRUE(fs::exists(out / "suite.json"));

  // A re-run skips everything; a deleted job and an interrupted one are redone.
  const auto again = run_cli("experiment -q --no-plots " + (dir / "suite.json").string() +
                             " --out " + out.string());
  EXPECT_EQ(again.exit_code, 14);
  EXPECT_EQ(without_timings(read_tsv(out / "summary.tsv")), without_timings(rows));
  std::string ok_id;
  for (const auto& row : rows)
    if (row.at("status") == "ok") ok_id = row.at("id");
  fs::remove_all(out / "jobs" / ok_id);
  fs::create_directories(out / "jobs" / (rows[0].at("id") + ".partial"));  // a leftover
  const auto resumed =
      run_cli("experiment " + (dir / "suite.json").string() + " --out " + out.string());
  EXPECT_EQ(resumed.exit_code, 14);
  EXPECT_NE(resumed.output.find("(1 run now, 11 skipped)"), std::string::npos) << resumed.output;
  EXPECT_EQ(without_timings(read_tsv(out / "summary.tsv")), without_timings(rows));

  // Serially, from scratch: the same summary.
  const fs::path serial = dir / "serial";
  EXPECT_EQ(run_cli("experiment -q --no-plots " + (dir / "suite.json").string() + " --out " +
                    serial.string())
                .exit_code,
            14);
  EXPECT_EQ(without_timings(read_tsv(serial / "summary.tsv")), without_timings(rows));

  // Two shards into one folder: together the same summary.
  const fs::path sharded = dir / "sharded";
  for (const char* shard : {"1/2", "2/2"})
    EXPECT_GE(run_cli("experiment -q --no-plots " + (dir / "suite.json").string() + " --out " +
                      sharded.string() + " --shard " + shard)
                  .exit_code,
              10);  // each shard fails its share of the torus' jobs
  EXPECT_EQ(without_timings(read_tsv(sharded / "summary.tsv")), without_timings(rows));
  EXPECT_EQ(run_cli("experiment " + (dir / "suite.json").string() + " --out " + sharded.string() +
                    " --shard 3/2")
                .exit_code,
            2);

  // --summarize rebuilds the summary from the jobs alone.
  fs::remove(serial / "summary.tsv");
  EXPECT_EQ(run_cli("experiment -q --no-plots --summarize " + serial.string()).exit_code, 14);
  EXPECT_EQ(without_timings(read_tsv(serial / "summary.tsv")), without_timings(rows));

  // --retry-failed runs the four failures again (and they fail again).
  const auto retry = run_cli("experiment --no-plots " + (dir / "suite.json").string() + " --out " +
                             serial.string() + " --retry-failed");
  EXPECT_EQ(retry.exit_code, 14);
  EXPECT_NE(retry.output.find("(4 run now, 8 skipped)"), std::string::npos) << retry.output;

  // A bad suite: every problem on its own line, exit 2, nothing written.
  write_text(dir / "bad.json", R"({"models": ["missing.off", "g2.off"], "extra": 1,
      "grid": {"criterion": ["lenght"], "serch": ["greedy"], "max_steps": [-1]}})");
  const fs::path bad_out = dir / "bad_out";
  const auto bad =
      run_cli("experiment " + (dir / "bad.json").string() + " --out " + bad_out.string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(count_occurrences(bad.output, "error:"), 5) << bad.output;
  for (const char* what : {"extra", "missing.off", "lenght", "serch", "max_steps"})
    EXPECT_NE(bad.output.find(what), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(bad_out));
  EXPECT_EQ(run_cli("experiment --summarize " + bad_out.string()).exit_code, 1);
  EXPECT_EQ(run_cli("experiment " + (dir / "suite.json").string() + " --out " +
                    (dir / "x").string() + " --jobs 0")
                .exit_code,
            2);
}

TEST(ExperimentCli, MapSuitesTakeEveryFlatteningInterior) {
  const fs::path dir = scratch_dir("experiment_cli_interior");
  write_text(dir / "map.json", R"({"name": "interiors", "command": "map",
      "models": [[{"generate": {"genus": 2, "vertices": 1500}},
                  {"generate": {"genus": 2, "vertices": 1800}}]],
      "grid": {"interior": ["harmonic", "symmetric-dirichlet", "auto"], "search": "none"}})");
  const fs::path out = dir / "interiors";
  const auto r = run_cli("experiment " + (dir / "map.json").string() + " --out " + out.string() +
                         " --jobs 2 --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = read_tsv(out / "summary.tsv");
  ASSERT_EQ(rows.size(), 3u);
  std::map<std::string, double> energy;  // per interior: the map's symmetric Dirichlet
  for (const auto& row : rows) {
    EXPECT_EQ(row.at("status"), "ok") << row.at("error");
    EXPECT_EQ(row.at("map_flipped_ab"), "0");
    EXPECT_EQ(row.at("map_unmapped_ab"), "0");
    energy[row.at("interior")] = std::stod(row.at("map_sd_ab"));
  }
  ASSERT_EQ(energy.size(), 3u);
  // The key reached the map: the refined interiors give another energy
  // (here higher: each flattening's own energy drops, but on two alike
  // surfaces the harmonic flattenings already agree and the composed map is
  // near-isometric, 4.007); auto keeps the harmonic ones on these tori
  // (nothing squeezed).
  EXPECT_NE(energy.at("symmetric-dirichlet"), energy.at("harmonic"));
  EXPECT_DOUBLE_EQ(energy.at("auto"), energy.at("harmonic"));
  write_text(dir / "bad.json", R"({"name": "bad", "command": "map",
      "models": [[{"generate": {"genus": 2, "vertices": 1500}},
                  {"generate": {"genus": 2, "vertices": 1800}}]],
      "grid": {"interior": "sd"}})");
  EXPECT_EQ(run_cli("experiment -q --dry-run " + (dir / "bad.json").string()).exit_code, 2);
}

TEST(ExperimentCli, MapSuitesTakeEveryMapMesh) {
  // A is over twice as coarse as B: `auto` maps its refined mesh, `input`
  // its 1500 vertices.
  const fs::path dir = scratch_dir("experiment_cli_map_mesh");
  write_text(dir / "map.json", R"({"name": "meshes", "command": "map",
      "models": [[{"generate": {"genus": 2, "vertices": 1500}},
                  {"generate": {"genus": 2, "vertices": 8000}}]],
      "grid": {"map_mesh": ["auto", "input"], "search": "none"}})");
  const fs::path out = dir / "meshes";
  const auto r = run_cli("experiment " + (dir / "map.json").string() + " --out " + out.string() +
                         " --jobs 2 --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = read_tsv(out / "summary.tsv");
  ASSERT_EQ(rows.size(), 2u);
  std::map<std::string, int> vertices_a;
  for (const auto& row : rows) {
    EXPECT_EQ(row.at("status"), "ok") << row.at("error");
    EXPECT_EQ(row.at("map_flipped_ab"), "0");
    EXPECT_EQ(row.at("map_flipped_ba"), "0");
    vertices_a[row.at("map_mesh")] = std::stoi(row.at("map_vertices_a"));
  }
  ASSERT_EQ(vertices_a.size(), 2u);
  const int input = mesh::load_mesh(generated_surface_file(dir, 2, 1500).string()).n_vertices();
  EXPECT_EQ(vertices_a.at("input"), input);
  EXPECT_GT(vertices_a.at("auto"), 3 * input / 2);
  write_text(dir / "bad.json", R"({"name": "bad", "command": "map",
      "models": [[{"generate": {"genus": 2, "vertices": 1500}},
                  {"generate": {"genus": 2, "vertices": 1800}}]],
      "grid": {"map_mesh": "refined"}})");
  EXPECT_EQ(run_cli("experiment -q --dry-run " + (dir / "bad.json").string()).exit_code, 2);
}

TEST(ExperimentCli, ConsistentAndMapSuitesRunTuplesOfModels) {
  const fs::path dir = scratch_dir("experiment_cli_tuples");
  write_text(dir / "map.json", R"({"name": "maps", "command": "map",
      "models": [[{"generate": {"genus": 2, "vertices": 1500}},
                  {"generate": {"genus": 2, "vertices": 1800, "bend": 30}}]],
      "grid": {"hexagon": ["arc-length", "optimized"], "search": "none"}})");
  const fs::path maps = dir / "maps";
  // --dry-run lists the jobs on stdout and writes nothing.
  const auto listed = run_shell(std::string(TAILOR_CLI) + " experiment -q --dry-run " +
                                (dir / "map.json").string() + " 2>/dev/null");
  ASSERT_EQ(listed.exit_code, 0) << listed.output;
  EXPECT_EQ(count_occurrences(listed.output, "\tmap\tgenus2_v1500.ply+genus2_v1800_bend30.ply\t"),
            2)
      << listed.output;
  EXPECT_FALSE(fs::exists(maps));
  const auto r = run_cli("experiment " + (dir / "map.json").string() + " --out " + maps.string() +
                         " --jobs 2 --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = read_tsv(maps / "summary.tsv");
  ASSERT_EQ(rows.size(), 2u);
  double eps[2] = {0, 0};
  for (const auto& row : rows) {
    EXPECT_EQ(row.at("command"), "map");
    EXPECT_EQ(row.at("model"), "genus2_v1500.ply+genus2_v1800_bend30.ply");
    EXPECT_EQ(row.at("status"), "ok") << row.at("error");
    EXPECT_EQ(row.at("map_flipped_ab"), "0");
    EXPECT_EQ(row.at("map_flipped_ba"), "0");
    EXPECT_EQ(row.at("map_unmapped_ab"), "0");
    eps[row.at("hexagon") == "optimized"] = std::stod(row.at("map_eps_mean"));
  }
  EXPECT_LT(eps[1], eps[0]);  // Ceres improves on the arc-length layout
  EXPECT_TRUE(fs::exists(maps / "models" / "genus2_v1800_bend30.ply"));

  write_text(dir / "consistent.json", R"({"name": "joint", "command": "consistent",
      "models": [[{"generate": {"genus": 2, "vertices": 1500}},
                  {"generate": {"genus": 2, "vertices": 1200, "taper": 0.2}},
                  {"generate": {"genus": 2, "vertices": 1800, "bend": 30}}]],
      "grid": {"search": ["greedy", "beam"], "beam_depth": 3, "loop_transfer": "auto"}})");
  const fs::path joint = dir / "joint";
  const auto c = run_cli("experiment " + (dir / "consistent.json").string() + " --out " +
                         joint.string() + " --no-plots");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  const auto crows = read_tsv(joint / "summary.tsv");
  ASSERT_EQ(crows.size(), 2u);
  for (const auto& row : crows) {
    EXPECT_EQ(row.at("command"), "consistent");
    EXPECT_EQ(row.at("status"), "ok") << row.at("error");
    EXPECT_LE(std::stod(row.at("final_cost")), std::stod(row.at("initial_cost")) + 1e-9);
  }
  // Re-run: nothing to do.
  const auto again = run_cli("experiment " + (dir / "consistent.json").string() + " --out " +
                             joint.string() + " --no-plots");
  EXPECT_NE(again.output.find("2 of 2 jobs already finished"), std::string::npos) << again.output;

  // A map suite needs pairs, and map keys belong to map suites.
  write_text(dir / "bad.json", R"({"command": "map", "models": [["a.off"]],
      "grid": {"loop_transfer": "never"}})");
  const auto bad =
      run_cli("experiment " + (dir / "bad.json").string() + " --out " + (dir / "bad").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("is not a tuple of 2 models (map suite)"), std::string::npos)
      << bad.output;
  write_text(dir / "bad2.json", R"({"models": [{"generate": {"genus": 2, "vertices": 1000}}],
      "grid": {"hexagon": "regular"}})");
  const auto bad2 =
      run_cli("experiment " + (dir / "bad2.json").string() + " --out " + (dir / "bad2").string());
  EXPECT_EQ(bad2.exit_code, 2);
  EXPECT_NE(bad2.output.find("unknown key 'hexagon' for a decompose suite"), std::string::npos)
      << bad2.output;
  EXPECT_FALSE(fs::exists(dir / "bad2"));
}

// Generated models take every shape key, as lists too: here fat tori and
// the default slender ones, and a major radius out of range is refused up
// front with one line.
TEST(ExperimentCli, GeneratedModelsTakeTheMajorRadius) {
  const fs::path dir = scratch_dir("experiment_major_radius");
  write_text(dir / "suite.json", R"({"name": "fat", "models":
      [{"generate": {"genus": 2, "vertices": 1500, "major_radius": [1.8, 3]}}],
      "grid": {"search": "none"}})");
  const fs::path out = dir / "out";
  const auto r = run_cli("experiment " + (dir / "suite.json").string() + " --out " + out.string() +
                         " --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = read_tsv(out / "summary.tsv");
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& row : rows) EXPECT_EQ(row.at("status"), "ok") << row.at("error");
  EXPECT_TRUE(fs::exists(out / "models" / "genus2_v1500_R1.8.ply"));
  EXPECT_TRUE(fs::exists(out / "models" / "genus2_v1500.ply"));
  write_text(dir / "bad.json", R"({"models":
      [{"generate": {"genus": 2, "vertices": 1500, "major_radius": 1.2}}]})");
  const auto bad =
      run_cli("experiment " + (dir / "bad.json").string() + " --out " + (dir / "bad").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("major radius must be between"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

}  // namespace
}  // namespace tailor::testing
