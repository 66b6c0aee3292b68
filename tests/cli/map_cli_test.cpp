// End-to-end `tailor map`: the default run on two generated surfaces writes
// the map file (both directions per vertex), the two image meshes, the
// metrics and the consistent outputs; every hexagon layout, every interior and no smoothing
// work; bad inputs get one error line, a non-zero exit and no map files; a
// surgery pair maps every vertex; the shared fertility pair maps fold-free.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "framework/io/hdf5_file.h"
#include "framework/mesh/mesh_check.h"
#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    if (end > start) out.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

struct MapFiles {
  fs::path metrics, h5, a_on_b, b_on_a;
};

MapFiles map_files(const fs::path& out, const fs::path& a, const fs::path& b) {
  const std::string sa = a.stem().string(), sb = b.stem().string();
  return {out / "metrics.json", out / fmt::format("map_{}_to_{}.h5", sa, sb),
          out / fmt::format("{}_on_{}.ply", sa, sb), out / fmt::format("{}_on_{}.ply", sb, sa)};
}

bool any_map_file(const fs::path& out) {
  if (!fs::exists(out)) return false;
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (name == "metrics.json" || name.starts_with("map_") ||
        name.find("_on_") != std::string::npos)
      return true;
  }
  return false;
}

// One direction of the map file against the source and target meshes.
void expect_direction(const io::H5Reader& h5, const std::string& group,
                      const mesh::TriangleMesh& source, const mesh::TriangleMesh& target,
                      const mesh::TriangleMesh& image_mesh) {
  SCOPED_TRACE(group);
  const std::size_t n = source.n_vertices();
  std::size_t rows = 0, cols = 0;
  ASSERT_TRUE(h5.has(group + "/face"));
  const std::vector<std::int32_t> face = h5.read_i32(group + "/face", &rows, &cols);
  ASSERT_EQ(rows, n);
  ASSERT_EQ(cols, 1u);
  const std::vector<double> bary = h5.read_f64(group + "/barycentric", &rows, &cols);
  ASSERT_EQ(rows, n);
  ASSERT_EQ(cols, 3u);
  const std::vector<double> position = h5.read_f64(group + "/position", &rows, &cols);
  ASSERT_EQ(rows, n);
  ASSERT_EQ(cols, 3u);
  EXPECT_EQ(h5.attr_i64("/" + group, "unmapped_vertices"), 0);
  double diag = 0;
  {
    Eigen::Vector3d lo = target.position(0), hi = lo;
    for (const auto& p : target.positions()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    diag = (hi - lo).norm();
  }
  int bad_face = 0, bad_bary = 0, off_face = 0, off_ply = 0;
  for (std::size_t v = 0; v < n; ++v) {
    if (face[v] < 0 || face[v] >= target.n_faces()) {
      ++bad_face;
      continue;
    }
    const double* w = &bary[3 * v];
    if (std::abs(w[0] + w[1] + w[2] - 1) > 1e-9 || std::min({w[0], w[1], w[2]}) < -1e-9) ++bad_bary;
    const auto& t = target.triangle(face[v]);
    const Eigen::Vector3d x =
        w[0] * target.position(t[0]) + w[1] * target.position(t[1]) + w[2] * target.position(t[2]);
    const Eigen::Vector3d p(position[3 * v], position[3 * v + 1], position[3 * v + 2]);
    if ((x - p).norm() > 1e-9 * diag) ++off_face;
    if ((image_mesh.position(static_cast<mesh::Index>(v)) - p).norm() > 1e-5 * diag) ++off_ply;
  }
  EXPECT_EQ(bad_face, 0) << "faces are valid indices of the target";
  EXPECT_EQ(bad_bary, 0) << "barycentric rows sum to 1";
  EXPECT_EQ(off_face, 0) << "positions are the barycentric points";
  EXPECT_EQ(off_ply, 0) << "the image mesh is at the positions";
  EXPECT_EQ(image_mesh.triangles(), source.triangles());
}

// Checks a successful run's outputs; returns metrics.json. The whole folder
// must validate (the validator rejects a map with flipped triangles).
nlohmann::json expect_map_outputs(const fs::path& out, const fs::path& a, const fs::path& b,
                                  bool fold_free = true) {
  const MapFiles f = map_files(out, a, b);
  for (const fs::path& p : {f.metrics, f.h5, f.a_on_b, f.b_on_a}) EXPECT_TRUE(fs::exists(p)) << p;
  for (const char* p : {"consistent.json", "correspondence.json"})
    EXPECT_TRUE(fs::exists(out / p)) << p;
  for (const fs::path& dec : {out / ("0-" + a.stem().string()) / "decomposition.json",
                              out / ("1-" + b.stem().string()) / "decomposition.json"})
    EXPECT_TRUE(fs::exists(dec)) << dec;
  const auto v = run_cli("validate " + out.string());
  EXPECT_EQ(v.exit_code, fold_free ? 0 : 1) << v.output;
  if (fold_free) {
    EXPECT_NE(v.output.find("2 consistent decompositions"), std::string::npos) << v.output;
  } else {
    EXPECT_NE(v.output.find("flipped"), std::string::npos) << v.output;
  }
  if (!fs::exists(f.metrics)) return {};
  const nlohmann::json m = read_json(f.metrics);
  EXPECT_EQ(m["schema"], "tailor-map");
  EXPECT_EQ(m["a_to_b"]["metrics"]["unmapped_vertices"], 0);
  EXPECT_EQ(m["b_to_a"]["metrics"]["unmapped_vertices"], 0);
  EXPECT_EQ(m["files"]["map"], f.h5.filename().string());
  return m;
}

TEST(MapCli, DefaultsWriteTheMapBothWaysAndTheConsistentOutputs) {
  const fs::path dir = scratch_dir("map_defaults");
  const fs::path a = generated_surface_file(dir, 2, 3000), b = generated_surface_file(dir, 2, 4000);
  const fs::path out = dir / "out";
  const auto r = run_cli("map " + a.string() + " " + b.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("consistent initial decomposition"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("A->B: 0 flipped, 0 unmapped"), std::string::npos) << r.output;
  const nlohmann::json m = expect_map_outputs(out, a, b);
  ASSERT_FALSE(m.is_null());
  const mesh::TriangleMesh ma = mesh::load_mesh(a.string()), mb = mesh::load_mesh(b.string());
  EXPECT_EQ(m["surfaces"]["a"]["vertices"], ma.n_vertices());
  EXPECT_EQ(m["surfaces"]["b"]["vertices"], mb.n_vertices());
  EXPECT_EQ(m["options"]["hexagon"], "optimized");
  EXPECT_EQ(m["options"]["smooth_iterations"], 20);
  EXPECT_EQ(m["half_patches"].size(), 4u) << "two pants, two hexagons each";
  EXPECT_EQ(m["curves"].size(), 3u) << "three cycles, each with its curve map";
  for (const char* d : {"a_to_b", "b_to_a"}) {
    SCOPED_TRACE(d);
    EXPECT_EQ(m[d]["metrics"]["flipped_triangles"], 0);
    EXPECT_GT(m[d]["metrics"]["symmetric_dirichlet"].get<double>(), 3.99);
    EXPECT_LT(m[d]["metrics"]["symmetric_dirichlet"].get<double>(), 5.0);
    EXPECT_LT(m[d]["round_trip_mean"].get<double>(), 0.01);
  }
  // The map file: per source vertex a face, barycentric coordinates and a
  // position on the target, and the image meshes at those positions.
  const MapFiles f = map_files(out, a, b);
  const io::H5Reader h5(f.h5.string());
  EXPECT_EQ(h5.attr_string("/", "schema"), "tailor-map");
  EXPECT_EQ(h5.attr_i64("/", "vertices_a"), ma.n_vertices());
  EXPECT_EQ(h5.attr_i64("/", "vertices_b"), mb.n_vertices());
  EXPECT_EQ(h5.attr_i64("/", "faces_a"), ma.n_faces());
  EXPECT_EQ(h5.attr_i64("/", "faces_b"), mb.n_faces());
  expect_direction(h5, "a_to_b", ma, mb, mesh::load_mesh(f.a_on_b.string()));
  expect_direction(h5, "b_to_a", mb, ma, mesh::load_mesh(f.b_on_a.string()));
}

TEST(MapCli, EveryHexagonLayoutAndNoSmoothing) {
  const fs::path dir = scratch_dir("map_layouts");
  const fs::path a = generated_surface_file(dir, 2, 3000), b = generated_surface_file(dir, 2, 4000);
  // `tailor map -q A B` with the given options into DIR/out_<name>: its
  // metrics, once the outputs are checked (null on a failure).
  auto map_with = [&](const std::string& name, const std::string& options) {
    const fs::path out = dir / ("out_" + name);
    const auto r = run_cli("map -q " + a.string() + " " + b.string() + " --out " + out.string() +
                           " --search none " + options);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(r.output.empty()) << "quiet: " << r.output;
    return r.exit_code == 0 ? expect_map_outputs(out, a, b) : nlohmann::json();
  };
  for (const std::string layout : {"regular", "arc-length", "optimized"}) {
    SCOPED_TRACE(layout);
    const nlohmann::json m = map_with(layout, "--hexagon " + layout);
    ASSERT_FALSE(m.is_null());
    EXPECT_EQ(m["options"]["hexagon"], layout);
    ASSERT_EQ(m["half_patches"].size(), 4u);
    for (const auto& p : m["half_patches"]) {
      // Optimized may fall back to arc-length (saying why); the others are as asked.
      if (layout == "optimized" && p["layout"] != "optimized") {
        EXPECT_EQ(p["layout"], "arc-length");
        EXPECT_FALSE(p["note"].get<std::string>().empty());
      } else {
        EXPECT_EQ(p["layout"], layout);
      }
      EXPECT_EQ(p["eps_a"]["optimized"].is_null(), layout != "optimized");
    }
  }
  const nlohmann::json m = map_with("rough", "--smooth-iterations 0");
  ASSERT_FALSE(m.is_null());
  EXPECT_EQ(m["options"]["smooth_iterations"], 0);
  for (const char* d : {"a_to_b", "b_to_a"}) {
    EXPECT_EQ(m[d]["smoothing"]["sweeps"], 0) << d;
    EXPECT_EQ(m[d]["metrics"], m[d]["before_smoothing"]) << d << ": nothing moved";
  }
  // The foldover-free untangling off: recorded, and no energy round run.
  const nlohmann::json mu = map_with("no_untangle", "--untangle-rounds 0");
  ASSERT_FALSE(mu.is_null());
  EXPECT_EQ(mu["options"]["untangle_rounds"], 0);
  for (const char* d : {"a_to_b", "b_to_a"}) EXPECT_EQ(mu[d]["smoothing"]["energy_rounds"], 0) << d;
  // Interiors refined to a lower symmetric Dirichlet energy.
  const nlohmann::json md = map_with("sd", "--interior symmetric-dirichlet");
  ASSERT_FALSE(md.is_null());
  EXPECT_EQ(md["options"]["interior"], "symmetric-dirichlet");
  int lowered = 0;
  for (const auto& p : md["half_patches"]) {
    EXPECT_EQ(p["interior"], "symmetric-dirichlet");
    for (const char* s : {"a", "b"}) {
      const auto& r = p["interior_refinement"][s];
      EXPECT_LE(r["final_energy"].get<double>(), r["initial_energy"].get<double>()) << s;
      EXPECT_GE(r["final_energy"].get<double>(), 4.0) << s;
      lowered += r["final_energy"].get<double>() < r["initial_energy"].get<double>();
    }
  }
  EXPECT_GT(lowered, 0) << "the refinement moved some interior";
  // The paper's harmonic interiors; and auto (the default), which keeps them
  // on these tori (no protrusion squeezed below 1e-5).
  for (const std::string interior : {"harmonic", "auto"}) {
    SCOPED_TRACE(interior);
    const nlohmann::json mi = map_with("interior_" + interior, "--interior " + interior);
    ASSERT_FALSE(mi.is_null());
    EXPECT_EQ(mi["options"]["interior"], interior);
    for (const auto& p : mi["half_patches"]) {
      EXPECT_EQ(p["interior"], "harmonic");
      EXPECT_GT(std::min(p["squeeze_a"].get<double>(), p["squeeze_b"].get<double>()), 1e-5);
      EXPECT_FALSE(p.contains("interior_refinement"));
    }
  }
  EXPECT_EQ(m["options"]["interior"], "auto") << "the default";
  // Curve maps through the seams instead of the alignment.
  const nlohmann::json ms = map_with("seams", "--curve-anchor seams");
  ASSERT_FALSE(ms.is_null());
  EXPECT_EQ(ms["options"]["curve_anchor"], "seams");
  ASSERT_EQ(ms["curves"].size(), 3u);
  for (const auto& c : ms["curves"]) EXPECT_FALSE(c["anchors"].empty());
  // Curve maps turned by the pants' flows: recorded, with the seams' twist
  // energy lowered (or kept).
  const nlohmann::json mf = map_with("flows", "--curve-anchor flows");
  ASSERT_FALSE(mf.is_null());
  EXPECT_EQ(mf["options"]["curve_anchor"], "flows");
  EXPECT_LE(mf["curve_flow_energy"]["after"].get<double>(),
            mf["curve_flow_energy"]["before"].get<double>());
  for (const char* d : {"a_to_b", "b_to_a"}) EXPECT_EQ(mf[d]["metrics"]["flipped_triangles"], 0);
  // Seam winding: both surfaces' seam twists are reported; on these alike
  // tubes B's ends sit where A's flows put them (twist errors below 0.1), and
  // `match` finds every seam of the winding A's has.
  EXPECT_EQ(m["options"]["seam_winding"], "free") << "the default";
  for (const char* winding : {"free", "match"}) {
    SCOPED_TRACE(winding);
    const nlohmann::json mw =
        map_with(std::string("winding_") + winding, std::string("--seam-winding ") + winding);
    ASSERT_FALSE(mw.is_null());
    EXPECT_EQ(mw["options"]["seam_winding"], winding);
    ASSERT_EQ(mw["seam_winding"].size(), 2u);  // two pants
    for (const auto& p : mw["seam_winding"])
      for (const auto& seam : p["seams"]) {
        EXPECT_LT(std::abs(seam["twist_error"][0].get<double>()), 0.1) << seam;
        EXPECT_LT(std::abs(seam["twist_error"][1].get<double>()), 0.1) << seam;
        if (std::string(winding) == "match") {
          EXPECT_TRUE(seam["winding_matched"].get<bool>()) << seam;
        }
      }
    EXPECT_LT(mw["seam_twist_error_max"].get<double>(), 0.1);
    for (const char* d : {"a_to_b", "b_to_a"}) EXPECT_EQ(mw[d]["metrics"]["flipped_triangles"], 0);
  }
  // The paper's seams (chosen in each pants' disk flattening), and the
  // default surface seams, each fold-free and recorded. On these mirror
  // symmetric tubes both cut along the mirror plane; on a sheared copy of A
  // the disk's shortest paths and the surface's middle differ.
  EXPECT_EQ(m["options"]["seams"], "surface") << "the default (auto) used the middle seams";
  // The other seam rules by name: plain shortest paths, and auto spelt out.
  for (const char* rule : {"shortest", "auto"}) {
    SCOPED_TRACE(rule);
    const nlohmann::json mr =
        map_with(std::string("seams_") + rule, std::string("--seams ") + rule);
    ASSERT_FALSE(mr.is_null());
    EXPECT_EQ(mr["options"]["seams"], std::string(rule) == "auto" ? "surface" : rule);
    EXPECT_TRUE(mr["notes"].empty()) << "no second try on this easy pair" << mr["notes"];
    for (const char* d : {"a_to_b", "b_to_a"}) {
      EXPECT_EQ(mr[d]["metrics"]["flipped_triangles"], 0) << d;
      EXPECT_LT(mr[d]["round_trip_mean"].get<double>(), 0.01) << d;
    }
  }
  const fs::path sheared = sheared_surface_file(dir, 2, 3000);
  auto map_sheared = [&](const std::string& name, const std::string& options) {
    const fs::path out = dir / name;
    const auto r = run_cli("map -q " + sheared.string() + " " + b.string() + " --out " +
                           out.string() + " " + options);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return r.exit_code == 0 ? read_json(out / "metrics.json") : nlohmann::json();
  };
  const nlohmann::json ms_surface = map_sheared("sheared_surface_seams", "");
  const nlohmann::json mk = map_sheared("sheared_disk_seams", "--seams disk");
  ASSERT_FALSE(mk.is_null() || ms_surface.is_null());
  EXPECT_EQ(mk["options"]["seams"], "disk");
  for (const nlohmann::json* mm : {&mk, &ms_surface})
    for (const char* d : {"a_to_b", "b_to_a"}) {
      EXPECT_EQ((*mm)[d]["metrics"]["flipped_triangles"], 0) << d;
      EXPECT_EQ((*mm)[d]["metrics"]["unmapped_vertices"], 0) << d;
    }
  // Seam lengths 2.47 / 27.79 / 14.70 by the middle, 2.59 / 27.91 / 14.99 by the disk.
  double moved = 0;
  for (std::size_t h = 0; h < mk["half_patches"].size(); ++h)
    for (std::size_t k = 0; k < 6; ++k)
      moved = std::max(moved, std::abs(mk["half_patches"][h]["sides_a"][k].get<double>() -
                                       ms_surface["half_patches"][h]["sides_a"][k].get<double>()));
  EXPECT_GT(moved, 0.01) << "--seams disk cut the pants where the surface seams do";
}

// Table 1's regime (results/map_table1.md): on fat tori with small holes
// (the chunky triple torus of the paper) beam search finds the natural pants
// (the end tori cut around their holes, the middle one by two meridians,
// which a faint symmetry term puts on the mirror plane), whose halves are
// short and wide, and the paper's arc-length layout is inside the paper's
// range (0.043-0.080) on average; on the default slender rings the end tori
// are long strips and it is not. The optimized layout is below arc-length on
// every flattening of both.
TEST(MapCli, FatChainArcLengthLayoutIsInThePapersRange) {
  const fs::path dir = scratch_dir("map_fat_chain");
  auto eps_of = [&](const std::string& name, const std::string& shape, const std::string& options) {
    const fs::path a = dir / (name + "_a.off"), b = dir / (name + "_b.off");
    EXPECT_EQ(
        run_cli("generate --genus 3 --vertices 6000 " + shape + " --out " + a.string()).exit_code,
        0);
    EXPECT_EQ(run_cli("generate --genus 3 --vertices 5580 --bend 45 --taper 0.15 " + shape +
                      " --out " + b.string())
                  .exit_code,
              0);
    const fs::path out = dir / ("out_" + name);
    const auto r = run_cli("map -q " + a.string() + " " + b.string() + " --out " + out.string() +
                           " " + options);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json m = read_json(out / "metrics.json");
    for (const char* d : {"a_to_b", "b_to_a"})
      EXPECT_EQ(m[d]["metrics"]["flipped_triangles"], 0) << name << " " << d;
    EXPECT_EQ(m["half_patches"].size(), 8u) << name;
    double arc = 0, worst = 0;
    int n = 0;
    for (const auto& p : m["half_patches"])
      for (const char* s : {"eps_a", "eps_b"}) {
        EXPECT_LT(p[s]["optimized"].get<double>(), p[s]["arc-length"].get<double>()) << name;
        arc += p[s]["arc-length"].get<double>(), ++n;
        worst = std::max(worst, p[s]["arc-length"].get<double>());
      }
    return std::pair{n ? arc / n : 1.0, worst};
  };
  const auto [fat, fat_worst] = eps_of(
      "fat", "--major-radius 1.8", "--search beam --criterion combined --alpha-m 0 --alpha-s 0.02");
  EXPECT_LT(fat, 0.08);
  EXPECT_LT(fat_worst, 0.12);
  const auto [slender, slender_worst] = eps_of("slender", "", "");
  EXPECT_GT(slender, 1.5 * fat);
  EXPECT_GT(slender_worst, 2 * fat_worst);
}

// The criteria that put cycles where two positions cost about the same: the
// minima rule prefers the concave fillets on both sides of the chain's neck,
// and before the joint search's moves followed surface 0's, two resolutions'
// meridians ended on opposite sides of it (29 flipped triangles, round trip
// 7.5 % of the diagonal). Against a bent, tapered copy B's own shortest
// seams also swapped a tube pants' halves (76 % of it on A, 21 % on B: 59
// flipped triangles) until they followed A's.
TEST(MapCli, EveryCriterionMapsTwoResolutionsFoldFree) {
  const fs::path dir = scratch_dir("map_criteria");
  const fs::path a = generated_surface_file(dir, 2, 1500), b = generated_surface_file(dir, 2, 2500);
  const fs::path bent = bent_surface_file(dir, 2, 2500, 40, 0.1);
  // Genus 3 against a copy bent by 60 degrees: the minima rule's cut loop
  // beside a neck followed its guide only once guides were as strong as the
  // rule's weights vary (136 / 155 flipped before).
  const fs::path a3 = generated_surface_file(dir, 3, 3000);
  const fs::path bent3 = bent_surface_file(dir, 3, 4500, 60, 0.2);
  struct Case {
    std::string criterion;
    fs::path a, b;
  };
  for (const Case& c :
       {Case{"minima", a, b}, Case{"length2", a, b}, Case{"combined", a, b},
        Case{"minima", a, bent}, Case{"length", a, bent}, Case{"minima", a3, bent3}}) {
    SCOPED_TRACE(c.criterion + " onto " + c.b.filename().string());
    const fs::path out = dir / ("out_" + c.criterion + "_" + c.b.stem().string());
    const auto r = run_cli("map -q " + c.a.string() + " " + c.b.string() + " --out " +
                           out.string() + " --criterion " + c.criterion);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json m = expect_map_outputs(out, c.a, c.b);
    EXPECT_TRUE(m["warnings"].empty()) << m["warnings"].dump();
    for (const char* d : {"a_to_b", "b_to_a"}) {
      EXPECT_EQ(m[d]["metrics"]["flipped_triangles"], 0) << d;
      EXPECT_EQ(m[d]["metrics"]["unmapped_vertices"], 0) << d;
      EXPECT_LT(m[d]["round_trip_mean"].get<double>(), 0.005) << d;
    }
  }
}

// When the default map fails (flips, unmapped vertices, a round trip over
// 1 %, an error), `tailor map` runs the consistent stage again with B's other
// loops (traced along A's, or its own) and then A's connecting paths, and
// keeps the best run: with guided paths where tracing fails (genus 6), with
// traced loops where matched loops under a good alignment lie in other
// isotopy classes (--criterion symmetry), with the own loops where a map
// fails outright (genus 8, --arc-guide never). Two pairs that needed a
// second run while the seams were plain shortest paths map on the first.
TEST(MapCli, TracesTheLoopsAgainWhenTheOwnLoopsMapBadly) {
  const fs::path dir = scratch_dir("map_traced_retry");
  // `tailor map A B` (defaults) into DIR/<name>: its metrics, once the
  // outputs, the one note naming what was kept, and a fold-free map with a
  // round trip below 1 % are checked.
  auto expect_kept = [&](const fs::path& a, const fs::path& b, const std::string& name,
                         const std::string& kept, const std::string& options = "") {
    const fs::path out = dir / name;
    const auto r =
        run_cli("map " + a.string() + " " + b.string() + " --out " + out.string() + options);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("running the consistent stage again"), std::string::npos) << r.output;
    const nlohmann::json m = expect_map_outputs(out, a, b);
    if (m.is_null()) return m;
    // The note of the second tries, and after it, where the kept run's map
    // still failed with the middle seams, the note of the shortest seams' try.
    if (m["notes"].empty()) {
      ADD_FAILURE() << "no note of the second tries";
      return m;
    }
    EXPECT_LE(m["notes"].size(), 2u) << m["notes"];
    EXPECT_NE(m["notes"][0].get<std::string>().find("kept: " + kept), std::string::npos)
        << m["notes"];
    if (m["notes"].size() == 2) {
      EXPECT_NE(m["notes"][1].get<std::string>().find("shortest seams (--seams shortest)"),
                std::string::npos)
          << m["notes"];
    }
    for (const char* d : {"a_to_b", "b_to_a"}) {
      EXPECT_EQ(m[d]["metrics"]["flipped_triangles"], 0) << d;
      EXPECT_LT(m[d]["round_trip_mean"].get<double>(), 0.01) << d;
    }
    for (const auto& e : fs::recursive_directory_iterator(out))
      EXPECT_EQ(e.path().string().find(".first"), std::string::npos) << "left over: " << e.path();
    return read_json(out / "correspondence.json")["surfaces"][1];
  };
  // Two pairs that needed a second run while the seams were plain shortest
  // paths (their halves unequal) map on the first now: no note, no backup.
  auto expect_first_run = [&](const fs::path& a, const fs::path& b, const std::string& name) {
    const fs::path out = dir / name;
    const auto r = run_cli("map " + a.string() + " " + b.string() + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(r.output.find("running the consistent stage again"), std::string::npos) << r.output;
    const nlohmann::json m = expect_map_outputs(out, a, b);
    if (m.is_null()) return;
    EXPECT_TRUE(m["notes"].empty()) << m["notes"];
    for (const char* d : {"a_to_b", "b_to_a"}) {
      EXPECT_EQ(m[d]["metrics"]["flipped_triangles"], 0) << d;
      EXPECT_LT(m[d]["round_trip_mean"].get<double>(), 0.01) << d;
    }
  };
  const fs::path a = generated_surface_file(dir, 4, 4000);
  const fs::path b = bent_surface_file(dir, 4, 5000, 90, 0.3);
  expect_first_run(a, b, "out");  // 56 / 0 flipped on the own loops before
  // Genus 6 (6K against 8K vertices, bent and tapered alike): the joint
  // search's cycle matching keeps the corresponding cycles alike, and the
  // first run maps it (1 / 10 flipped on the own loops and paths before it,
  // mapped then by a second run with guided paths).
  const fs::path a6 = generated_surface_file(dir, 6, 6000);
  const fs::path b6 = bent_surface_file(dir, 6, 8000, 90, 0.3);
  expect_first_run(a6, b6, "out6");
  // Under a good alignment too (Chamfer 0.002): with --criterion symmetry two
  // resolutions of one genus-2 chain got matched meridians that pass the
  // neck on opposite sides (226 / 333 flipped, 11 % round trip).
  const fs::path a2 = generated_surface_file(dir, 2, 1500),
                 b2 = generated_surface_file(dir, 2, 2500);
  EXPECT_EQ(expect_kept(a2, b2, "out_symmetry", "B's cut loops traced along A's",
                        " --criterion symmetry")["loops"],
            "transferred");
  // The other way round: a chain of eight tori (3K) against a copy bent by 60
  // degrees (4.5K, Chamfer 0.046) got a traced loop that winds another way
  // (18 / 0 flipped, mapped on the first run now). With --arc-guide never the
  // first map fails (a pants too thin for seams), and the own loops map it.
  const fs::path a8 = generated_surface_file(dir, 8, 3000);
  const fs::path b8 = bent_surface_file(dir, 8, 4500, 60, 0.15);
  expect_first_run(a8, b8, "out8");
  EXPECT_EQ(expect_kept(a8, b8, "out8_never", "B's own cut loops, matched to A's",
                        " --arc-guide never")["loops"],
            "matched");
  // The user's choices stand: neither traced loops nor guided paths, no second run.
  const fs::path never = dir / "never";
  const auto rn = run_cli("map -q " + a.string() + " " + b.string() + " --out " + never.string() +
                          " --loop-transfer never --arc-guide never");
  ASSERT_EQ(rn.exit_code, 0) << rn.output;
  const nlohmann::json mn = read_json(never / "metrics.json");
  EXPECT_TRUE(mn["notes"].empty()) << mn["notes"];
  EXPECT_EQ(read_json(never / "correspondence.json")["surfaces"][1]["loops"], "matched");
}

TEST(MapCli, BadInputsGetOneLineAndNoMapFiles) {
  const fs::path dir = scratch_dir("map_bad");
  const fs::path g2 = generated_surface_file(dir, 2, 1500),
                 g3 = generated_surface_file(dir, 3, 1500);
  const std::string pair = g2.string() + " " + g2.string();
  struct Case {
    std::string args, fragment;
    int exit_code;
  };
  const std::vector<Case> cases = {
      {g2.string(), "two meshes", 2},
      {pair + " --hexagon bogus", "unknown hexagon layout 'bogus'", 2},
      {pair + " --curve-anchor bogus", "unknown curve anchor 'bogus'", 2},
      {pair + " --seams bogus", "--seams must be auto, surface, shortest or disk, not 'bogus'", 2},
      {pair + " --seam-winding twisted", "--seam-winding must be free or match, not 'twisted'", 2},
      {pair + " --interior bogus", "unknown flattening interior 'bogus'", 2},
      {pair + " --smooth-iterations -1", "--smooth-iterations", 2},
      {pair + " --smooth-band -3", "--smooth-band", 2},
      {pair + " --untangle-rounds -1", "--untangle-rounds", 2},
      {pair + " --map-mesh bogus", "--map-mesh must be auto or input", 2},
      {pair + " --surgery auto:99", "auto:N", 2},
      {pair + " --hexagon-iterations -5", "iterations", 2},
      {g2.string() + " " + g3.string(), "different genus", 2},
      {g2.string() + " " + (dir / "missing.off").string(), "missing.off", 1},
  };
  const fs::path out = dir / "out";
  for (const Case& c : cases) {
    for (const char* quiet : {"-q ", ""}) {
      SCOPED_TRACE(quiet + c.args);
      const auto r = run_cli(std::string("map ") + quiet + c.args + " --out " + out.string());
      EXPECT_EQ(r.exit_code, c.exit_code) << r.output;
      // One error line (progress lines before it unless quiet).
      const std::vector<std::string> lines = lines_of(r.output);
      int errors = 0;
      for (const std::string& l : lines) errors += l.starts_with("error: ");
      EXPECT_EQ(errors, 1) << r.output;
      if (*quiet) {
        ASSERT_EQ(lines.size(), 1u) << r.output;
        EXPECT_NE(lines[0].find(c.fragment), std::string::npos) << r.output;
      }
      EXPECT_FALSE(any_map_file(out)) << "no map files for rejected input";
      fs::remove_all(out);
    }
  }
  // Three meshes: the command line parser rejects them.
  const auto three = run_cli("map -q " + pair + " " + g2.string() + " --out " + out.string());
  EXPECT_NE(three.exit_code, 0) << three.output;
  EXPECT_NE(three.output.find("meshes"), std::string::npos) << three.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(MapCli, SurgeryPairMapsEveryVertex) {
  const fs::path dir = scratch_dir("map_surgery");
  const fs::path a = generated_surface_file(dir, 1, 2000), b = generated_surface_file(dir, 1, 3500);
  write_equator_surgery_plan(a, dir / "plan.json");  // two points on the outer equator, a pair
  const mesh::TriangleMesh ma = mesh::load_mesh(a.string());
  const fs::path out = dir / "out";
  const auto r = run_cli("map -q " + a.string() + " " + b.string() + " --out " + out.string() +
                         " --surgery " + (dir / "plan.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The plan's points correspond by order, which decides the alignment of
  // the symmetric tori: the map is fold-free (validated).
  const nlohmann::json m = expect_map_outputs(out, a, b);
  ASSERT_FALSE(m.is_null());
  for (const char* d : {"a_to_b", "b_to_a"}) {
    EXPECT_EQ(m[d]["centres_onto_boundary"], 0) << d << ": hole centres onto hole centres";
    EXPECT_EQ(m[d]["metrics"]["flipped_triangles"], 0) << d;
  }
  const mesh::TriangleMesh mb = mesh::load_mesh(b.string());
  const MapFiles f = map_files(out, a, b);
  const io::H5Reader h5(f.h5.string());
  expect_direction(h5, "a_to_b", ma, mb, mesh::load_mesh(f.a_on_b.string()));
  expect_direction(h5, "b_to_a", mb, ma, mesh::load_mesh(f.b_on_a.string()));
}

TEST(MapCli, AutomaticSurgeryPointsMapTwoTori) {
  // `--surgery auto:2`: two holes at each torus's extremities, matched after
  // alignment; the genus-1 surfaces become decomposable and map fold-free.
  const fs::path dir = scratch_dir("map_auto_surgery");
  const fs::path a = generated_surface_file(dir, 1, 2000), b = generated_surface_file(dir, 1, 3500);
  const fs::path out = dir / "out";
  const auto r = run_cli("map -q " + a.string() + " " + b.string() + " --out " + out.string() +
                         " --surgery auto:2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json m = expect_map_outputs(out, a, b);
  ASSERT_FALSE(m.is_null());
  for (const char* d : {"a_to_b", "b_to_a"}) {
    EXPECT_EQ(m[d]["metrics"]["flipped_triangles"], 0) << d;
    EXPECT_EQ(m[d]["centres_onto_boundary"], 0) << d;
  }
  for (const fs::path& dec : {out / ("0-" + a.stem().string()), out / ("1-" + b.stem().string())})
    EXPECT_EQ(read_json(dec / "decomposition.json")["surgery"]["plan"]["points"].size(), 2u);
}

TEST(MapCli, SharedSurgeryPairsMapEveryVertex) {
  const auto models = shared_models_dir();
  if (!models) GTEST_SKIP() << "../shared/models not found";
  const fs::path dir = scratch_dir("map_shared_surgery");
  // Holes at the extremities (`--surgery auto:N`): fingertips, hooves, head
  // and tail become pants boundaries matched on both surfaces.
  // Fold-free with round trips below 1 % of the diagonal, except cow / horse:
  // with the joint search's cycle matching its cycles are alike (cycle 2 was
  // 3.8 times as long on the cow), symmetric Dirichlet 642 -> 283, but B's
  // seams split one pants unlike A's (issue 27, item 4), and 18 / 0 image
  // triangles stay flipped, round trips 2.2 %: not a bijection yet.
  struct Pair {
    const char *a, *b;
    int points;
    const char* options;
    bool bijective;
  };
  for (const Pair& p :
       {Pair{"hand_868", "hand_4k", 8, "", true}, Pair{"cow", "horse", 6, "", false},
        Pair{"cow", "horse", 6, " --interior harmonic", false},
        Pair{"camel", "horse", 6, "", true}}) {
    SCOPED_TRACE(std::string(p.a) + " / " + p.b + p.options);
    const fs::path a = *models / (std::string(p.a) + ".off");
    const fs::path b = *models / (std::string(p.b) + ".off");
    const fs::path out = dir / (std::string(p.a) + (*p.options ? "_harmonic" : ""));
    const auto r =
        run_cli("map -q " + a.string() + " " + b.string() + " --out " + out.string() +
                " --surgery auto:" + std::to_string(p.points) + " --max-steps 10" + p.options);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // validate refuses a map with flipped image triangles.
    const nlohmann::json m = expect_map_outputs(out, a, b, p.bijective);
    ASSERT_FALSE(m.is_null());
    // Every vertex is mapped, every hole centre onto its hole's centre, and
    // (where the pants correspond) no image triangle is flipped.
    for (const char* d : {"a_to_b", "b_to_a"}) {
      SCOPED_TRACE(d);
      EXPECT_EQ(m[d]["metrics"]["unmapped_vertices"], 0);
      EXPECT_EQ(m[d]["centres_onto_boundary"], 0);
      if (p.bijective) {
        EXPECT_EQ(m[d]["metrics"]["flipped_triangles"], 0);
        EXPECT_LT(m[d]["round_trip_mean"].get<double>(), 0.01);
      }
      std::printf("[ info     ] %s / %s%s %s: %d flipped, round trip %.4f\n", p.a, p.b, p.options,
                  d, m[d]["metrics"]["flipped_triangles"].get<int>(),
                  m[d]["round_trip_mean"].get<double>());
    }
    // Where the harmonic interiors squeeze a protrusion (the cow's legs),
    // auto refines every half-patch; harmonic keeps them and says so, naming
    // the option that spreads it.
    double squeeze = 1;
    for (const auto& h : m["half_patches"])
      squeeze = std::min({squeeze, h["squeeze_a"].get<double>(), h["squeeze_b"].get<double>()});
    const bool harmonic = std::string(p.options).find("--interior harmonic") != std::string::npos;
    if (std::string(p.a) == "cow") {
      EXPECT_LT(squeeze, 1e-5);
    }
    for (const auto& h : m["half_patches"])
      EXPECT_EQ(h["interior"], !harmonic && squeeze < 1e-5 ? "symmetric-dirichlet" : "harmonic");
    bool warned = false;
    for (const auto& w : m["warnings"])
      warned = warned ||
               w.get<std::string>().find("--interior symmetric-dirichlet") != std::string::npos;
    EXPECT_EQ(warned, harmonic && squeeze < 1e-5) << "smallest squeeze " << squeeze;
  }
}

TEST(MapCli, SharedSameGenusPairsMapFoldFree) {
  // The consistent test list's same-genus pairs (fertility has its own
  // test): fold-free both ways and validated; round trips below 1 % of the
  // diagonal, 3holes / genus3 on its second tries (docs/mapping.md, step 12).
  const auto models = shared_models_dir();
  if (!models) GTEST_SKIP() << "../shared/models not found";
  const fs::path dir = scratch_dir("map_shared_pairs");
  struct Pair {
    const char *a, *b;
    double round_trip_below;
  };
  for (const Pair& p : {Pair{"eight", "eight_5k", 0.01}, Pair{"anchor", "anchor_dense", 0.01},
                        Pair{"double_torus", "double_torus_coarse", 0.01},
                        Pair{"genus3", "3torus", 0.01}, Pair{"3holes", "genus3", 0.01}}) {
    SCOPED_TRACE(std::string(p.a) + " / " + p.b);
    const fs::path a = *models / (std::string(p.a) + ".off");
    const fs::path b = *models / (std::string(p.b) + ".off");
    const fs::path out = dir / p.a;
    const auto r = run_cli("map -q " + a.string() + " " + b.string() + " --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json m = expect_map_outputs(out, a, b);
    ASSERT_FALSE(m.is_null());
    for (const char* d : {"a_to_b", "b_to_a"}) {
      SCOPED_TRACE(d);
      EXPECT_EQ(m[d]["metrics"]["flipped_triangles"], 0);
      EXPECT_LT(m[d]["round_trip_mean"].get<double>(), p.round_trip_below);
    }
    if (std::string(p.a) == "3holes") {
      // Its own loops map above 1 %: the second tries keep traced loops
      // (0.49 / 0.31 %; before the cycle matching, with B's cost weighted
      // twice too).
      ASSERT_GE(m["notes"].size(), 1u) << m["notes"];
      EXPECT_NE(m["notes"][0].get<std::string>().find("kept: B's cut loops traced along A's"),
                std::string::npos)
          << m["notes"];
    }
    if (std::string(p.a) == "genus3") {
      // The cycle matching keeps cycle 5 alike (3.1 times as long on A
      // before): symmetric Dirichlet 6538 -> 42, coverage 1.66 -> 1.06.
      for (const char* d : {"a_to_b", "b_to_a"}) {
        EXPECT_LT(m[d]["metrics"]["symmetric_dirichlet"].get<double>(), 100) << d;
        EXPECT_NEAR(m[d]["metrics"]["coverage"].get<double>(), 1, 0.1) << d;
      }
    }
  }
}

TEST(MapCli, SharedFertilityPairMapsFoldFree) {
  const auto models = shared_models_dir();
  if (!models) GTEST_SKIP() << "../shared/models not found";
  const fs::path dir = scratch_dir("map_fertility");
  const fs::path a = *models / "fertility.off", b = *models / "fertility_10k.off";
  const fs::path out = dir / "out";
  const auto r = run_cli("map -q " + a.string() + " " + b.string() + " --out " + out.string() +
                         " --search none");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json m = expect_map_outputs(out, a, b);
  ASSERT_FALSE(m.is_null());
  for (const char* d : {"a_to_b", "b_to_a"}) {
    SCOPED_TRACE(d);
    EXPECT_EQ(m[d]["metrics"]["flipped_triangles"], 0);
    EXPECT_EQ(m[d]["metrics"]["unmapped_vertices"], 0);
  }
}

}  // namespace
}  // namespace tailor::testing
