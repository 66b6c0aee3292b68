// Topological surgery (paper §2.5): holes are one-ring boundary loops, shrunk
// where they would touch a boundary or each other; bad points get one-line
// errors; a surgery pair is one pants [hole, hole, cycle] that the search
// keeps; genus-0 and genus-1 surfaces become decomposable and, with
// corresponding points, consistently decomposable (cow / horse, camel /
// horse, hand_868 / hand_4k from ../shared/models when present).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "criteria/builtin.h"
#include "framework/consistent/alignment.h"
#include "framework/consistent/consistent_decomposition.h"
#include "framework/consistent/surgery.h"
#include "framework/core/error.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/validate.h"
#include "framework/topology/topology.h"
#include "pd/pd_test_support.h"
#include "search/search.h"
#include "test_support.h"

namespace tailor::consistent {
namespace {

SurgeryPlan plan_of(std::vector<Index> vertices, std::vector<std::pair<int, int>> pairs) {
  SurgeryPlan p;
  for (Index v : vertices) p.points.push_back({.vertex = v});
  p.pairs = std::move(pairs);
  return p;
}

void expect_valid(const pd::Decomposition& d) {
  const pd::ValidationReport r = pd::validate_decomposition(
      mesh::TriangleMesh(d.positions.to_vector(), d.triangles.to_vector()), d.cycles, &d.pants,
      &d.boundary_loops);
  EXPECT_TRUE(r.valid) << r.reason;
}

// The pants of pair q holds both holes and the pair's cycle.
void expect_pair_pants(const pd::Decomposition& d, int hole_a, int hole_b, int cycle) {
  int found = 0;
  for (const pd::Pants& p : d.pants) {
    int hits = 0;
    for (const auto& s : p.slots)
      hits += s.boundary == hole_a || s.boundary == hole_b || s.cycle == cycle;
    found += hits == 3;
  }
  EXPECT_EQ(found, 1) << "pants [" << hole_a << ", " << hole_b << ", cycle " << cycle << "]";
}

TEST(Surgery, HolesAreOneRingBoundaryLoops) {
  const mesh::TriangleMesh sphere = testing::sphere(3);
  const SurgeryResult r = apply_surgery(sphere, plan_of({0, 1, 2, 3}, {}));
  const topology::Topology t = topology::compute_topology(r.mesh);
  EXPECT_EQ(t.type.genus, 0);
  EXPECT_EQ(t.type.boundaries, 4);
  ASSERT_EQ(r.hole_loops.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    int degree = 0;
    sphere.for_each_neighbor(r.vertex_of_point[k], [&](Index) { ++degree; });
    EXPECT_EQ(static_cast<int>(r.hole_loops[k].size()), degree) << "one-ring of point " << k;
    EXPECT_EQ(r.old_to_new[r.vertex_of_point[k]], mesh::kInvalid);
  }
  EXPECT_EQ(r.mesh.n_vertices(), sphere.n_vertices() - 4);
}

TEST(Surgery, RingsThatWouldTouchAreShrunk) {
  const mesh::TriangleMesh sphere = testing::sphere(3);
  // Two vertices two edges apart: their one-rings share a vertex.
  Index a = 0, b = mesh::kInvalid;
  sphere.for_each_neighbor(a, [&](Index u) {
    sphere.for_each_neighbor(u, [&](Index w) {
      if (b == mesh::kInvalid && w != a && sphere.find_edge(a, w) == mesh::kInvalid) b = w;
    });
  });
  ASSERT_NE(b, mesh::kInvalid);
  const SurgeryResult r = apply_surgery(sphere, plan_of({a, b, 100}, {}));
  EXPECT_GT(r.rings_refined[0] + r.rings_refined[1], 0);
  EXPECT_EQ(topology::compute_topology(r.mesh).type.boundaries, 3);
  // Adjacent vertices are too close; ids off the mesh, repeats, boundary vertices are rejected.
  Index adjacent = mesh::kInvalid;
  sphere.for_each_neighbor(0, [&](Index u) { adjacent = u; });
  EXPECT_THROW(apply_surgery(sphere, plan_of({0, adjacent}, {})), InvalidInput);
  EXPECT_THROW(apply_surgery(sphere, plan_of({0, 999999}, {})), InvalidInput);
  EXPECT_THROW(apply_surgery(sphere, plan_of({5, 5}, {})), InvalidInput);
  const mesh::TriangleMesh holed = testing::with_holes(testing::generated_surface(1, 1500), 1);
  const Index boundary_vertex = topology::boundary_loops(holed)[0][0];
  EXPECT_THROW(apply_surgery(holed, plan_of({boundary_vertex}, {})), InvalidInput);
  SurgeryPlan far;
  far.points.push_back({.xyz = Eigen::Vector3d(50, 50, 50)});
  EXPECT_THROW(apply_surgery(sphere, far), InvalidInput);
  EXPECT_THROW(
      SurgeryPlan::from_json(nlohmann::json::parse(R"({"points": [1, 2], "pairs": [[0, 0]]})")),
      InvalidInput);
  EXPECT_THROW(SurgeryPlan::from_json(nlohmann::json::parse(R"({"points": [1], "extra": 2})")),
               InvalidInput);
}

TEST(Surgery, GenusZeroBecomesDecomposableAndPairsStayPants) {
  const mesh::TriangleMesh sphere = testing::sphere(4);
  criteria::LengthCriterion length;
  const SurgeryPlan plan = plan_of({0, 1, 2, 3, 4}, {{0, 2}, {1, 3}});
  const SurgeryDecomposition sd = decompose_with_surgery(sphere, length, {}, plan);
  expect_valid(sd.decomposition);
  EXPECT_EQ(sd.decomposition.pants.size(), 3u);  // (0, 5): 3 pants
  ASSERT_EQ(sd.pair_cycles.size(), 2u);
  for (std::size_t q = 0; q < 2; ++q)
    expect_pair_pants(sd.decomposition, sd.hole_boundaries[plan.pairs[q].first],
                      sd.hole_boundaries[plan.pairs[q].second], sd.pair_cycles[q]);
  // A search with the pair cycles frozen keeps them.
  search::SearchOptions so;
  so.frozen_cycles = sd.pair_cycles;
  const search::SearchResult r =
      search::make_strategy("greedy")->run(sd.decomposition, length, so, nullptr);
  for (std::size_t q = 0; q < 2; ++q)
    expect_pair_pants(r.best_surface(), sd.hole_boundaries[plan.pairs[q].first],
                      sd.hole_boundaries[plan.pairs[q].second], sd.pair_cycles[q]);
  // Too few points: the message says how many more.
  try {
    decompose_with_surgery(sphere, length, {}, plan_of({0, 1}, {}));
    ADD_FAILURE() << "two holes in a sphere give an annulus";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("1 more surgery point"), std::string::npos) << e.what();
  }
}

TEST(Surgery, GenusZeroAndOneModelsMatchWithSurgery) {
  const auto dir = testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  criteria::LengthCriterion length;
  struct Pair {
    const char* a;
    const char* b;
    int points;
  };
  for (const Pair& p : {Pair{"cow.off", "horse.off", 4}, Pair{"camel.off", "horse.off", 4},
                        Pair{"hand_868.off", "hand_4k.off", 2}}) {
    SCOPED_TRACE(std::string(p.a) + " / " + p.b);
    const mesh::TriangleMesh a = mesh::load_mesh((*dir / p.a).string());
    const mesh::TriangleMesh b = mesh::load_mesh((*dir / p.b).string());
    ConsistentOptions o;
    o.surgery = testing::corresponding_surgery_plans(a, b, p.points, {{0, 1}});
    const ConsistentResult r = consistent_initial_decomposition({&a, &b}, length, o);
    ASSERT_EQ(r.decompositions.size(), 2u);
    EXPECT_EQ(r.decompositions[0].pants, r.decompositions[1].pants);
    for (int k = 0; k < 2; ++k) {
      expect_valid(r.decompositions[k]);
      const SurfaceCorrespondence& s = r.correspondence.surfaces[k];
      ASSERT_EQ(s.pair_cycles.size(), 1u);
      expect_pair_pants(r.decompositions[k], s.hole_boundaries[0], s.hole_boundaries[1],
                        s.pair_cycles[0]);
    }
    search::SearchOptions so;
    so.frozen_cycles = r.correspondence.surfaces[0].pair_cycles;
    so.max_steps = 5;
    const search::SearchState start = search::make_state(r.decompositions);
    const search::SearchResult sr =
        search::make_strategy("greedy")->run(start, length, so, nullptr);
    for (int k = 0; k < 2; ++k) {
      expect_valid(sr.best_surface(k));
      const SurfaceCorrespondence& s = r.correspondence.surfaces[k];
      expect_pair_pants(sr.best_surface(k), s.hole_boundaries[0], s.hole_boundaries[1],
                        s.pair_cycles[0]);  // the frozen pair survives the search
    }
    EXPECT_LE(sr.best.total_cost, start.total_cost);
  }
}

TEST(Surgery, HolesOnOneSurfaceMatchTheOthersBoundaries) {
  // A surface with boundaries against the closed original: holes punched at
  // the boundaries' centroids are matched to them like boundaries.
  const auto dir = testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  const mesh::TriangleMesh closed = mesh::load_mesh((*dir / "hand_868.off").string());
  const mesh::TriangleMesh holed = mesh::load_mesh((*dir / "hand_868_holes2.off").string());
  const auto loops = topology::boundary_loops(holed);
  ASSERT_EQ(loops.size(), 4u);
  SurgeryPlan on_closed;
  for (const auto& l : loops) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (Index v : l) c += holed.position(v);
    on_closed.points.push_back({.xyz = c / static_cast<double>(l.size())});
  }
  ConsistentOptions o;
  o.surgery = {on_closed, SurgeryPlan{}};
  criteria::LengthCriterion length;
  const ConsistentResult r = consistent_initial_decomposition({&closed, &holed}, length, o);
  EXPECT_EQ(r.decompositions[0].pants, r.decompositions[1].pants);
  for (const auto& d : r.decompositions) expect_valid(d);
  EXPECT_EQ(r.correspondence.surfaces[0].hole_boundaries.size(), 4u);
  EXPECT_TRUE(r.correspondence.surfaces[1].hole_boundaries.empty());
  // Pairs need corresponding points on every surface.
  on_closed.pairs = {{0, 1}};
  o.surgery = {on_closed, SurgeryPlan{}};
  EXPECT_THROW(consistent_initial_decomposition({&closed, &holed}, length, o), InvalidInput);
}

}  // namespace
}  // namespace tailor::consistent
