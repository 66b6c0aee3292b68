// Regression tests of issue 31 item 5: no output is ever written through a
// symbolic link. Every writer (text / JSON / mesh, PNG, the HDF5 map writer,
// the trajectory log, `render`'s PNGs) creates a temporary file of a fresh
// unique name and renames it over the output, so a link planted at the
// output path (OUT/trajectory.h5, OUT/decomposition.json, --log, a render's
// PREFIX_iso.png) is replaced by the new file and its target stays untouched.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "framework/io/atomic_file.h"
#include "framework/io/hdf5_file.h"
#include "framework/io/png_image.h"
#include "search/trajectory_log.h"
#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Files or folders in dir whose name contains ".tmp." (left-over temporaries).
int temporaries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) ++n;
  return n;
}

// A victim file outside the output folder and a link to it at `link`.
fs::path plant_link(const fs::path& link, const fs::path& victim) {
  write_text(victim, "precious");
  std::error_code ignored;
  fs::remove(link, ignored);
  fs::create_symlink(victim, link);
  return victim;
}

// The link was replaced by a regular file and its target kept.
void expect_replaced(const fs::path& output, const fs::path& victim) {
  EXPECT_FALSE(fs::is_symlink(output)) << output;
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(output))) << output;
  EXPECT_EQ(read_all(victim), "precious") << victim << " was written through " << output;
}

TEST(OutputLinks, AtomicTextReplacesALinkNotItsTarget) {
  const fs::path dir = scratch_dir("links_text");
  fs::create_directories(dir / "out");
  const fs::path victim = plant_link(dir / "out" / "decomposition.json", dir / "victim.txt");
  io::write_text_atomically((dir / "out" / "decomposition.json").string(), "{}\n");
  expect_replaced(dir / "out" / "decomposition.json", victim);
  EXPECT_EQ(read_all(dir / "out" / "decomposition.json"), "{}\n");
  EXPECT_EQ(temporaries(dir / "out"), 0);
}

TEST(OutputLinks, TemporaryNamesAreUniqueAndNeverALink) {
  const fs::path dir = scratch_dir("links_tmp");
  // The old fixed temporary name "<path>.tmp.<pid>" planted as a link: not used.
  const fs::path victim = dir / "victim.txt";
  write_text(victim, "precious");
  fs::create_symlink(victim, dir / fmt::format("x.json.tmp.{}", ::getpid()));
  for (int i = 0; i < 50; ++i) io::write_text_atomically((dir / "x.json").string(), "x");
  EXPECT_EQ(read_all(victim), "precious");
  EXPECT_EQ(temporaries(dir), 1);  // only the planted link
  // Copies read through a link at the source, never write through one at the target.
  const fs::path other = dir / "other.txt";
  write_text(other, "other");
  fs::create_symlink(other, dir / "copy.txt");
  io::copy_file_atomically((dir / "x.json").string(), (dir / "copy.txt").string());
  EXPECT_EQ(read_all(other), "other");
  EXPECT_EQ(read_all(dir / "copy.txt"), "x");
  EXPECT_FALSE(fs::is_symlink(dir / "copy.txt"));
}

