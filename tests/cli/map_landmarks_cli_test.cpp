// `tailor map --landmarks FILE`: corresponding landmarks are punched as
// surgery holes, so the map sends every landmark exactly onto its partner
// (metrics.json `centres` / `centre_error`), both ways, with the smoothing
// and the untangling never moving them; a landmarks file that holds loops,
// nothing, or lists for another number of surfaces is one line, exit 2.
#include <algorithm>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "framework/mesh/mesh_check.h"
#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

// The vertices of a first run's `--surgery auto:3` points, per surface
// ({"landmarks": ...}'s lists); empty when that run fails.
nlohmann::json automatic_points(const fs::path& dir, const fs::path& a, const fs::path& b) {
  const fs::path first = dir / "first";
  const CommandResult r0 = run_cli(fmt::format("consistent {} {} --surgery auto:3 --out {} -q",
                                               a.string(), b.string(), first.string()));
  EXPECT_EQ(r0.exit_code, 0) << r0.output;
  nlohmann::json lists = nlohmann::json::array();
  if (r0.exit_code != 0) return lists;
  for (const fs::path& d : {first / ("0-" + a.stem().string()), first / ("1-" + b.stem().string())})
    lists.push_back(read_json(d / "decomposition.json")["surgery"]["vertices"]);
  return lists;
}

