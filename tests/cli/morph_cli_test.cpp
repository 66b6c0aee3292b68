// End-to-end `tailor morph`, `tailor map --from` and `tailor validate` of
// maps: frames move the source onto its images (first frame = source, last
// = images) in both directions; per-vertex colours and UVs of a PLY source
// reach the target through the reverse map (a copy of the source gets its
// own colours back); --from re-maps an earlier run's decompositions with
// another layout (--hexagon-sides straight) and gives the same flip-free
// map; validate rejects a tampered map file; bad morph input gets one line.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "framework/io/hdf5_file.h"
#include "framework/io/read_mesh.h"
#include "framework/io/write_mesh.h"
#include "framework/mesh/mesh_check.h"
#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

// A generated genus-2 surface, and a copy as PLY with colours and UVs from
// its positions.
struct Inputs {
  fs::path plain, coloured;
};

Inputs make_inputs(const fs::path& dir) {
  Inputs in{dir / "a.off", dir / "a_coloured.ply"};
  const auto r = run_cli("generate --genus 2 --vertices 3000 --out " + in.plain.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const mesh::TriangleMesh m = mesh::load_mesh(in.plain.string());
  Eigen::Vector3d lo = m.position(0), hi = m.position(0);
  for (const auto& p : m.positions()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  io::PlyVertexAttributes attrs;
  attrs.names = {"red", "green", "blue", "u", "v"};
  attrs.values.assign(5, std::vector<double>(m.n_vertices()));
  for (mesh::Index v = 0; v < m.n_vertices(); ++v) {
    const Eigen::Vector3d t = (m.position(v) - lo).cwiseQuotient(hi - lo);
    for (int k = 0; k < 3; ++k) attrs.values[k][v] = 255 * t[k];
    attrs.values[3][v] = t.x();
    attrs.values[4][v] = t.y();
  }
  io::write_ply(in.coloured.string(), m.positions(), m.triangles(), nullptr, nullptr, true, &attrs);
  return in;
}

TEST(MorphCli, FramesTextureTransferFromAndValidate) {
  const fs::path dir = scratch_dir("morph_cli");
  const Inputs in = make_inputs(dir);
  const fs::path b = dir / "b.off";
  ASSERT_EQ(run_cli("generate --genus 2 --vertices 4000 --out " + b.string()).exit_code, 0);
  // The coloured source onto a copy of itself: texture transfer must give
  // every vertex its own colour back.
  const fs::path same = dir / "same";
  const auto r0 = run_cli("map -q " + in.coloured.string() + " " + in.plain.string() + " --out " +
                          same.string() + " --search none");
  ASSERT_EQ(r0.exit_code, 0) << r0.output;
  const fs::path frames0 = dir / "frames_same";
  const auto m0 = run_cli("morph -q " + same.string() + " --frames 3 --out " + frames0.string());
  ASSERT_EQ(m0.exit_code, 0) << m0.output;
  const nlohmann::json j0 = read_json(frames0 / "morph.json");
  ASSERT_TRUE(j0["textured"].is_string()) << j0.dump();
  const mesh::PolygonSoup textured =
      io::read_mesh((frames0 / j0["textured"].get<std::string>()).string());
  const mesh::PolygonSoup original = io::read_mesh(in.coloured.string());
  ASSERT_EQ(textured.vertex_property_names, original.vertex_property_names);
  for (std::size_t k = 0; k < original.vertex_properties.size(); ++k) {
    ASSERT_EQ(textured.vertex_properties[k].size(), original.vertex_properties[k].size());
    double worst = 0;
    for (std::size_t v = 0; v < original.vertex_properties[k].size(); ++v)
      worst = std::max(
          worst, std::abs(textured.vertex_properties[k][v] - original.vertex_properties[k][v]));
    // Colours are bytes (rounding), UVs floats.
    EXPECT_LE(worst, k < 3 ? 1.0 : 1e-4) << original.vertex_property_names[k];
  }

  // A real pair: frames run from the source to its images, both directions.
  const fs::path pair = dir / "pair";
  const auto r1 =
      run_cli("map -q " + in.coloured.string() + " " + b.string() + " --out " + pair.string());
  ASSERT_EQ(r1.exit_code, 0) << r1.output;
  for (const std::string& direction : std::vector<std::string>{"a-to-b", "b-to-a"}) {
    SCOPED_TRACE(direction);
    const fs::path frames = dir / ("frames_" + direction);
    const auto m = run_cli("morph -q " + pair.string() + " --frames 4 --direction " + direction +
                           " --out " + frames.string());
    ASSERT_EQ(m.exit_code, 0) << m.output;
    const mesh::TriangleMesh source =
        mesh::load_mesh(direction == "a-to-b" ? in.coloured.string() : b.string());
    const mesh::TriangleMesh first = mesh::load_mesh((frames / "frame_0000.ply").string());
    const mesh::TriangleMesh last = mesh::load_mesh((frames / "frame_0003.ply").string());
    ASSERT_EQ(first.n_vertices(), source.n_vertices());
    ASSERT_EQ(last.n_vertices(), source.n_vertices());
    EXPECT_EQ(first.triangles(), source.triangles());
    double moved = 0;
    for (mesh::Index v = 0; v < source.n_vertices(); ++v) {
      EXPECT_LT((first.position(v) - source.position(v)).norm(), 1e-9);
      moved = std::max(moved, (last.position(v) - source.position(v)).norm());
    }
    EXPECT_GT(moved, 0);  // the last frame is on the other surface
    const nlohmann::json j = read_json(frames / "morph.json");
    // Only the coloured PLY carries attributes: a-to-b transfers them, b-to-a has none.
    EXPECT_EQ(j["textured"].is_string(), direction == "a-to-b") << j.dump();
  }

  // --from: the same decompositions mapped again with straight sides.
  const fs::path again = dir / "again";
  const auto r2 = run_cli("map -q --from " + pair.string() + " --out " + again.string() +
                          " --hexagon-sides straight");
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  const nlohmann::json m1 = read_json(pair / "metrics.json"),
                       m2 = read_json(again / "metrics.json");
  EXPECT_EQ(m2["options"]["hexagon_sides"], "straight");
  EXPECT_EQ(m1["half_patches"].size(), m2["half_patches"].size());
  for (const char* d : {"a_to_b", "b_to_a"}) {
    EXPECT_EQ(m2[d]["metrics"]["unmapped_vertices"], 0);
    EXPECT_EQ(m2[d]["metrics"]["flipped_triangles"], 0) << d;
  }
  const std::string h5 = (again / m2["files"]["map"].get<std::string>()).string();
  EXPECT_EQ(run_cli("validate -q " + h5).exit_code, 0);
  EXPECT_EQ(run_cli("validate -q " + pair.string()).exit_code, 0);

  // A tampered map: another mesh B with the same vertex count but moved
  // vertices makes the stored positions disagree.
  const mesh::TriangleMesh mb = mesh::load_mesh(b.string());
  std::vector<Eigen::Vector3d> moved_positions = mb.positions();
  for (auto& p : moved_positions) p *= 1.5;
  io::write_off(b.string(), moved_positions, mb.triangles());
  const auto bad = run_cli("validate " + h5);
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("invalid"), std::string::npos) << bad.output;

  // Bad morph input: one line, non-zero exit.
  for (const std::string& args :
       {"morph " + dir.string() + " --out " + (dir / "x").string(),
        "morph " + pair.string() + " --frames 1 --out " + (dir / "x").string(),
        "morph " + pair.string() + " --direction sideways --out " + (dir / "x").string()}) {
    SCOPED_TRACE(args);
    const auto r = run_cli(args);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.output.find("error:"), std::string::npos) << r.output;
  }
}

