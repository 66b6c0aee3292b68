// End-to-end tests of `tailor decompose` and `tailor validate`: outputs are
// complete and consistent, validation is independent of the JSON's claims,
// and unusable input leaves no output folder behind.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

TEST(DecomposeCli, WritesAllOutputsAndValidates) {
  const fs::path dir = scratch_dir("run");
  const fs::path mesh = dir / "g3.off";
  ASSERT_EQ(run_cli("generate --genus 3 --vertices 3000 --out " + mesh.string()).exit_code, 0);
  const auto r = run_cli("decompose " + mesh.string() + " --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"decomposition.json", "mesh.off", "patches.ply", "cycles.obj"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  const nlohmann::json j = read_json(dir / "out" / "decomposition.json");
  for (const char* key : {"mesh", "genus", "boundaries", "cycles", "cycle_costs", "total_cost",
                          "criterion", "pants", "refined_vertices", "timings"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["genus"], 3);
  EXPECT_EQ(j["cycles"].size(), 6u);
  EXPECT_EQ(j["pants"].size(), 4u);
  EXPECT_EQ(j["criterion"], "length");
  for (const auto& p : j["pants"]) EXPECT_EQ(p["slots"].size(), 3u);
  const auto v = run_cli("validate " + (dir / "out" / "decomposition.json").string());
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_NE(v.output.find("valid"), std::string::npos);
  // The folder itself validates too; a folder that is not Tailor output gets one line.
  EXPECT_EQ(run_cli("validate " + (dir / "out").string()).exit_code, 0);
  const auto not_output = run_cli("validate " + dir.string());
  EXPECT_EQ(not_output.exit_code, 1);
  EXPECT_NE(not_output.output.find("not a Tailor output folder"), std::string::npos);
  // No temporary folders are left next to the output.
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
}

TEST(DecomposeCli, ValidateRecomputesInsteadOfTrusting) {
  const fs::path dir = scratch_dir("tamper");
  const fs::path mesh = dir / "g2.off";
  ASSERT_EQ(run_cli("generate --genus 2 --vertices 2000 --out " + mesh.string()).exit_code, 0);
  ASSERT_EQ(run_cli("decompose -q " + mesh.string() + " --out " + (dir / "out").string()).exit_code,
            0);
  const fs::path json_path = dir / "out" / "decomposition.json";
  const nlohmann::json good = read_json(json_path);
  auto validate_with = [&](const nlohmann::json& j) {
    write_text(json_path, j.dump());
    return run_cli("validate " + json_path.string());
  };
  nlohmann::json j = good;
  j["cycles"].erase(j["cycles"].begin());
  auto r = validate_with(j);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("cycles"), std::string::npos) << r.output;

  j = good;  // two cycles sharing a vertex
  j["cycles"][1][0] = j["cycles"][0][0];
  r = validate_with(j);
  EXPECT_EQ(r.exit_code, 1) << r.output;

  j = good;  // a cycle that jumps across the mesh
  std::swap(j["cycles"][0][0], j["cycles"][0][j["cycles"][0].size() / 2]);
  r = validate_with(j);
  EXPECT_EQ(r.exit_code, 1) << r.output;

  j = good;  // wrong pants claims
  std::swap(j["pants"][0]["slots"][0], j["pants"][1]["slots"][0]);
  r = validate_with(j);
  EXPECT_EQ(r.exit_code, 1) << r.output;

  r = validate_with(good);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  write_text(json_path, "{ not json");
  EXPECT_EQ(run_cli("validate " + json_path.string()).exit_code, 1);
}

TEST(DecomposeCli, SurfacesWithoutDecompositionLeaveNoOutput) {
  const fs::path dir = scratch_dir("torus");
  const fs::path mesh = dir / "torus.off";
  ASSERT_EQ(run_cli("generate --genus 1 --vertices 2000 --out " + mesh.string()).exit_code, 0);
  const auto r = run_cli("decompose " + mesh.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("torus"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(genus 1, 0 boundaries)"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  // Unreadable input: exit 1, no output.
  const auto missing =
      run_cli("decompose " + (dir / "missing.off").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(DecomposeCli, RefusesToOverwriteForeignFolders) {
  const fs::path dir = scratch_dir("foreign");
  const fs::path mesh = dir / "g2.off";
  ASSERT_EQ(run_cli("generate --genus 2 --vertices 2000 --out " + mesh.string()).exit_code, 0);
  write_text(dir / "precious" / "notes.txt", "keep me");
  const auto r = run_cli("decompose -q " + mesh.string() + " --out " + (dir / "precious").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(fs::exists(dir / "precious" / "notes.txt"));
}

}  // namespace
}  // namespace tailor::testing