TEST(MapLandmarks, EveryLandmarkMapsExactlyOntoItsPartnerBothWays) {
  const fs::path dir = scratch_dir("map_landmarks");
  // Two resolutions of one genus-2 chain: the same positions name
  // corresponding points (snapped to each mesh's nearest vertex).
  const fs::path a = generated_surface_file(dir, 2, 2500);
  const fs::path b = generated_surface_file(dir, 2, 3500);
  const mesh::TriangleMesh ma = mesh::load_mesh(a.string());
  nlohmann::json pa = nlohmann::json::array(), pb = nlohmann::json::array();
  for (mesh::Index v : {mesh::Index{10}, mesh::Index{700}, mesh::Index{1400}, mesh::Index{2100}}) {
    const Eigen::Vector3d x = ma.position(v);
    pa.push_back(v);                                 // a vertex id of A ...
    pb.push_back({{"xyz", {x.x(), x.y(), x.z()}}});  // ... and a position on B
  }
  const fs::path landmarks = dir / "landmarks.json";
  write_text(landmarks, nlohmann::json{{"landmarks", {pa, pb}}}.dump());
  const fs::path out = dir / "out";
  const CommandResult r = run_cli(fmt::format("map {} {} --landmarks {} --out {} -q", a.string(),
                                              b.string(), landmarks.string(), out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json m = read_json(out / "metrics.json");
  for (const char* d : {"a_to_b", "b_to_a"}) {
    SCOPED_TRACE(d);
    EXPECT_EQ(m[d]["centres"].get<int>(), 4);
    EXPECT_EQ(m[d]["centre_error"].get<double>(), 0.0);
    EXPECT_EQ(m[d]["metrics"]["flipped_triangles"].get<int>(), 0);
    EXPECT_EQ(m[d]["metrics"]["unmapped_vertices"].get<int>(), 0);
  }
  // Four holes on a genus-2 surface: 2 g + b - 2 = 6 pants.
  EXPECT_EQ(m["half_patches"].size(), 12u);
  const CommandResult v = run_cli("validate " + out.string());
  EXPECT_EQ(v.exit_code, 0) << v.output;
}

TEST(MapLandmarks, AutomaticSurgeryPointsBesideALandmarkAreLeftOut) {
  // The automatic points of a first run, given as landmarks with the same
  // automatic points: each landmark sits on one, which is left out on both
  // surfaces (two holes there would touch), so there are three holes, not six.
  const fs::path dir = scratch_dir("map_landmarks_auto");
  const fs::path a = generated_surface_file(dir, 1, 1500);
  const fs::path b = generated_surface_file(dir, 1, 2000);
  const nlohmann::json lists = automatic_points(dir, a, b);
  ASSERT_EQ(lists.size(), 2u);
  ASSERT_EQ(lists[0].size(), 3u);
  const fs::path landmarks = dir / "landmarks.json";
  write_text(landmarks, nlohmann::json{{"landmarks", lists}}.dump());
  const fs::path out = dir / "out";
  const CommandResult r =
      run_cli(fmt::format("consistent {} {} --surgery auto:3 --landmarks {} --out {}", a.string(),
                          b.string(), landmarks.string(), out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 automatic points left out beside landmarks"), std::string::npos)
      << r.output;
  const nlohmann::json d = read_json(out / ("0-" + a.stem().string()) / "decomposition.json");
  EXPECT_EQ(d["surgery"]["vertices"], lists[0]);
}

TEST(MapLandmarks, ACorrespondenceFileOfLandmarksOnlyIsHonouredExactly) {
  // `map --correspondence FILE` with landmarks only: the same as --landmarks
  // (a map honours the user's landmarks, not only in its alignment).
  const fs::path dir = scratch_dir("map_landmarks_correspondence");
  const fs::path a = generated_surface_file(dir, 2, 2500);
  const fs::path b = generated_surface_file(dir, 2, 3500);
  const mesh::TriangleMesh ma = mesh::load_mesh(a.string());
  nlohmann::json pa = nlohmann::json::array(), pb = nlohmann::json::array();
  for (mesh::Index v : {mesh::Index{10}, mesh::Index{900}, mesh::Index{1800}}) {
    const Eigen::Vector3d x = ma.position(v);
    pa.push_back(v);
    pb.push_back({{"xyz", {x.x(), x.y(), x.z()}}});
  }
  const fs::path landmarks = dir / "landmarks.json";
  write_text(landmarks, nlohmann::json{{"landmarks", {pa, pb}}}.dump());
  const fs::path out = dir / "out";
  const CommandResult r = run_cli(fmt::format("map {} {} --correspondence {} --out {}", a.string(),
                                              b.string(), landmarks.string(), out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("landmarks only: they are punched as surgery holes"), std::string::npos)
      << r.output;
  const nlohmann::json m = read_json(out / "metrics.json");
  for (const char* d : {"a_to_b", "b_to_a"}) {
    SCOPED_TRACE(d);
    EXPECT_EQ(m[d]["centres"].get<int>(), 3);
    EXPECT_EQ(m[d]["centre_error"].get<double>(), 0.0);
  }
  // `consistent` keeps them for the alignment only: no holes.
  const fs::path cons = dir / "consistent";
  const CommandResult c =
      run_cli(fmt::format("consistent {} {} --correspondence {} --out {} -q", a.string(),
                          b.string(), landmarks.string(), cons.string()));
  ASSERT_EQ(c.exit_code, 0) << c.output;
  const nlohmann::json d = read_json(cons / ("0-" + a.stem().string()) / "decomposition.json");
  EXPECT_FALSE(d.contains("surgery") && !d["surgery"].is_null()) << d["surgery"].dump();
}

TEST(MapLandmarks, AutomaticSurgeryCountsTheLandmarksAmongItsHoles) {
  // auto:5 with 3 landmarks (on three of the automatic points): 3 landmark
  // holes and 2 automatic ones, 5 in all.
  const fs::path dir = scratch_dir("map_landmarks_count");
  const fs::path a = generated_surface_file(dir, 1, 1500);
  const fs::path b = generated_surface_file(dir, 1, 2000);
  const nlohmann::json lists = automatic_points(dir, a, b);
  ASSERT_EQ(lists.size(), 2u);
  const fs::path landmarks = dir / "landmarks.json";
  write_text(landmarks, nlohmann::json{{"landmarks", lists}}.dump());
  const fs::path out = dir / "out";
  const CommandResult r =
      run_cli(fmt::format("consistent {} {} --surgery auto:5 --landmarks {} --out {}", a.string(),
                          b.string(), landmarks.string(), out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2 points at the surfaces' extremities, 3 at landmarks"),
            std::string::npos)
      << r.output;
  const nlohmann::json d = read_json(out / ("0-" + a.stem().string()) / "decomposition.json");
  EXPECT_EQ(d["surgery"]["vertices"].size(), 5u);
}

TEST(MapLandmarks, ALandmarksFileWithoutLandmarksOrForOtherSurfacesIsOneLine) {
  const fs::path dir = scratch_dir("map_landmarks_bad");
  const fs::path a = generated_surface_file(dir, 1, 1500);
  const fs::path b = generated_surface_file(dir, 1, 2000);
  struct Case {
    std::string text, expect;
  };
  for (const Case& c :
       {Case{R"({"landmarks": [[1, 2, 3]]})", "landmarks for 1 surfaces, not 2"},
        Case{R"({"surfaces": [{"cut_loops": [[0, 1, 2]]}, {"cut_loops": [[0, 1, 2]]}]})",
             "must hold \"landmarks\" only"},
        Case{"{}", ""}}) {
    SCOPED_TRACE(c.text);
    const fs::path file = dir / "landmarks.json";
    write_text(file, c.text);
    const fs::path out = dir / "out";
    const CommandResult r = run_cli(fmt::format("map {} {} --landmarks {} --out {} -q", a.string(),
                                                b.string(), file.string(), out.string()));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    if (!c.expect.empty()) {
      EXPECT_NE(r.output.find(c.expect), std::string::npos) << r.output;
    }
    EXPECT_FALSE(fs::exists(out / "metrics.json"));
  }
}

}  // namespace
}  // namespace tailor::testing
