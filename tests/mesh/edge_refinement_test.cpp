// Tests of longest-edge bisection (framework/mesh/edge_refinement.h): the
// refined mesh is the same surface with the input's vertices first, every
// interior edge within the bound, deterministic, and within the vertex limit.
#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "framework/consistent/surgery.h"
#include "framework/mesh/edge_refinement.h"
#include "framework/mesh/mesh_check.h"
#include "framework/topology/topology.h"
#include "pd/pd_test_support.h"
#include "test_support.h"

namespace tailor::mesh {
namespace {

double area(const TriangleMesh& m) {
  double a = 0;
  for (Index f = 0; f < m.n_faces(); ++f) {
    const auto& t = m.triangle(f);
    a += 0.5 *
         (m.position(t[1]) - m.position(t[0])).cross(m.position(t[2]) - m.position(t[0])).norm();
  }
  return a;
}

double longest_interior_edge(const TriangleMesh& m) {
  double l = 0;
  for (Index h = 0; h < m.n_halfedges(); ++h)
    if (m.opposite(h) != kInvalid)
      l = std::max(l, (m.position(m.head(h)) - m.position(m.tail(h))).norm());
  return l;
}

TEST(EdgeRefinement, SplitsEveryLongEdgeAndKeepsTheSurface) {
  const TriangleMesh input = testing::generated_surface(2, 1000);
  TriangleMesh m = input;
  const double bound = 0.4 * mean_edge_length(input);
  const EdgeRefinementStats st = split_long_edges(m, bound, 1 << 24);
  EXPECT_GT(st.splits, 0);
  EXPECT_FALSE(st.hit_vertex_limit);
  EXPECT_EQ(m.n_vertices(), input.n_vertices() + st.splits);
  EXPECT_LE(longest_interior_edge(m), bound);
  EXPECT_DOUBLE_EQ(st.max_edge_after, longest_interior_edge(m));
  EXPECT_GT(st.max_edge_before, bound);
  for (Index v = 0; v < input.n_vertices(); ++v) ASSERT_EQ(m.position(v), input.position(v));
  EXPECT_NEAR(area(m), area(input), 1e-9 * area(input));
  const auto before = topology::compute_topology(input).type;
  const auto after = topology::compute_topology(m).type;
  EXPECT_EQ(after.genus, before.genus);
  EXPECT_EQ(after.boundaries, before.boundaries);
  // Deterministic.
  TriangleMesh again = input;
  split_long_edges(again, bound, 1 << 24);
  EXPECT_EQ(again.triangles(), m.triangles());
  EXPECT_EQ(again.positions(), m.positions());
}

TEST(EdgeRefinement, KeepsBoundaryEdgesAndStopsAtTheVertexLimit) {
  const TriangleMesh input = testing::with_holes(testing::generated_surface(1, 1000), 3);
  TriangleMesh m = input;
  const Index limit = input.n_vertices() + 50;
  const EdgeRefinementStats st = split_long_edges(m, 0.1 * mean_edge_length(input), limit);
  EXPECT_TRUE(st.hit_vertex_limit);
  EXPECT_EQ(m.n_vertices(), limit);
  EXPECT_EQ(topology::compute_topology(m).type.boundaries, 3);
  // A mesh already fine enough is left as it is.
  TriangleMesh fine = input;
  EXPECT_EQ(split_long_edges(fine, 10 * longest_interior_edge(input), 1 << 24).splits, 0);
  EXPECT_EQ(fine.triangles(), input.triangles());
}

TEST(EdgeRefinement, EndsBesideFacesWithCollinearCorners) {
  // hand_868's flat wrist cap is fan-triangulated with collinear corners;
  // with a surgery hole there, the bisection used to split one such face's
  // edges for ever, putting new vertices onto two points of its line in turn
  // (60K vertices, the limit). Those faces' edges are left now.
  const auto dir = testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  const TriangleMesh input = load_mesh((*dir / "hand_868.off").string());
  consistent::SurgeryPlan plan;
  plan.points = {{.vertex = 860}, {.vertex = 417}};
  plan.pairs = {{0, 1}};
  TriangleMesh m = consistent::apply_surgery(input, plan).mesh;
  const double before = area(m), bound = 0.5 * mean_edge_length(m);
  const EdgeRefinementStats st = split_long_edges(m, bound, 60000);
  EXPECT_FALSE(st.hit_vertex_limit);
  EXPECT_LT(m.n_vertices(), 10000);
  EXPECT_NEAR(area(m), before, 1e-9 * before);
}

}  // namespace
}  // namespace tailor::mesh
