// Tests of the sparse wall refinement (flips onto few splits) and of the
// surfaces whose nested cycles used to make refinement explode: many
// boundaries, high genus (elephant_holes from ../shared/models and CGAL's
// cheese.off from Debian's libcgal-demo, each skipped when absent).
#include <cstdlib>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "criteria/builtin.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/initial_decomposition.h"
#include "framework/pd/validate.h"
#include "framework/pd/wall_refinement.h"
#include "framework/topology/topology.h"
#include "pd/pd_test_support.h"
#include "test_support.h"

namespace tailor::pd {
namespace {

// A strip one triangle wide: every vertex is on the boundary, so every
// interior edge joins two walls; the strip between two cycles side by side.
mesh::TriangleMesh strip(int cells) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i <= cells; ++i) {
    p.emplace_back(i * 1.0, 0.0, 0.0);
    p.emplace_back(i * 1.0, 0.3, 0.0);
  }
  std::vector<std::array<Index, 3>> t;
  for (int i = 0; i < cells; ++i) {
    const Index a = 2 * i, b = 2 * i + 1, c = 2 * i + 2, d = 2 * i + 3;
    t.push_back({a, c, d});
    t.push_back({a, d, b});
  }
  return mesh::TriangleMesh(std::move(p), std::move(t));
}

int wall_wall_edges(const mesh::TriangleMesh& m) {
  int n = 0;
  for (Index h = 0; h < m.n_halfedges(); ++h) {
    const Index o = m.opposite(h);
    if (o != mesh::kInvalid && o > h && m.is_boundary_vertex(m.tail(h)) &&
        m.is_boundary_vertex(m.head(h)))
      ++n;
  }
  return n;
}

TEST(WallRefinement, AStripGetsFewSplitsAndNoWallWallEdge) {
  criteria::LengthCriterion length;
  const int cells = 60;
  LayeredMesh lm(strip(cells), &length);
  lm.push_cut({});
  const int before = wall_wall_edges(lm.top());
  ASSERT_EQ(before, 2 * cells - 1);
  const int splits = refine_walls_sparse(lm, std::vector<int>(lm.top().n_faces(), 0), 0);
  EXPECT_EQ(wall_wall_edges(lm.top()), 0);
  EXPECT_EQ(wall_wall_edges(lm.base()), 0);
  EXPECT_GT(lm.flips(), 0);
  // Splitting every wall-wall edge would add 2 * cells - 1 vertices (a row
  // as dense as both walls together); the new row keeps the walls' spacing.
  EXPECT_LE(splits, cells + 1) << "splits";
  EXPECT_GE(splits, cells / 4) << "splits";
  // Still a disk, both levels alike, every triangle facing up.
  const topology::Topology t = topology::compute_topology(lm.base());
  EXPECT_EQ(t.euler_characteristic, 1);
  EXPECT_EQ(lm.base().triangles().size(), lm.top().triangles().size());
  for (const auto& f : lm.base().triangles()) {
    const Eigen::Vector3d n = (lm.base().position(f[1]) - lm.base().position(f[0]))
                                  .cross(lm.base().position(f[2]) - lm.base().position(f[0]));
    EXPECT_GT(n.z(), 0);
  }
}

TEST(WallRefinement, OnlyTheGivenComponentChanges) {
  criteria::LengthCriterion length;
  LayeredMesh lm(strip(20), &length);
  lm.push_cut({});
  const int splits = refine_walls_sparse(lm, std::vector<int>(lm.top().n_faces(), 1), 0);
  EXPECT_EQ(splits, 0);
  EXPECT_EQ(lm.flips(), 0);
  EXPECT_EQ(wall_wall_edges(lm.top()), 2 * 20 - 1);
}

void expect_decomposes_compactly(const mesh::TriangleMesh& m, Index max_vertices) {
  criteria::LengthCriterion length;
  const Decomposition dec = initial_decomposition(m, length);
  const mesh::TriangleMesh refined(dec.positions.to_vector(), dec.triangles.to_vector());
  const ValidationReport r = validate_decomposition(refined, dec.cycles, &dec.pants);
  EXPECT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.n_patches, topology::compute_topology(m).type.n_pants());
  EXPECT_LE(refined.n_vertices(), max_vertices)
      << "refinement grew " << m.n_vertices() << " vertices to " << refined.n_vertices();
}

TEST(WallRefinement, ManySmallHolesStayCompact) {
  // 80 holes of one face each on a genus-2 surface: nested merge cycles.
  const mesh::TriangleMesh m = testing::with_holes(testing::generated_surface(2, 6000), 80);
  ASSERT_EQ(topology::compute_topology(m).type.boundaries, 80);
  expect_decomposes_compactly(m, 2 * m.n_vertices());
}

TEST(WallRefinement, ElephantWithHoles) {
  const auto dir = testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  // 2.8K vertices, 106 boundaries: 53K vertices with a split per wall-wall edge.
  expect_decomposes_compactly(mesh::load_mesh((*dir / "elephant_holes.off").string()), 15000);
}

TEST(WallRefinement, CgalCheeseOfGenus133) {
  const std::filesystem::path tarball = "/usr/share/doc/libcgal-dev/data.tar.gz";
  if (!std::filesystem::exists(tarball)) GTEST_SKIP() << "libcgal-demo is not installed";
  const std::filesystem::path dir = testing::scratch_dir("cgal_cheese");
  const std::string cmd = "tar -xzf " + tarball.string() + " -C " + dir.string() +
                          " data/meshes/cheese.off 2>/dev/null";
  const std::filesystem::path cheese = dir / "data/meshes/cheese.off";
  if (std::system(cmd.c_str()) != 0 || !std::filesystem::exists(cheese))
    GTEST_SKIP() << "cheese.off is not in " << tarball;
  const mesh::TriangleMesh m = mesh::load_mesh(cheese.string());
  ASSERT_EQ(topology::compute_topology(m).type.genus, 133);
  // 8.6K vertices; 314K with a split per wall-wall edge.
  expect_decomposes_compactly(m, 50000);
}

}  // namespace
}  // namespace tailor::pd