TEST(MorphCli, ACoarseSurfaceIsMappedAtItsRefinedResolution) {
  // A (3000 vertices) is over twice as coarse as B (16000): the consistent
  // stage refines it, and by default the map carries the refined mesh (the
  // input's vertices first), written next to the map; `--map-mesh input`
  // maps the input's vertices only.
  const fs::path dir = scratch_dir("morph_refined");
  const Inputs in = make_inputs(dir);
  const fs::path b = dir / "b_fine.off";
  ASSERT_EQ(run_cli("generate --genus 2 --vertices 16000 --out " + b.string()).exit_code, 0);
  const mesh::TriangleMesh input = mesh::load_mesh(in.coloured.string());
  const mesh::TriangleMesh fine = mesh::load_mesh(b.string());
  const fs::path out = dir / "map";
  const auto r = run_cli("map -q " + in.coloured.string() + " " + b.string() + " --out " +
                         out.string() + " --search none");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json m = read_json(out / "metrics.json");
  const auto& sa = m["surfaces"]["a"];
  ASSERT_TRUE(sa["refined"].get<bool>()) << sa.dump();
  EXPECT_FALSE(m["surfaces"]["b"]["refined"].get<bool>());
  EXPECT_EQ(sa["input_vertices"], input.n_vertices());
  const fs::path refined_file = out / "a_coloured_refined.off";
  EXPECT_EQ(fs::path(sa["mesh"].get<std::string>()), fs::absolute(refined_file));
  const mesh::TriangleMesh refined = mesh::load_mesh(refined_file.string());
  EXPECT_EQ(sa["vertices"], refined.n_vertices());
  EXPECT_GT(refined.n_vertices(), 3 * input.n_vertices() / 2);
  for (mesh::Index v = 0; v < input.n_vertices(); ++v)
    ASSERT_LT((refined.position(v) - input.position(v)).norm(), 1e-12) << "input vertex " << v;
  for (const char* d : {"a_to_b", "b_to_a"}) {
    EXPECT_EQ(m[d]["metrics"]["flipped_triangles"], 0) << d;
    EXPECT_EQ(m[d]["metrics"]["unmapped_vertices"], 0) << d;
  }
  const io::H5Reader h5((out / m["files"]["map"].get<std::string>()).string());
  std::size_t rows = 0, cols = 0;
  h5.read_f64("a_to_b/position", &rows, &cols);
  EXPECT_EQ(rows, static_cast<std::size_t>(refined.n_vertices()));
  EXPECT_EQ(run_cli("validate -q " + out.string()).exit_code, 0);

  // Morph frames of the refined mesh; the colours and UVs reach B through
  // the refined mesh (its added vertices take them from the input's faces).
  // The chains are alike and symmetric: B's UV u is about its own normalized
  // x, or 1 - that if the map turned the chain around.
  const fs::path frames = dir / "frames";
  const auto mo = run_cli("morph -q " + out.string() + " --frames 2 --out " + frames.string());
  ASSERT_EQ(mo.exit_code, 0) << mo.output;
  EXPECT_EQ(mesh::load_mesh((frames / "frame_0001.ply").string()).n_vertices(),
            refined.n_vertices());
  const nlohmann::json j = read_json(frames / "morph.json");
  ASSERT_TRUE(j["textured"].is_string()) << j.dump();
  const mesh::PolygonSoup textured =
      io::read_mesh((frames / j["textured"].get<std::string>()).string());
  ASSERT_EQ(textured.vertex_properties.size(), 5u);
  ASSERT_EQ(textured.vertex_properties[3].size(), static_cast<std::size_t>(fine.n_vertices()));
  Eigen::Vector3d lo = fine.position(0), hi = fine.position(0);
  for (const auto& p : fine.positions()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  double same = 0, turned = 0;
  for (mesh::Index w = 0; w < fine.n_vertices(); ++w) {
    const double x = (fine.position(w).x() - lo.x()) / (hi.x() - lo.x());
    same += std::abs(textured.vertex_properties[3][w] - x);
    turned += std::abs(textured.vertex_properties[3][w] - (1 - x));
  }
  EXPECT_LT(std::min(same, turned) / fine.n_vertices(), 0.05);

  // --from the folder into another: the refinement is read back (the refined
  // mesh is mapped again), and the map-only folder validates.
  const fs::path again = dir / "map_again";
  const auto ra = run_cli("map -q --from " + out.string() + " --out " + again.string());
  ASSERT_EQ(ra.exit_code, 0) << ra.output;
  const nlohmann::json ma = read_json(again / "metrics.json");
  EXPECT_TRUE(ma["surfaces"]["a"]["refined"].get<bool>());
  EXPECT_EQ(ma["surfaces"]["a"]["vertices"], refined.n_vertices());
  const auto va = run_cli("validate " + again.string());
  EXPECT_EQ(va.exit_code, 0) << va.output;

  // The input's vertices only.
  const fs::path plain = dir / "map_input";
  const auto ri =
      run_cli("map -q --from " + out.string() + " --out " + plain.string() + " --map-mesh input");
  ASSERT_EQ(ri.exit_code, 0) << ri.output;
  const nlohmann::json mi = read_json(plain / "metrics.json");
  EXPECT_FALSE(mi["surfaces"]["a"]["refined"].get<bool>());
  EXPECT_EQ(mi["surfaces"]["a"]["vertices"], input.n_vertices());
  EXPECT_FALSE(fs::exists(plain / "a_coloured_refined.off"));
  const io::H5Reader hi5((plain / mi["files"]["map"].get<std::string>()).string());
  hi5.read_f64("a_to_b/position", &rows, &cols);
  EXPECT_EQ(rows, static_cast<std::size_t>(input.n_vertices()));
}

}  // namespace
}  // namespace tailor::testing
