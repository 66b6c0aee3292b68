// Surfaces of different genus (paper §2.5): a handle of the higher-genus
// surface is torn to stand for a surgery pair of the lower-genus one. Tearing
// picks the cut loop nearest the pair and leaves genus - 1 with two more
// boundaries; the consistent decomposition of the torn surfaces glues back
// into a valid decomposition of the original surface whose torn cycle stands
// for the pair's two holes; the joint search keeps the pair and is the same
// at 1 and 2 threads; topologies that cannot be matched get one-line errors.
// Shared models (eight / torus, fertility / genus3, and the triple
// eight_5k / torus / cow of genus 2, 1 and 0) when ../shared/models is present.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "criteria/builtin.h"
#include "framework/consistent/consistent_decomposition.h"
#include "framework/consistent/handle_tearing.h"
#include "framework/consistent/loop_matching.h"
#include "framework/core/error.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/validate.h"
#include "framework/topology/topology.h"
#include "pd/pd_test_support.h"
#include "search/search.h"
#include "test_support.h"

namespace tailor::consistent {
namespace {

void expect_valid(const pd::Decomposition& d) {
  const pd::ValidationReport r = pd::validate_decomposition(
      mesh::TriangleMesh(d.positions.to_vector(), d.triangles.to_vector()), d.cycles, &d.pants,
      &d.boundary_loops);
  EXPECT_TRUE(r.valid) << r.reason;
}

// Two vertices of `m` next to its largest-x end, three rings apart (so
// their holes neither touch nor need shrinking).
SurgeryPlan pair_at_max_x(const mesh::TriangleMesh& m) {
  Index a = 0;
  for (Index v = 0; v < m.n_vertices(); ++v)
    if (m.position(v).x() > m.position(a).x()) a = v;
  std::vector<char> near(m.n_vertices(), 0);
  std::vector<Index> ring = {a};
  near[a] = 1;
  for (int r = 0; r < 3; ++r) {
    std::vector<Index> next;
    for (Index v : ring)
      m.for_each_neighbor(v, [&](Index u) {
        if (!near[u]) near[u] = 1, next.push_back(u);
      });
    ring = std::move(next);
  }
  Index b = mesh::kInvalid;
  for (Index v = 0; v < m.n_vertices(); ++v)
    if (!near[v] && (b == mesh::kInvalid || m.position(v).x() > m.position(b).x())) b = v;
  SurgeryPlan p;
  p.points = {{.vertex = a}, {.vertex = b}};
  p.pairs = {{0, 1}};
  return p;
}

TEST(HandleTearing, TearsTheLoopNearestThePairAndLowersTheGenus) {
  const mesh::TriangleMesh m = testing::generated_surface(3, 4000);
  criteria::LengthCriterion length;
  Eigen::Vector3d lo = m.position(0), hi = m.position(0);
  for (const auto& p : m.positions()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  // A pair straddling the chain's last torus (largest x).
  const Eigen::Vector3d at(hi.x() - 0.2 * (hi.x() - lo.x()), 0, 0);
  const Eigen::Vector3d up(0, 0, 0.1 * (hi.z() - lo.z()));
  const TearResult t = tear_handles(m, length, {}, {{at + up, at - up}});
  ASSERT_EQ(t.loops.size(), 1u);
  ASSERT_EQ(t.sides.size(), 1u);
  EXPECT_EQ(t.input_vertices, m.n_vertices());
  std::vector<Eigen::Vector3d> pts;
  for (Index v : t.loops[0]) pts.push_back(t.untorn.position(v));
  EXPECT_GT(loop_centroid(pts).x(), hi.x() - (hi.x() - lo.x()) / 3) << "the last torus's loop";
  const topology::SurfaceType type = topology::compute_topology(t.torn).type;
  EXPECT_EQ(type.genus, 2);
  EXPECT_EQ(type.boundaries, 2);
  EXPECT_EQ(t.sides[0].first.size(), t.loops[0].size());
  EXPECT_EQ(t.sides[0].second.size(), t.loops[0].size());
  for (Index v = 0; v < t.torn.n_vertices(); ++v)
    EXPECT_EQ(t.torn.position(v), t.untorn.position(t.to_untorn[v]));
  EXPECT_THROW(tear_handles(testing::generated_surface(1, 1500), length, {},
                            {{at + up, at - up}, {at - up, at + up}}),
               InvalidInput);
}

TEST(HandleTearing, GenusThreeAgainstGenusTwoWithAPair) {
  const mesh::TriangleMesh g3 = testing::generated_surface(3, 3000);
  const mesh::TriangleMesh g2 = testing::generated_surface(2, 2500);
  criteria::LengthCriterion length;
  ConsistentOptions o;
  o.surgery = {SurgeryPlan{}, pair_at_max_x(g2)};
  const ConsistentResult r = consistent_initial_decomposition({&g3, &g2}, length, o);
  ASSERT_EQ(r.tears.size(), 2u);
  ASSERT_EQ(r.tears[0].loops.size(), 1u);
  EXPECT_TRUE(r.tears[1].empty());
  EXPECT_EQ(r.decompositions[0].pants, r.decompositions[1].pants);
  for (const auto& d : r.decompositions) expect_valid(d);
  // Torn and glued: genus 3, 3g - 3 cycles, the torn cycle last.
  const pd::Decomposition glued = glue_torn_handles(r.decompositions[0], r.tears[0], length);
  expect_valid(glued);
  EXPECT_EQ(glued.genus, 3);
  EXPECT_EQ(glued.boundaries, 0);
  EXPECT_EQ(glued.cycles.size(), 6u);
  EXPECT_EQ(glued.cycles.size(), r.decompositions[1].cycles.size() + 1);
  EXPECT_NEAR(glued.total_cost, r.decompositions[0].total_cost + glued.cycle_costs.back(), 1e-9);
  const std::vector<TornCycle> torn = {{.cycle = 5, .left_boundary = 0, .right_boundary = 1}};
  EXPECT_EQ(torn_pants(glued.pants, 6, torn), r.decompositions[1].pants)
      << "the torn cycle stands for the pair's two holes";
  EXPECT_THROW(torn_pants(glued.pants, 6, {{.cycle = 2, .left_boundary = 0, .right_boundary = 1}}),
               InvalidInput);
  // The pair's pants holds both sides of the torn cycle and the pair cycle.
  const int pair_cycle = r.correspondence.surfaces[0].pair_cycles.at(0);
  int found = 0;
  for (const pd::Pants& p : glued.pants) {
    int hits = 0;
    for (const auto& s : p.slots) hits += s.cycle == 5 || s.cycle == pair_cycle;
    found += hits == 3;
  }
  EXPECT_EQ(found, 1);

  // The joint search keeps the pair, never raises the cost, and is the same
  // at 1 and 2 threads; every state glues back.
  search::SearchOptions so;
  so.frozen_cycles = r.correspondence.surfaces[0].pair_cycles;
  so.max_steps = 4;
  const search::SearchState start = search::make_state(r.decompositions);
  auto run = [&](int threads) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
    return search::make_strategy("greedy")->run(start, length, so, nullptr);
  };
  const search::SearchResult one = run(1), two = run(2);
  EXPECT_LE(one.best.total_cost, start.total_cost);
  EXPECT_EQ(one.best_surface(0).cycles, two.best_surface(0).cycles);
  EXPECT_EQ(one.best_surface(1).cycles, two.best_surface(1).cycles);
  expect_valid(glue_torn_handles(one.best_surface(0), r.tears[0], length));
  expect_valid(one.best_surface(1));
}

TEST(HandleTearing, TopologiesThatCannotBeMatchedAreRefused) {
  const mesh::TriangleMesh g3 = testing::generated_surface(3, 2000);
  const mesh::TriangleMesh g2 = testing::generated_surface(2, 2000);
  criteria::LengthCriterion length;
  // No surgery at all: the message says how many pairs are needed, where.
  try {
    consistent_initial_decomposition({&g3, &g2}, length, {});
    FAIL() << "different genus without surgery must be refused";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("1 surgery pair"), std::string::npos) << e.what();
  }
  // The pair on the higher-genus surface: it would tear a handle and keep a
  // pair, the other surface has neither.
  ConsistentOptions o;
  o.surgery = {pair_at_max_x(g3), SurgeryPlan{}};
  EXPECT_THROW(consistent_initial_decomposition({&g3, &g2}, length, o), InvalidInput);
  // Points without a pair on the lower-genus surface.
  SurgeryPlan unpaired = pair_at_max_x(g2);
  unpaired.pairs.clear();
  o.surgery = {SurgeryPlan{}, unpaired};
  EXPECT_THROW(consistent_initial_decomposition({&g3, &g2}, length, o), InvalidInput);
}

TEST(HandleTearing, SharedModelsOfDifferentGenus) {
  const auto dir = testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  criteria::LengthCriterion length;
  struct Case {
    std::vector<const char*> files;
  };
  for (const Case& c : {Case{{"eight.off", "torus.off"}}, Case{{"fertility.off", "genus3.off"}},
                        Case{{"eight_5k.off", "torus.off", "cow.off"}}}) {
    SCOPED_TRACE(c.files[0]);
    std::vector<mesh::TriangleMesh> meshes;
    for (const char* f : c.files) meshes.push_back(mesh::load_mesh((*dir / f).string()));
    std::vector<const mesh::TriangleMesh*> ptrs;
    for (const auto& m : meshes) ptrs.push_back(&m);
    ConsistentOptions o;
    // Surface k of genus g_max - k carries k pairs (the triple: 0, 1, 2).
    for (std::size_t k = 0; k < meshes.size(); ++k) {
      SurgeryPlan p;
      const Index n = meshes[k].n_vertices();
      for (std::size_t q = 0; q < k; ++q) {
        p.points.push_back({.vertex = static_cast<Index>((2 * q + 1) * n / 5)});
        p.points.push_back({.vertex = static_cast<Index>((2 * q + 2) * n / 5)});
        p.pairs.push_back({static_cast<int>(2 * q), static_cast<int>(2 * q + 1)});
      }
      o.surgery.push_back(p);
    }
    const ConsistentResult r = consistent_initial_decomposition(ptrs, length, o);
    for (std::size_t k = 0; k < meshes.size(); ++k) {
      expect_valid(r.decompositions[k]);
      EXPECT_EQ(r.decompositions[k].pants, r.decompositions[0].pants);
      EXPECT_EQ(r.tears[k].loops.size(), meshes.size() - 1 - k);
      const pd::Decomposition glued = glue_torn_handles(r.decompositions[k], r.tears[k], length);
      expect_valid(glued);
      EXPECT_EQ(glued.genus, topology::compute_topology(meshes[k]).type.genus);
    }
  }
}

}  // namespace
}  // namespace tailor::consistent