TEST(OutputLinks, TempFolderIsPrivateAndRemoved) {
  const fs::path dir = scratch_dir("links_folder");
  {
    io::TempFolder folder((dir / "m.h5").string());
    const fs::path f = folder.file();
    EXPECT_EQ(f.filename(), "m.h5");
    struct stat st {};
    ASSERT_EQ(::lstat(f.parent_path().c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0700u);
    write_text(f, "data");
    EXPECT_EQ(temporaries(dir), 1);
  }
  EXPECT_EQ(temporaries(dir), 0) << "an uncommitted folder is removed";
  io::TempFolder folder((dir / "m.h5").string());
  fs::create_symlink(dir / "elsewhere", folder.file());
  EXPECT_THROW(folder.commit(), std::runtime_error) << "a link is never committed";
}

TEST(OutputLinks, PngAndMapWriterReplaceALink) {
  const fs::path dir = scratch_dir("links_h5");
  const fs::path png_victim = plant_link(dir / "pants_000.png", dir / "victim.png");
  io::RgbImage(8, 8).write_png((dir / "pants_000.png").string());
  expect_replaced(dir / "pants_000.png", png_victim);

  const fs::path victim = plant_link(dir / "map_A_to_B.h5", dir / "victim.h5");
  {
    io::H5Writer w((dir / "map_A_to_B.h5").string());
    w.attr("/", "schema", std::string("test"));
    w.commit();
  }
  expect_replaced(dir / "map_A_to_B.h5", victim);
  EXPECT_EQ(io::H5Reader((dir / "map_A_to_B.h5").string()).attr_string("/", "schema"), "test");
  { io::H5Writer uncommitted((dir / "b.h5").string()); }
  EXPECT_FALSE(fs::exists(dir / "b.h5"));
  EXPECT_EQ(temporaries(dir), 0);
}

TEST(OutputLinks, TrajectoryLogReplacesALink) {
  const fs::path dir = scratch_dir("links_log");
  const fs::path victim = plant_link(dir / "trajectory.h5", dir / "victim.h5");
  {
    search::RunInfo info;
    info.config_json = "{}";
    search::TrajectoryLog log((dir / "trajectory.h5").string(), info);
    // Live in place from the start: a killed run keeps what was flushed.
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(dir / "trajectory.h5")));
    EXPECT_EQ(temporaries(dir), 0);
  }
  expect_replaced(dir / "trajectory.h5", victim);
}

TEST(OutputLinks, DecomposeNeverWritesThroughLinks) {
  const fs::path dir = scratch_dir("links_decompose");
  const fs::path mesh = generated_surface_file(dir, 2, 2000);
  const fs::path out = dir / "out";
  ASSERT_EQ(run_cli("decompose -q " + mesh.string() + " --out " + out.string()).exit_code, 0);
  // A rerun over the folder with its outputs turned into links to files outside.
  const fs::path v1 = plant_link(out / "trajectory.h5", dir / "victim1");
  const fs::path v2 = plant_link(out / "decomposition.json", dir / "victim2");
  const fs::path v3 = plant_link(dir / "log.h5", dir / "victim3");
  auto r = run_cli("decompose -q " + mesh.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_replaced(out / "trajectory.h5", v1);
  expect_replaced(out / "decomposition.json", v2);
  r = run_cli("decompose -q " + mesh.string() + " --out " + out.string() + " --log " +
              (dir / "log.h5").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_replaced(dir / "log.h5", v3);
  // The folder's trajectory.h5 is the second run's, its decomposition.json
  // the third's: a mixed folder (apps/run_folder.h); the log itself is valid.
  expect_one_line_refusal(run_cli("validate " + out.string()), "trajectory.h5 comes from run");
  EXPECT_EQ(run_cli("validate " + (dir / "log.h5").string()).exit_code, 0);
  EXPECT_EQ(temporaries(out), 0);
}

TEST(OutputLinks, RenderNeverWritesThroughLinks) {
  const fs::path dir = scratch_dir("links_render");
  const fs::path mesh = generated_surface_file(dir, 2, 2000);
  ASSERT_EQ(run_cli("decompose -q " + mesh.string() + " --out " + (dir / "d").string()).exit_code,
            0);
  const fs::path viewer = fs::path(TAILOR_BUILD_DIR) / "viewer";
  if (!fs::exists("/usr/bin/chromium") || !fs::exists(viewer / "render.mjs"))
    GTEST_SKIP() << "chromium or the built viewer is missing";
  fs::create_directories(dir / "shots");
  const fs::path victim = plant_link(dir / "shots" / "d_iso.png", dir / "victim.png");
  // The old fixed temporary name, planted as a link: not used.
  const fs::path victim2 = plant_link(dir / "shots" / "d_iso.png.partial", dir / "victim2.png");
  const auto r = run_cli("render " + (dir / "d").string() + " --out " +
                         (dir / "shots" / "d").string() + " --views iso --size 320x240");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_replaced(dir / "shots" / "d_iso.png", victim);
  EXPECT_EQ(read_all(victim2), "precious");
  EXPECT_EQ(read_all(dir / "shots" / "d_iso.png").substr(1, 3), "PNG");
  EXPECT_EQ(temporaries(dir / "shots"), 0);
}

}  // namespace
}  // namespace tailor::testing
