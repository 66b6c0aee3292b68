// End-to-end tests of `tailor generate`: the defaults, every shape option
// (bend, taper, major radius) and bad values, which get one line, exit 2 and
// no file.
#include <algorithm>
#include <array>
#include <filesystem>

#include <gtest/gtest.h>

#include "framework/io/read_mesh.h"
#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

struct Extent {
  std::size_t vertices = 0, faces = 0;
  double x = 0, y = 0, z = 0;
};

Extent extent_of(const fs::path& file) {
  const mesh::PolygonSoup soup = io::read_mesh(file.string());
  Extent e;
  e.vertices = soup.points.size();
  e.faces = soup.face_offsets.size() - 1;
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& p : soup.points)
    for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], p[i]), hi[i] = std::max(hi[i], p[i]);
  e.x = hi[0] - lo[0], e.y = hi[1] - lo[1], e.z = hi[2] - lo[2];
  return e;
}

TEST(GenerateCli, DefaultsWriteAGenusThreeChain) {
  const fs::path dir = scratch_dir("generate_defaults");
  const auto r = run_cli("generate --out " + (dir / "g.off").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Extent e = extent_of(dir / "g.off");
  // Genus 3, closed: F = 2 (V - 2 + 2 g).
  EXPECT_EQ(e.faces, 2 * (e.vertices - 2 + 6));
  EXPECT_NEAR(static_cast<double>(e.vertices), 10000, 1000);
  // Slender rings: major radius 3, tube radius 1.
  EXPECT_NEAR(e.y, 8.0, 0.05);
  EXPECT_NEAR(e.z, 2.0, 0.05);
}

TEST(GenerateCli, EveryShapeOption) {
  const fs::path dir = scratch_dir("generate_shapes");
  for (const char* ext : {"off", "obj", "ply"}) {
    const fs::path f = dir / (std::string("fat.") + ext);
    const auto r =
        run_cli("generate --genus 2 --vertices 3000 --major-radius 1.8 --out " + f.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Extent e = extent_of(f);
    EXPECT_EQ(e.faces, 2 * (e.vertices - 2 + 4)) << ext;
    EXPECT_NEAR(e.y, 2 * 1.8 + 2, 0.05) << ext;  // fat tori: outer radius R + 1
  }
  const fs::path plain = dir / "plain.off", bent = dir / "bent.off";
  ASSERT_EQ(run_cli("generate --genus 3 --vertices 3000 --out " + plain.string()).exit_code, 0);
  const auto r = run_cli(
      "generate --genus 3 --vertices 3000 --bend 90 --taper 0.2 "
      "--major-radius 2.2 --out " +
      bent.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Extent p = extent_of(plain), b = extent_of(bent);
  EXPECT_LT(b.x, 0.9 * p.x);  // bent: the chain's length is folded into y
  EXPECT_GT(b.z, 2.0 * 1.1);  // tapered: one end's tube is thicker
}

TEST(GenerateCli, BadValuesGetOneLineAndNoFile) {
  const fs::path dir = scratch_dir("generate_bad");
  for (const char* args : {"--major-radius 1.2", "--major-radius 6.5", "--major-radius nan",
                           "--genus 0", "--vertices 10", "--bend 200", "--taper 0.7"}) {
    const fs::path f = dir / "x.off";
    const auto r = run_cli(std::string("generate ") + args + " --out " + f.string());
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_FALSE(fs::exists(f)) << args;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << args << ": " << r.output;
  }
  const auto r = run_cli("generate --major-radius 1.2 --out " + (dir / "x.off").string());
  EXPECT_NE(r.output.find("major radius"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace tailor::testing
