// Tests of the initial pants decomposition on generated surfaces of every
// (g, b) type: the result validates independently, the PD-graph is
// consistent, all pairings work, and unusable surfaces are rejected.
#include <gtest/gtest.h>

#include "criteria/builtin.h"
#include "framework/core/error.h"
#include "framework/pd/initial_decomposition.h"
#include "framework/pd/pd_graph.h"
#include "framework/pd/validate.h"
#include "pd/pd_test_support.h"

namespace tailor::pd {
namespace {

using testing::generated_surface;
using testing::with_holes;

void expect_valid(const mesh::TriangleMesh& m, const InitialDecompositionOptions& options = {}) {
  criteria::LengthCriterion length;
  const Decomposition dec = initial_decomposition(m, length, options);
  const int g = dec.genus, b = dec.boundaries;
  ASSERT_EQ(static_cast<int>(dec.cycles.size()), 3 * g + b - 3);
  ASSERT_EQ(static_cast<int>(dec.pants.size()), 2 * g + b - 2);
  const mesh::TriangleMesh refined(dec.positions.to_vector(), dec.triangles.to_vector());
  // Input vertex ids never change: the input positions are a prefix.
  ASSERT_GE(refined.n_vertices(), m.n_vertices());
  for (Index v = 0; v < m.n_vertices(); v += 97) EXPECT_EQ(refined.position(v), m.position(v));
  const ValidationReport r = validate_decomposition(refined, dec.cycles, &dec.pants);
  EXPECT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.face_patch.size(), dec.face_patch.size());
  const PdGraph graph = build_pd_graph(dec.pants, static_cast<int>(dec.cycles.size()), b);
  EXPECT_EQ(graph.edges.size(), dec.cycles.size());
  // Costs are positive and add up.
  double total = 0;
  for (double c : dec.cycle_costs) {
    EXPECT_GT(c, 0);
    total += c;
  }
  EXPECT_NEAR(total, dec.total_cost, 1e-9 * total);
}

class GeneratedGenus : public ::testing::TestWithParam<int> {};

TEST_P(GeneratedGenus, DecomposesAndValidates) {
  const int g = GetParam();
  expect_valid(generated_surface(g, 2000 + 400 * g));
}

INSTANTIATE_TEST_SUITE_P(InitialDecomposition, GeneratedGenus,
                         ::testing::Values(2, 3, 4, 5, 6, 8, 10, 13, 16, 20, 24));

TEST(InitialDecomposition, SurfacesWithBoundaries) {
  // (0,3), (0,5), (1,1), (1,2), (2,1), (3,4)
  expect_valid(with_holes(testing::sphere(3), 3));
  expect_valid(with_holes(testing::sphere(3), 5));
  expect_valid(with_holes(generated_surface(1, 2000), 1));
  expect_valid(with_holes(generated_surface(1, 2000), 2));
  expect_valid(with_holes(generated_surface(2, 3000), 1));
  expect_valid(with_holes(generated_surface(3, 4000), 4));
}

TEST(InitialDecomposition, ThreeHoledSphereIsItsOwnPants) {
  criteria::LengthCriterion length;
  const Decomposition dec = initial_decomposition(with_holes(testing::sphere(2), 3), length);
  EXPECT_EQ(dec.cycles.size(), 0u);
  ASSERT_EQ(dec.pants.size(), 1u);
  for (const auto& s : dec.pants[0].slots) EXPECT_FALSE(s.is_cycle());
}

TEST(InitialDecomposition, OneHoledTorusHasOneSelfLoop) {
  criteria::LengthCriterion length;
  const Decomposition dec =
      initial_decomposition(with_holes(generated_surface(1, 2000), 1), length);
  ASSERT_EQ(dec.cycles.size(), 1u);
  const PdGraph graph = build_pd_graph(dec.pants, 1, 1);
  EXPECT_EQ(graph.n_self_loops(), 1);
}

TEST(InitialDecomposition, AllPairingsAndKernels) {
  const mesh::TriangleMesh m = generated_surface(4, 3000);
  for (Pairing p : {Pairing::Order, Pairing::Nearest, Pairing::Cheapest})
    for (KernelKind k : {KernelKind::Fast, KernelKind::Reference}) {
      SCOPED_TRACE(::testing::Message()
                   << "pairing " << static_cast<int>(p) << " kernel " << kernel_name(k));
      expect_valid(m, {.kernel = k, .pairing = p});
    }
}

TEST(InitialDecomposition, CheapestPairingIsNoWorseThanOrderOnTheFirstStep) {
  // The cheapest pairing picks the cheapest new cycle at every step, so its
  // first new cycle costs no more than the fixed order's first one.
  const mesh::TriangleMesh m = generated_surface(3, 3000);
  criteria::LengthCriterion length;
  const Decomposition order = initial_decomposition(m, length, {.pairing = Pairing::Order});
  const Decomposition cheapest =
      initial_decomposition(m, length, {.pairing = Pairing::Cheapest, .pairing_candidates = 0});
  EXPECT_LE(cheapest.cycle_costs[3], order.cycle_costs[3] * (1 + 1e-12));
}

TEST(InitialDecomposition, RejectsSurfacesWithoutDecomposition) {
  criteria::LengthCriterion length;
  auto message_for = [&](const mesh::TriangleMesh& m) {
    try {
      initial_decomposition(m, length);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message_for(testing::sphere(2)).find("sphere"), std::string::npos);
  EXPECT_NE(message_for(with_holes(testing::sphere(2), 1)).find("disk"), std::string::npos);
  EXPECT_NE(message_for(with_holes(testing::sphere(2), 2)).find("annulus"), std::string::npos);
  EXPECT_NE(message_for(generated_surface(1, 1500)).find("torus"), std::string::npos);
}

TEST(InitialDecomposition, GivenLoopsAreUsedAndChecked) {
  const mesh::TriangleMesh m = generated_surface(2, 2500);
  criteria::LengthCriterion length;
  const Decomposition first = initial_decomposition(m, length);
  // The first g cycles are the cut system; feed them back.
  std::vector<std::vector<Index>> loops(first.cycles.begin(), first.cycles.begin() + 2);
  const mesh::TriangleMesh refined(first.positions.to_vector(), first.triangles.to_vector());
  const Decomposition again = initial_decomposition(refined, length, {.given_loops = loops});
  EXPECT_EQ(again.cycles[0], loops[0]);
  EXPECT_EQ(again.cycles[1], loops[1]);
  EXPECT_TRUE(validate_decomposition(
                  mesh::TriangleMesh(again.positions.to_vector(), again.triangles.to_vector()),
                  again.cycles)
                  .valid);

  auto error_for = [&](std::vector<std::vector<Index>> given) {
    try {
      initial_decomposition(refined, length, {.given_loops = given});
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_for({loops[0]}).find("exactly 2"), std::string::npos);
  EXPECT_NE(error_for({loops[0], loops[0]}).find("not disjoint"), std::string::npos);
  std::vector<Index> repeated = loops[1];
  repeated.push_back(repeated[1]);
  EXPECT_NE(error_for({loops[0], repeated}).find("not simple"), std::string::npos);
  // A contractible (separating) loop: the link of a vertex far from loop 0.
  Index center = 0;
  for (Index v = 0; v < refined.n_vertices(); ++v)
    if (std::find(loops[0].begin(), loops[0].end(), v) == loops[0].end()) {
      bool near = false;
      refined.for_each_neighbor(v, [&](Index u) {
        near = near || std::find(loops[0].begin(), loops[0].end(), u) != loops[0].end();
      });
      if (!near) {
        center = v;
        break;
      }
    }
  std::vector<Index> link;
  refined.for_each_neighbor(center, [&](Index u) { link.push_back(u); });
  EXPECT_NE(error_for({loops[0], link}).find("separating"), std::string::npos);
  const std::size_t n0 = loops[0].size();
  std::vector<Index> not_along_edges = {loops[0][0], loops[0][n0 / 3], loops[0][2 * n0 / 3]};
  EXPECT_NE(error_for({not_along_edges, loops[1]}).find("not along mesh edges"), std::string::npos);
}

}  // namespace
}  // namespace tailor::pd
