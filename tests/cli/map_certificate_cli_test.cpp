// The bijectivity certificate of `tailor map`: every half-patch's two
// flattenings are embeddings of one domain (domain_overlap 0
// where their boundary points are shared or their sides straight, a chord
// gap apart otherwise; in metrics.json and recomputed by `tailor validate`
// from the .h5), and validate rejects a
// map whose certificate was tampered with: a recorded overlap that is not the
// recomputed one, or a flattening whose triangle was folded.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

// A map of two generated genus-2 surfaces (a copy bent by 40 degrees).
fs::path map_folder(const fs::path& dir) {
  const fs::path a = generated_surface_file(dir, 2, 2000);
  const fs::path b = bent_surface_file(dir, 2, 2600, 40, 0.1);
  const fs::path out = dir / "map";
  const CommandResult r =
      run_cli(fmt::format("map {} {} --out {} -q", a.string(), b.string(), out.string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

fs::path map_file(const fs::path& out) {
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().extension() == ".h5" && e.path().filename().string().rfind("map_", 0) == 0)
      return e.path();
  return {};
}

void set_overlap_attribute(const fs::path& h5, const std::string& group, double value) {
  const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  // (H5Aopen_by_name gives an attribute that HDF5 1.10 cannot write to.)
  const hid_t g = H5Gopen2(file, group.c_str(), H5P_DEFAULT);
  ASSERT_GE(g, 0);
  const hid_t attr = H5Aopen(g, "domain_overlap", H5P_DEFAULT);
  ASSERT_GE(attr, 0);
  EXPECT_GE(H5Awrite(attr, H5T_NATIVE_DOUBLE, &value), 0);
  H5Aclose(attr);
  H5Gclose(g);
  H5Fclose(file);
}

// Mirrors a flattening (x -> -x): its triangles fold.
void fold_a_flattening(const fs::path& h5, const std::string& dataset) {
  const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t set = H5Dopen(file, dataset.c_str(), H5P_DEFAULT);
  ASSERT_GE(set, 0);
  const hid_t space = H5Dget_space(set);
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  std::vector<double> uv(dims[0] * dims[1]);
  H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, uv.data());
  // The flattening mirrored: every triangle turns clockwise.
  for (std::size_t i = 0; i < uv.size(); i += 2) uv[i] = -uv[i];
  EXPECT_GE(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, uv.data()), 0);
  H5Sclose(space);
  H5Dclose(set);
  H5Fclose(file);
}

TEST(MapCertificate, EveryHalfPatchEmbedsOneDomainAndValidateRecomputesIt) {
  const fs::path dir = scratch_dir("map_certificate");
  const fs::path out = map_folder(dir);
  const nlohmann::json m = read_json(out / "metrics.json");
  ASSERT_TRUE(m.contains("domain_overlap"));
  ASSERT_FALSE(m["half_patches"].empty());
  double worst = 0;
  for (const auto& h : m["half_patches"]) {
    // Exact where both have each other's side points or straight sides;
    // curved sides through each one's own points leave a chord gap.
    const std::string boundary = h["common_boundary"].get<std::string>();
    ASSERT_TRUE(boundary == "shared" || boundary == "straight" || boundary == "own") << boundary;
    EXPECT_LE(h["domain_overlap"].get<double>(), boundary == "own" ? 0.05 : 1e-9) << boundary;
    worst = std::max(worst, h["domain_overlap"].get<double>());
    for (const char* side : {"certificate_a", "certificate_b"}) {
      EXPECT_EQ(h[side]["folded"].get<int>(), 0);
      EXPECT_TRUE(h[side]["boundary_simple"].get<bool>());
      EXPECT_NEAR(h[side]["unsigned_area"].get<double>(), h[side]["enclosed_area"].get<double>(),
                  1e-9 * h[side]["enclosed_area"].get<double>());
    }
    // The composed refinement ran and did not raise the energy.
    ASSERT_TRUE(h.contains("composed"));
    EXPECT_LE(h["composed"]["final_energy"].get<double>(),
              h["composed"]["initial_energy"].get<double>());
    // Alike shapes: the images cover B's half-patch once (up to the chords).
    EXPECT_NEAR(h["composed"]["coverage"].get<double>(), 1, 0.05);
  }
  EXPECT_DOUBLE_EQ(m["domain_overlap"].get<double>(), worst);
  const CommandResult ok = run_cli("validate " + map_file(out).string());
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("are embeddings, of one domain"), std::string::npos) << ok.output;

  // A recorded overlap that is not the recomputed one.
  const fs::path tampered = dir / "tampered.h5";
  fs::copy_file(map_file(out), tampered);
  set_overlap_attribute(tampered, "/half_patches/000", 0.25);
  const CommandResult bad = run_cli("validate " + tampered.string());
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("not the recomputed"), std::string::npos) << bad.output;

  // A folded flattening (its recorded overlap left at 0).
  const fs::path folded = dir / "folded.h5";
  fs::copy_file(map_file(out), folded);
  fold_a_flattening(folded, "/half_patches/001/uv_b");
  const CommandResult fold = run_cli("validate " + folded.string());
  EXPECT_EQ(fold.exit_code, 1) << fold.output;
  EXPECT_NE(fold.output.find("half_patches/001"), std::string::npos) << fold.output;
}

}  // namespace
}  // namespace tailor::testing

namespace tailor::testing {
namespace {

TEST(MapCertificate, ComposedRefinementOffAndBadIterationCounts) {
  const fs::path dir = scratch_dir("map_composed_option");
  const fs::path a = generated_surface_file(dir, 1, 1200);
  const fs::path b = generated_surface_file(dir, 1, 1600);
  // Off: no refinement record, the certificate still in place.
  const fs::path out = dir / "off";
  const CommandResult r =
      run_cli(fmt::format("map {} {} --surgery auto:1 --composed-iterations 0 --out {} -q",
                          a.string(), b.string(), out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json m = read_json(out / "metrics.json");
  EXPECT_EQ(m["options"]["composed_iterations"].get<int>(), 0);
  for (const auto& h : m["half_patches"]) {
    EXPECT_FALSE(h.contains("composed"));
    EXPECT_TRUE(h.contains("domain_overlap"));
  }
  EXPECT_EQ(run_cli("validate " + out.string()).exit_code, 0);
  for (const char* bad : {"-1", "10001"}) {
    const fs::path o = dir / (std::string("bad") + bad);
    const CommandResult e =
        run_cli(fmt::format("map {} {} --surgery auto:1 --composed-iterations {} --out {} -q",
                            a.string(), b.string(), bad, o.string()));
    EXPECT_EQ(e.exit_code, 2) << e.output;
    EXPECT_NE(e.output.find("composed-map iterations must be in 0..10000"), std::string::npos)
        << e.output;
    EXPECT_FALSE(fs::exists(o / "metrics.json"));
  }
}

}  // namespace
}  // namespace tailor::testing
