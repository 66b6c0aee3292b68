// `tailor view` and `tailor render`, checked in a real browser: headless
// chromium (Debian's, driven by playwright-core from the viewer's lockfile)
// opens the pages of a decomposition with its search, of a shared model, and
// of a consistent decomposition with no console errors; an unlit screenshot
// shows every pants colour; moving the step slider draws exactly the logged
// cycles of that step; renders are non-blank PNGs. Bad inputs get one line,
// a non-zero exit and no page. The browser parts skip when chromium or the
// built viewer are missing (a machine without scripts/install-deps.sh).
#include <png.h>

#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "search/trajectory_log.h"
#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

fs::path viewer_dir() { return fs::path(TAILOR_BUILD_DIR) / "viewer"; }

bool browser_available() {
  return fs::exists("/usr/bin/chromium") && fs::exists(viewer_dir() / "check.mjs") &&
         run_shell("node --version").exit_code == 0;
}

// The page's browser checks (apps/viewer/check.mjs) as JSON.
nlohmann::json check_page(const fs::path& page) {
  const auto r = run_shell(
      fmt::format("node {} {} 2>&1", (viewer_dir() / "check.mjs").string(), page.string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto start = r.output.find('{');
  if (start == std::string::npos) {
    ADD_FAILURE() << "no JSON from check.mjs: " << r.output;
    return {};
  }
  return nlohmann::json::parse(r.output.substr(start));
}

void expect_clean_page(const nlohmann::json& c, const std::string& kind) {
  ASSERT_TRUE(c.is_object());
  EXPECT_TRUE(c["errors"].empty()) << c["errors"].dump();
  EXPECT_EQ(c["kind"], kind);
  EXPECT_GT(c["pants"].get<int>(), 0);
  EXPECT_EQ(c["pants_colours_seen"], c["pants"]) << "every pants colour shows in the screenshots";
}

// Every step: the cycles the page draws are the logged ones.
void expect_steps_follow_the_log(const nlohmann::json& c, const fs::path& log, int surfaces) {
  const search::TrajectoryContents t = search::read_trajectory_mesh(log.string());
  ASSERT_EQ(c["steps"].get<int>(), t.n_steps);
  ASSERT_EQ(static_cast<int>(c["step_cycles"].size()), t.n_steps);
  for (int k = 0; k < t.n_steps; ++k) {
    EXPECT_EQ(c["step_cycles"][k]["step"], k);
    for (int s = 0; s < surfaces; ++s) {
      const search::LoggedStep st = search::read_trajectory_step(log.string(), k, s);
      EXPECT_EQ(c["step_cycles"][k]["cycles"][s].get<std::vector<std::vector<int>>>(), st.cycles)
          << "step " << k << ", surface " << s;
    }
  }
}

// Counts pixels that are not the white background.
long long non_white_pixels(const fs::path& png_path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, png_path.c_str())) return -1;
  image.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> buffer(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, buffer.data(), 0, nullptr)) return -1;
  long long n = 0;
  for (std::size_t i = 0; i + 2 < buffer.size(); i += 3)
    n += buffer[i] < 250 || buffer[i + 1] < 250 || buffer[i + 2] < 250;
  return n;
}

TEST(ViewCli, DecompositionWithItsSearchInChromium) {
  const fs::path dir = scratch_dir("view_decomposition");
  const fs::path m = generated_surface_file(dir, 3, 3000);
  ASSERT_EQ(run_cli("decompose -q " + m.string() + " --out " + (dir / "d").string()).exit_code, 0);
  const auto v = run_cli("view " + (dir / "d").string());
  ASSERT_EQ(v.exit_code, 0) << v.output;
  EXPECT_NE(v.output.find("4 pants"), std::string::npos) << v.output;
  const fs::path page = dir / "d" / "view.html";
  ASSERT_TRUE(fs::exists(page));
  // Self-contained: the data and the bundle are in the page, nothing is fetched.
  std::ifstream in(page);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("\"schema\":\"tailor-view\""), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("/*TAILOR_VIEWER*/"), std::string::npos);
  // --no-search and --out, and the log alone.
  ASSERT_EQ(run_cli("view -q " + (dir / "d").string() + " --no-search --out " +
                    (dir / "plain.html").string())
                .exit_code,
            0);
  ASSERT_EQ(run_cli("view -q " + (dir / "d" / "trajectory.h5").string()).exit_code, 0);
  EXPECT_TRUE(fs::exists(dir / "d" / "trajectory.html"));
  if (!browser_available()) GTEST_SKIP() << "chromium or the built viewer is missing";
  const nlohmann::json c = check_page(page);
  expect_clean_page(c, "decomposition");
  EXPECT_EQ(c["pants"], 4);
  EXPECT_EQ(c["initial_step"], c["steps"].get<int>() - 1) << "opens at the last step";
  EXPECT_EQ(c["clicked_node"]["type"], "pants");
  EXPECT_EQ(c["clicked_node"]["index"], 3);
  EXPECT_EQ(c["node_marked"], 1);
  // --step opens the page at that step; a step the log lacks is refused.
  ASSERT_EQ(
      run_cli("view -q " + (dir / "d").string() + " --step 0 --out " + (dir / "s0.html").string())
          .exit_code,
      0);
  EXPECT_EQ(check_page(dir / "s0.html")["initial_step"], 0);
  const auto bad_step =
      run_cli("view " + (dir / "d").string() + " --step 999 --out " + (dir / "x.html").string());
  EXPECT_EQ(bad_step.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "x.html"));
  expect_steps_follow_the_log(c, dir / "d" / "trajectory.h5", 1);
  const nlohmann::json plain = check_page(dir / "plain.html");
  expect_clean_page(plain, "decomposition");
  EXPECT_EQ(plain["steps"], 0);
  const nlohmann::json log_only = check_page(dir / "d" / "trajectory.html");
  expect_clean_page(log_only, "search");
  expect_steps_follow_the_log(log_only, dir / "d" / "trajectory.h5", 1);
}

