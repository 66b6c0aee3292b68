// End-to-end `tailor consistent`: defaults first (two surfaces, automatic
// correspondence, greedy search, the shared log on), every strategy with the
// default log, a repeat run from the written correspondence.json, three
// surfaces, the shared models the issue names, and bad inputs (one clear
// line, non-zero exit, no output folder).
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "criteria/builtin.h"
#include "framework/io/write_mesh.h"
#include "framework/mesh/mesh_check.h"
#include "pd/pd_test_support.h"
#include "search/search.h"
#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

// Checks a consistent output folder: a folder per surface that validates,
// the shared log valid (every surface, same PD-graph), the summary files.
void expect_valid_output(const fs::path& out, int n_surfaces) {
  const auto v = run_cli("validate -q " + (out / "trajectory.h5").string());
  EXPECT_EQ(v.exit_code, 0) << v.output;
  const auto folder = run_cli("validate " + out.string());
  EXPECT_EQ(folder.exit_code, 0) << folder.output;
  EXPECT_NE(folder.output.find("consistent decompositions"), std::string::npos) << folder.output;
  ASSERT_TRUE(fs::exists(out / "consistent.json"));
  ASSERT_TRUE(fs::exists(out / "correspondence.json"));
  const nlohmann::json summary = read_json(out / "consistent.json");
  ASSERT_EQ(static_cast<int>(summary["surfaces"].size()), n_surfaces);
  nlohmann::json first_pants;
  for (const auto& s : summary["surfaces"]) {
    const fs::path dec = out / s["decomposition"].get<std::string>();
    for (const char* f : {"mesh.off", "patches.ply", "cycles.obj"})
      EXPECT_TRUE(fs::exists(dec.parent_path() / f)) << f;
    const auto r = run_cli("validate -q " + dec.string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json j = read_json(dec);
    if (first_pants.is_null())
      first_pants = j["pants"];
    else
      EXPECT_EQ(j["pants"], first_pants) << "same PD-graph on every surface";
  }
  EXPECT_LE(summary["search"]["final_cost"].get<double>(),
            summary["search"]["initial_cost"].get<double>() * (1 + 1e-12));
}

TEST(ConsistentCli, DefaultsOnTwoSurfacesAndARepeatFromTheCorrespondence) {
  const fs::path dir = scratch_dir("consistent_defaults");
  const fs::path a = generated_surface_file(dir, 3, 2500), b = generated_surface_file(dir, 3, 4000);
  const fs::path out = dir / "out";
  const auto r = run_cli("consistent " + a.string() + " " + b.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("consistent initial decomposition"), std::string::npos) << r.output;
  expect_valid_output(out, 2);
  const nlohmann::json corr = read_json(out / "correspondence.json");
  EXPECT_EQ(corr["schema"], "tailor-correspondence");
  EXPECT_EQ(corr["surfaces"].size(), 2u);
  EXPECT_EQ(corr["surfaces"][0]["initial_boundaries"].size(), 6u) << "2g + b initial boundaries";

  // The plot script reads the joint log (shared steps, the surfaces' inputs).
  if (std::system("/usr/bin/python3 -c 'import h5py, matplotlib' > /dev/null 2>&1") == 0) {
    const auto p =
        run_shell(std::string("MPLCONFIGDIR=") + (dir / "mpl").string() + " /usr/bin/python3 " +
                  TAILOR_SOURCE_DIR + "/results/plot_trajectory.py " +
                  (out / "trajectory.h5").string() + " --out " + (dir / "plot").string());
    EXPECT_EQ(p.exit_code, 0) << p.output;
    EXPECT_NE(p.output.find(a.filename().string() + " + " + b.filename().string()),
              std::string::npos)
        << p.output;
    EXPECT_TRUE(fs::exists(dir / "plot_cost.png"));
  }

  // The same run from the written correspondence gives the same decompositions.
  const fs::path again = dir / "again";
  const auto r2 =
      run_cli("consistent -q " + a.string() + " " + b.string() + " --out " + again.string() +
              " --correspondence " + (out / "correspondence.json").string());
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  const nlohmann::json s1 = read_json(out / "consistent.json"),
                       s2 = read_json(again / "consistent.json");
  for (int k = 0; k < 2; ++k) {
    const auto d1 = read_json(out / s1["surfaces"][k]["decomposition"].get<std::string>());
    const auto d2 = read_json(again / s2["surfaces"][k]["decomposition"].get<std::string>());
    EXPECT_EQ(d1["cycles"], d2["cycles"]) << "surface " << k;
  }
}

TEST(ConsistentCli, LandmarksOnlyCorrespondence) {
  const fs::path dir = scratch_dir("consistent_landmarks");
  const fs::path a = generated_surface_file(dir, 2, 2000), b = generated_surface_file(dir, 2, 3000);
  const mesh::TriangleMesh ma = mesh::load_mesh(a.string());
  std::string pts;
  for (mesh::Index v : {3, 700, 1400, 1900}) {
    const Eigen::Vector3d& p = ma.position(v);
    pts += fmt::format("{}{{\"xyz\": [{}, {}, {}]}}", pts.empty() ? "" : ", ", p.x(), p.y(), p.z());
  }
  write_text(dir / "landmarks.json", "{\"landmarks\": [[" + pts + "], [" + pts + "]]}");
  const fs::path out = dir / "out";
  const auto r = run_cli("consistent -q " + a.string() + " " + b.string() + " --out " +
                         out.string() + " --correspondence " + (dir / "landmarks.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_valid_output(out, 2);
  const nlohmann::json corr = read_json(out / "correspondence.json");
  EXPECT_EQ(corr["surfaces"][1]["alignment"], "landmarks");
  EXPECT_EQ(corr["landmarks"].size(), 2u);
  write_text(dir / "bad.json", R"({"landmarks": [[1, 2], [1, 2]]})");
  const auto bad =
      run_cli("consistent " + a.string() + " " + b.string() + " --out " + (dir / "bad").string() +
              " --correspondence " + (dir / "bad.json").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("at least 3"), std::string::npos) << bad.output;
}

TEST(ConsistentCli, ValidateRejectsAFolderWhoseSurfacesDisagree) {
  const fs::path dir = scratch_dir("consistent_disagree");
  const fs::path a = generated_surface_file(dir, 2, 1500), b = generated_surface_file(dir, 2, 2000),
                 c = generated_surface_file(dir, 3, 1500);
  const fs::path out = dir / "out";
  ASSERT_EQ(run_cli("consistent -q " + a.string() + " " + b.string() + " --out " + out.string() +
                    " --search none")
                .exit_code,
            0);
  ASSERT_EQ(run_cli("decompose -q " + c.string() + " --out " + (dir / "other").string()).exit_code,
            0);
  nlohmann::json s = read_json(out / "consistent.json");
  s["surfaces"][1]["decomposition"] = "../other/decomposition.json";
  write_text(out / "consistent.json", s.dump());
  const auto r = run_cli("validate " + out.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("not consistent"), std::string::npos) << r.output;
}

TEST(ConsistentCli, EveryStrategyWithTheDefaultLog) {
  const fs::path dir = scratch_dir("consistent_strategies");
  const fs::path a = generated_surface_file(dir, 2, 1500), b = generated_surface_file(dir, 2, 2200);
  for (const std::string& s : cli_strategies()) {
    SCOPED_TRACE(s);
    const fs::path out = dir / ("out_" + s);
    const auto r =
        run_cli("consistent -q " + a.string() + " " + b.string() + " --out " + out.string() +
                " --search " + s + " --max-steps 3 --max-states 6 --beam-depth 2");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    expect_valid_output(out, 2);
  }
  for (const char* t : {"auto", "always", "never"}) {
    const fs::path out = dir / (std::string("out_transfer_") + t);
    const auto r = run_cli("consistent -q " + a.string() + " " + b.string() + " --out " +
                           out.string() + " --max-steps 2 --loop-transfer " + t);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    expect_valid_output(out, 2);
  }
}

TEST(ConsistentCli, ArcGuideAndResolutionChoices) {
  const fs::path dir = scratch_dir("consistent_guides");
  // The first surface is over twice as coarse (mean edge) as the second.
  const fs::path a = generated_surface_file(dir, 2, 1000), b = generated_surface_file(dir, 2, 5000);
  struct Choice {
    std::string args;
    bool refined, guided;
  };
  const std::vector<Choice> choices = {{"", true, true},
                                       {"--arc-guide auto --match-resolution on", true, true},
                                       {"--arc-guide always", true, true},
                                       {"--arc-guide never", true, false},
                                       {"--match-resolution off", false, true}};
  for (std::size_t i = 0; i < choices.size(); ++i) {
    SCOPED_TRACE(choices[i].args);
    const fs::path out = dir / ("out" + std::to_string(i));
    const auto r = run_cli("consistent " + a.string() + " " + b.string() + " --out " +
                           out.string() + " --max-steps 2 " + choices[i].args);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    expect_valid_output(out, 2);
    const nlohmann::json c = read_json(out / "correspondence.json");
    EXPECT_EQ(c["surfaces"][0]["resolution_splits"].get<int>() > 0, choices[i].refined);
    EXPECT_EQ(c["surfaces"][1]["resolution_splits"].get<int>(), 0);
    EXPECT_EQ(c["surfaces"][1]["arc_guided"].get<bool>(), choices[i].guided);
    EXPECT_EQ(r.output.find("refined first") != std::string::npos, choices[i].refined) << r.output;
    // The refinement counts as the decomposition's own: its input is the file's mesh.
    const nlohmann::json summary = read_json(out / "consistent.json");
    const nlohmann::json d =
        read_json(out / summary["surfaces"][0]["decomposition"].get<std::string>());
    std::ifstream off(a);
    std::string magic;
    long long vertices = 0;
    off >> magic >> vertices;
    EXPECT_EQ(d["input_vertices"].get<long long>(), vertices);
  }
}

TEST(ConsistentCli, EveryCriterionPairingAndKernel) {
  const fs::path dir = scratch_dir("consistent_choices");
  const fs::path a = generated_surface_file(dir, 2, 1500), b = generated_surface_file(dir, 2, 2200);
  std::vector<std::string> options;
  for (const std::string& c : cli_criteria()) options.push_back("--criterion " + c);
  for (const char* p : {"nearest", "order", "cheapest"})
    options.push_back(std::string("--pairing ") + p);
  for (const char* k : {"fast", "reference"}) options.push_back(std::string("--kernel ") + k);
  for (std::size_t i = 0; i < options.size(); ++i) {
    SCOPED_TRACE(options[i]);
    const fs::path out = dir / ("out" + std::to_string(i));
    const auto r = run_cli("consistent -q " + a.string() + " " + b.string() + " --out " +
                           out.string() + " --max-steps 2 " + options[i]);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    expect_valid_output(out, 2);
  }
}

TEST(ConsistentCli, ThreeSurfacesWithWeights) {
  const fs::path dir = scratch_dir("consistent_three");
  const fs::path a = generated_surface_file(dir, 2, 1500), b = generated_surface_file(dir, 2, 2500),
                 c = generated_surface_file(dir, 2, 3500);
  const fs::path out = dir / "out";
  const auto r = run_cli("consistent -q " + a.string() + " " + b.string() + " " + c.string() +
                         " --out " + out.string() + " --weights 1,2,0.5 --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_valid_output(out, 3);
  const nlohmann::json s = read_json(out / "consistent.json");
  double weighted = 0;
  for (const auto& e : s["surfaces"])
    weighted += e["weight"].get<double>() * e["final_cost"].get<double>();
  // The total is the weighted costs plus the cycle matching term (default weight 1).
  const nlohmann::json& m = s["search"]["cycle_matching"];
  EXPECT_EQ(m["weight"].get<double>(), 1.0);
  EXPECT_NEAR(weighted + m["final_term"].get<double>(), s["search"]["final_cost"].get<double>(),
              1e-6 * weighted);
}

TEST(ConsistentCli, CycleMatchingWeightIsAnOption) {
  const fs::path dir = scratch_dir("consistent_cycle_matching");
  const fs::path a = generated_surface_file(dir, 2, 1500), b = generated_surface_file(dir, 2, 2500);
  for (const char* w : {"0", "2.5"}) {
    SCOPED_TRACE(w);
    const fs::path out = dir / (std::string("out") + w);
    const auto r = run_cli(fmt::format("consistent -q {} {} --cycle-matching {} --out {}",
                                       a.string(), b.string(), w, out.string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    expect_valid_output(out, 2);
    const nlohmann::json s = read_json(out / "consistent.json");
    const nlohmann::json& m = s["search"]["cycle_matching"];
    EXPECT_EQ(m["weight"].get<double>(), std::stod(w));
    double summed = 0;
    for (const auto& e : s["surfaces"]) summed += e["final_cost"].get<double>();
    EXPECT_NEAR(summed + std::stod(w) * m["final_term"].get<double>(),
                s["search"]["final_cost"].get<double>(), 1e-6 * summed);
  }
  const auto bad = run_cli(fmt::format("consistent {} {} --cycle-matching -1 --out {}", a.string(),
                                       b.string(), (dir / "bad").string()));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

TEST(ConsistentCli, BadInputsGetOneLineAndNoOutput) {
  const fs::path dir = scratch_dir("consistent_bad");
  const fs::path g2 = generated_surface_file(dir, 2, 1500),
                 g3 = generated_surface_file(dir, 3, 1500),
                 g1 = generated_surface_file(dir, 1, 1500);
  write_text(dir / "one.loops", "0 1 2\n");
  write_text(dir / "two.loops", "0 1 2\n3 4 5\n");
  struct Case {
    std::string args, fragment;
    int exit_code;
  };
  const std::vector<Case> cases = {
      {g2.string() + " " + g3.string(), "surgery", 2},
      {g1.string() + " " + g1.string(), "torus", 2},
      {g2.string() + " " + g2.string() + " --weights 1,2,3", "weights", 2},
      {g2.string() + " " + g2.string() + " --loops " + (dir / "one.loops").string(), "--loops", 2},
      {g2.string() + " " + g2.string() + " --loops " + (dir / "one.loops").string() + " " +
           (dir / "two.loops").string(),
       "must list corresponding loops", 2},
      {g2.string() + " " + g2.string() + " --loop-transfer sometimes", "loop transfer", 2},
      {g2.string() + " " + g2.string() + " --arc-guide sometimes", "arc guide", 2},
      {g2.string() + " " + g2.string() + " --match-resolution maybe", "--match-resolution", 2},
      {g2.string() + " " + g2.string() + " --correspondence " + (dir / "none.json").string(),
       "cannot open", 1},
      {g2.string() + " " + (dir / "missing.off").string(), "missing.off", 1},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const fs::path out = dir / "out";
    const auto r = run_cli("consistent " + c.args + " --out " + out.string());
    EXPECT_EQ(r.exit_code, c.exit_code) << r.output;
    EXPECT_NE(r.output.find(c.fragment), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << "no output folder for rejected input";
  }
  const auto one = run_cli("consistent " + g2.string() + " --out " + (dir / "out").string());
  EXPECT_NE(one.exit_code, 0);
}

TEST(ConsistentCli, SharedModelPairsValidate) {
  const auto models = shared_models_dir();
  if (!models) GTEST_SKIP() << "../shared/models not found";
  const fs::path dir = scratch_dir("consistent_models");
  const std::vector<std::vector<std::string>> sets = {
      {"fertility", "fertility_10k"}, {"eight", "eight_5k"},
      {"anchor", "anchor_dense"},     {"3holes", "genus3"},
      {"genus3", "3torus"},           {"double_torus", "double_torus_coarse"}};
  for (const auto& set : sets) {
    SCOPED_TRACE(set[0] + " / " + set[1]);
    const fs::path out = dir / (set[0] + "_" + set[1]);
    std::string args;
    for (const auto& m : set) args += (*models / (m + ".off")).string() + " ";
    const auto r = run_cli("consistent -q " + args + "--out " + out.string() + " --time-limit 20");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    expect_valid_output(out, static_cast<int>(set.size()));
  }
  // A triple: two real models and a generated surface of the same genus.
  const fs::path g4 = generated_surface_file(dir, 4, 4000);
  const fs::path out = dir / "triple";
  const auto r = run_cli("consistent -q " + (*models / "fertility.off").string() + " " +
                         (*models / "fertility_10k.off").string() + " " + g4.string() + " --out " +
                         out.string() + " --time-limit 20");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_valid_output(out, 3);
}

TEST(SurgeryCli, DecomposeAGenusZeroSurfaceWithSurgery) {
  const fs::path dir = scratch_dir("surgery_decompose");
  const mesh::TriangleMesh s = sphere(4);
  io::write_off((dir / "sphere.off").string(), s.positions(), s.triangles());
  const fs::path mesh = dir / "sphere.off";
  // Without surgery a sphere has no decomposition; the message says what would help.
  const auto none = run_cli("decompose " + mesh.string() + " --out " + (dir / "none").string());
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.output.find("surgery"), std::string::npos) << none.output;
  write_text(dir / "plan.json",
             R"({"points": [{"vertex": 0}, {"vertex": 1}, {"xyz": [0, 0, 1]}, {"vertex": 3}],
                 "pairs": [[0, 2]]})");
  for (const std::string& strategy : cli_strategies()) {
    SCOPED_TRACE(strategy);
    const fs::path out = dir / ("out_" + strategy);
    const auto r = run_cli("decompose -q " + mesh.string() + " --out " + out.string() +
                           " --surgery " + (dir / "plan.json").string() + " --search " + strategy +
                           " --max-steps 3 --max-states 5 --beam-depth 2");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto v = run_cli("validate " + (out / "decomposition.json").string());
    EXPECT_EQ(v.exit_code, 0) << v.output;
    EXPECT_NE(v.output.find("4 boundaries"), std::string::npos) << v.output;
    EXPECT_EQ(run_cli("validate -q " + (out / "trajectory.h5").string()).exit_code, 0);
    const nlohmann::json j = read_json(out / "decomposition.json");
    EXPECT_EQ(j["surgery"]["pair_cycles"].size(), 1u);
  }
  // Automatic points: 4 holes at the sphere's extremities (no pairs).
  const fs::path automatic = dir / "out_auto";
  const auto ra = run_cli("decompose -q " + mesh.string() + " --out " + automatic.string() +
                          " --surgery auto:4");
  ASSERT_EQ(ra.exit_code, 0) << ra.output;
  const auto va = run_cli("validate " + (automatic / "decomposition.json").string());
  EXPECT_EQ(va.exit_code, 0) << va.output;
  EXPECT_NE(va.output.find("4 boundaries"), std::string::npos) << va.output;
  EXPECT_EQ(read_json(automatic / "decomposition.json")["surgery"]["plan"]["points"].size(), 4u);
  for (const char* spec : {"auto:0", "auto:x"}) {
    const auto rb = run_cli("decompose -q " + mesh.string() + " --out " +
                            (dir / "out_auto_bad").string() + " --surgery " + spec);
    EXPECT_EQ(rb.exit_code, 2) << rb.output;
    EXPECT_NE(rb.output.find("auto:N"), std::string::npos) << rb.output;
    EXPECT_FALSE(fs::exists(dir / "out_auto_bad" / "decomposition.json"));
  }
  // A tampered record is caught: the pair's pants must hold both holes.
  nlohmann::json j = read_json(dir / "out_greedy" / "decomposition.json");
  j["surgery"]["pairs"][0] = {0, 1};  // holes 0 and 1 lie in different pants
  write_text(dir / "out_greedy" / "decomposition.json", j.dump());
  const auto bad = run_cli("validate " + (dir / "out_greedy" / "decomposition.json").string());
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("surgery"), std::string::npos) << bad.output;
  // Bad plans: one line each, no output.
  for (const char* plan : {R"({"points": [{"vertex": 999999}, 1, 2]})", R"({"points": [0, 0, 1]})",
                           R"({"points": [0, 1, 2], "pairs": [[0, 5]]})",
                           R"({"points": [{"xyz": [40, 40, 40]}, 1, 2]})", R"([1, 2)"}) {
    SCOPED_TRACE(plan);
    write_text(dir / "bad.json", plan);
    const auto r = run_cli("decompose " + mesh.string() + " --out " + (dir / "bad").string() +
                           " --surgery " + (dir / "bad.json").string());
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.output.find("error:"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "bad"));
  }
}

TEST(SurgeryCli, ConsistentGenusOneSurfacesWithSurgery) {
  const fs::path dir = scratch_dir("surgery_consistent");
  const fs::path a = generated_surface_file(dir, 1, 2000), b = generated_surface_file(dir, 1, 3500);
  write_equator_surgery_plan(a, dir / "plan.json");  // two points on the outer equator, a pair
  const fs::path out = dir / "out";
  const auto r = run_cli("consistent -q " + a.string() + " " + b.string() + " --out " +
                         out.string() + " --surgery " + (dir / "plan.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_valid_output(out, 2);
  const nlohmann::json corr = read_json(out / "correspondence.json");
  EXPECT_EQ(corr["surfaces"][1]["pair_cycles"].size(), 1u);
  // Different boundary counts without surgery: the message says what is needed.
  const auto mismatch =
      run_cli("consistent " + a.string() + " " + b.string() + " --out " +
              (dir / "mismatch").string() + " --surgery " + (dir / "missing.json").string());
  EXPECT_EQ(mismatch.exit_code, 1);
}

TEST(SurgeryCli, ConsistentSurfacesOfDifferentGenus) {
  // Genus 3 against genus 2 with a surgery pair: surface 0 tears a handle,
  // its folder holds a decomposition of the genus-3 surface whose torn cycle
  // stands for the pair's two holes; validate checks them as torn.
  const fs::path dir = scratch_dir("surgery_genus");
  const fs::path g3 = generated_surface_file(dir, 3, 2000),
                 g2 = generated_surface_file(dir, 2, 1800);
  write_text(dir / "plan.json",
             R"({"surfaces": [{"points": []}, {"points": [5, 900], "pairs": [[0, 1]]}]})");
  const fs::path out = dir / "out";
  const auto r = run_cli("consistent " + g3.string() + " " + g2.string() + " --out " +
                         out.string() + " --surgery " + (dir / "plan.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 handle torn"), std::string::npos) << r.output;
  const auto v = run_cli("validate " + out.string());
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_EQ(run_cli("validate -q " + (out / "trajectory.h5").string()).exit_code, 0);
  const nlohmann::json summary = read_json(out / "consistent.json");
  const fs::path dec0 = out / summary["surfaces"][0]["decomposition"].get<std::string>();
  const fs::path dec1 = out / summary["surfaces"][1]["decomposition"].get<std::string>();
  nlohmann::json j0 = read_json(dec0);
  const nlohmann::json j1 = read_json(dec1);
  EXPECT_EQ(j0["genus"], 3);
  EXPECT_EQ(j0["cycles"].size(), j1["cycles"].size() + 1);
  ASSERT_EQ(j0["torn_handles"].size(), 1u);
  EXPECT_EQ(j0["torn_handles"][0]["cycle"], j1["cycles"].size());
  EXPECT_EQ(summary["surfaces"][0]["torn_handles"], 1);
  const nlohmann::json corr = read_json(out / "correspondence.json");
  EXPECT_EQ(corr["surfaces"][0]["torn_loops"].size(), 1u);
  // Its page shows the surfaces as searched (the torn one torn), with no error.
  const auto view = run_cli("view -q " + out.string());
  EXPECT_EQ(view.exit_code, 0) << view.output;
  EXPECT_TRUE(fs::exists(out / "view.html"));
  // A tampered record (the torn cycle named wrong) is caught.
  j0["torn_handles"][0]["cycle"] = 0;
  write_text(dec0, j0.dump());
  const auto bad = run_cli("validate " + out.string());
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("torn"), std::string::npos) << bad.output;
  // A map of such surfaces is refused before it writes anything.
  const auto map = run_cli("map " + g3.string() + " " + g2.string() + " --out " +
                           (dir / "map").string() + " --surgery " + (dir / "plan.json").string());
  EXPECT_EQ(map.exit_code, 2) << map.output;
  EXPECT_NE(map.output.find("different genus"), std::string::npos) << map.output;
  EXPECT_FALSE(fs::exists(dir / "map"));
}

}  // namespace
}  // namespace tailor::testing