TEST(ViewCli, SharedModelAndConsistentPagesInChromium) {
  const fs::path dir = scratch_dir("view_consistent");
  const fs::path a = generated_surface_file(dir, 2, 1500), b = generated_surface_file(dir, 2, 2200);
  ASSERT_EQ(run_cli("consistent -q " + a.string() + " " + b.string() + " --out " +
                    (dir / "pair").string())
                .exit_code,
            0);
  ASSERT_EQ(run_cli("view -q " + (dir / "pair").string()).exit_code, 0);
  if (!browser_available()) GTEST_SKIP() << "chromium or the built viewer is missing";
  const nlohmann::json c = check_page(dir / "pair" / "view.html");
  expect_clean_page(c, "consistent");
  expect_steps_follow_the_log(c, dir / "pair" / "trajectory.h5", 2);
  const auto models = shared_models_dir();
  if (!models) GTEST_SKIP() << "../shared/models not found";
  ASSERT_EQ(run_cli("decompose -q " + (*models / "fertility_10k.off").string() + " --out " +
                    (dir / "fertility").string())
                .exit_code,
            0);
  ASSERT_EQ(run_cli("view -q " + (dir / "fertility").string()).exit_code, 0);
  const nlohmann::json f = check_page(dir / "fertility" / "view.html");
  expect_clean_page(f, "decomposition");
  EXPECT_EQ(f["pants"], 6);
  expect_steps_follow_the_log(f, dir / "fertility" / "trajectory.h5", 1);
}

TEST(ViewCli, MapPageWithDistortionMorphAndHexagons) {
  const fs::path dir = scratch_dir("view_map");
  const fs::path a = generated_surface_file(dir, 2, 2000);
  const fs::path b = bent_surface_file(dir, 2, 2600, 30, 0.1);
  ASSERT_EQ(run_cli("map -q " + a.string() + " " + b.string() + " --out " + (dir / "m").string())
                .exit_code,
            0);
  const auto v = run_cli("view " + (dir / "m").string());
  ASSERT_EQ(v.exit_code, 0) << v.output;
  EXPECT_NE(v.output.find("map (2 surfaces"), std::string::npos) << v.output;
  if (!browser_available()) GTEST_SKIP() << "chromium or the built viewer is missing";
  const nlohmann::json c = check_page(dir / "m" / "view.html");
  expect_clean_page(c, "map");
  EXPECT_TRUE(c["has_morph"].get<bool>());
  EXPECT_TRUE(c["morph_moved"].get<bool>()) << "the morph slider moves the surfaces";
  EXPECT_EQ(c["morph"], 1);
  EXPECT_EQ(c["hexagon_pants"].size(), c["pants"].get<std::size_t>()) << "every pants' hexagons";
}

TEST(ViewCli, RenderWritesNonBlankPngs) {
  const fs::path dir = scratch_dir("view_render");
  const fs::path m = generated_surface_file(dir, 2, 2000);
  ASSERT_EQ(run_cli("decompose -q " + m.string() + " --out " + (dir / "d").string()).exit_code, 0);
  if (!browser_available()) GTEST_SKIP() << "chromium or the built viewer is missing";
  const auto r =
      run_cli("render " + (dir / "d").string() + " --out " + (dir / "shots" / "d").string() +
              " --views front,back,left,right,top,bottom,iso --size 640x480");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* view : {"front", "back", "left", "right", "top", "bottom", "iso"}) {
    const fs::path png = dir / "shots" / fmt::format("d_{}.png", view);
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_GT(non_white_pixels(png), 640 * 480 / 50) << png << ": the surface is drawn";
  }
}

TEST(ViewCli, ExperimentSummaryShowsRendersOfTheBestJobs) {
  const fs::path dir = scratch_dir("view_experiment");
  generated_surface_file(dir, 2, 1500);
  generated_surface_file(dir, 3, 2000);
  write_text(dir / "suite.json", R"({"name": "pictures", "models": ["g*.off"],
      "grid": {"criterion": ["length"], "search": ["greedy", "none"]}, "threads": 1})");
  const fs::path out = dir / "out";
  const auto r = run_cli("experiment -q " + (dir / "suite.json").string() + " --out " +
                         out.string() + " --no-plots --renders 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  if (!browser_available()) GTEST_SKIP() << "chromium or the built viewer is missing";
  std::ifstream in(out / "summary.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_NE(md.find("## Pictures"), std::string::npos) << md;
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(out / "pictures")) {
    ++pngs;
    EXPECT_NE(md.find("pictures/" + e.path().filename().string()), std::string::npos) << e.path();
    EXPECT_GT(non_white_pixels(e.path()), 480 * 360 / 50) << e.path();
  }
  EXPECT_EQ(pngs, 2) << "one model (--renders 1): its best job before and after the search";
  // --summarize redraws them, with a different count.
  ASSERT_EQ(
      run_cli("experiment -q --summarize " + out.string() + " --no-plots --renders 2").exit_code,
      0);
  pngs = 0;
  for (const auto& e : fs::directory_iterator(out / "pictures"))
    pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 4);
}

TEST(ViewCli, BadInputsGetOneLineAndNoPage) {
  const fs::path dir = scratch_dir("view_bad");
  fs::create_directories(dir / "empty");
  fs::create_directories(dir / "experiment" / "jobs");
  write_text(dir / "experiment" / "summary.md", "# summary\n");
  fs::create_directories(dir / "frames");
  write_text(dir / "frames" / "morph.json", "{}");
  const fs::path m = generated_surface_file(dir, 2, 1500);
  ASSERT_EQ(run_cli("decompose -q " + m.string() + " --out " + (dir / "d").string()).exit_code, 0);
  // A truncated log next to a good decomposition.
  fs::copy(dir / "d", dir / "cut", fs::copy_options::recursive);
  fs::resize_file(dir / "cut" / "trajectory.h5", fs::file_size(dir / "cut" / "trajectory.h5") / 2);
  struct Case {
    std::string args, fragment, page;
    int exit_code;
  };
  const std::vector<Case> cases = {
      {"view " + (dir / "empty").string(), "not Tailor output",
       (dir / "empty" / "view.html").string(), 2},
      {"view " + (dir / "experiment").string(), "an experiment folder",
       (dir / "experiment" / "view.html").string(), 2},
      {"view " + (dir / "frames").string(), "a morph's frames",
       (dir / "frames" / "view.html").string(), 2},
      {"view " + (dir / "missing").string(), "no such file",
       (dir / "missing" / "view.html").string(), 1},
      {"view " + m.string(), "not Tailor output", (dir / "g2_1500.html").string(), 2},
      {"view " + (dir / "cut").string(), "trajectory.h5", (dir / "cut" / "view.html").string(), 1},
      {"view " + (dir / "cut" / "trajectory.h5").string(), "trajectory.h5",
       (dir / "cut" / "trajectory.html").string(), 1},
      {"render " + (dir / "d").string() + " --out " + (dir / "r").string() + " --views sideways",
       "unknown view", "", 2},
      {"render " + (dir / "d").string() + " --out " + (dir / "r").string() + " --size 10x10",
       "--size", "", 2},
      {"render " + (dir / "d").string() + " --out " + (dir / "r").string() +
           " --chromium /no/such/chromium",
       "no chromium", "", 2},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = run_cli(c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << r.output;
    EXPECT_NE(r.output.find(c.fragment), std::string::npos) << r.output;
    int errors = 0;
    for (std::size_t at = r.output.find("error: "); at != std::string::npos;
         at = r.output.find("error: ", at + 1))
      ++errors;
    EXPECT_EQ(errors, 1) << r.output;
    if (!c.page.empty()) {
      EXPECT_FALSE(fs::exists(c.page)) << "no half-written page";
    }
  }
  EXPECT_FALSE(fs::exists(dir / "r_front.png"));
}

}  // namespace
}  // namespace tailor::testing
