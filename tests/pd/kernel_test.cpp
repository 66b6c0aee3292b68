// The fast across-a-cut kernel against the paper's reference (one Dijkstra
// per point of the cut) on every region the initial decomposition hands to
// the kernel, on generated and real meshes: same lengths, the fast kernel's
// answer does not depend on the thread count, and every route it can take
// (one cut point, meet stage, meet stage then strip, strip) is exercised. A- and S-moves
// (open and closed gamma) give equally long cycles with either kernel.
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <map>

#include "criteria/builtin.h"
#include "framework/io/read_mesh.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/across_cut.h"
#include "framework/pd/initial_decomposition.h"
#include "framework/pd/moves.h"
#include "pd/pd_test_support.h"
#include "test_support.h"

namespace tailor::pd {
namespace {

// How often each route of the fast kernel was taken (see FastRoute).
std::map<FastRoute, int> routes;

// The fast kernel as configured by default, with the meet stage tried on
// every region of 2 to 24 cut points, and with the strip only: each against
// the reference, and each giving the same cycle on one thread.
const FastKernelOptions kVariants[] = {
    {}, {.meet_max_cut_points = 24, .meet_min_nodes = 0}, {.meet_max_cut_points = 0}};

// Runs a decomposition and checks both kernels on each of its regions.
int compare_kernels_on(const mesh::TriangleMesh& m) {
  criteria::LengthCriterion length;
  int compared = 0;
  InitialDecompositionOptions options;
  options.on_sliced_graph = [&](const SlicedGraph& g) {
    const AcrossCutResult ref = shortest_across_cut_reference(g);
    ASSERT_TRUE(ref.found);
    for (const FastKernelOptions& variant : kVariants) {
      const AcrossCutResult fast = shortest_across_cut_fast(g, variant);
      ASSERT_TRUE(fast.found);
      ++routes[fast.route];
      EXPECT_NEAR(fast.length, ref.length, 1e-9 * ref.length)
          << "region with " << g.n_nodes() << " nodes, " << g.terminals.size()
          << " cut points, route " << static_cast<int>(fast.route);
      EXPECT_GE(fast.cycle.size(), 3u);
      tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      const AcrossCutResult serial = shortest_across_cut_fast(g, variant);
      EXPECT_EQ(serial.terminal, fast.terminal)
          << "route " << static_cast<int>(fast.route) << " / " << static_cast<int>(serial.route)
          << ", " << g.n_nodes() << " nodes, " << g.terminals.size() << " cut points, length "
          << fast.length << " / " << serial.length;
      EXPECT_EQ(serial.cycle, fast.cycle);
    }
    ++compared;
  };
  initial_decomposition(m, length, options);
  return compared;
}

TEST(Kernel, FastEqualsReferenceOnGeneratedSurfaces) {
  int total = 0;
  for (auto [g, n] : {std::pair{2, 3000}, {3, 8000}, {5, 5000}, {8, 6000}})
    total += compare_kernels_on(testing::generated_surface(g, n));
  total += compare_kernels_on(testing::with_holes(testing::generated_surface(2, 4000), 3));
  EXPECT_GE(total, 20);
  // Every route of the fast kernel on open gamma was taken.
  EXPECT_GT(routes[FastRoute::Single], 0);
  EXPECT_GT(routes[FastRoute::Meet], 0);
  EXPECT_GT(routes[FastRoute::MeetThenStrip], 0);
  EXPECT_GT(routes[FastRoute::Strip], 0);
}

TEST(Kernel, FastEqualsReferenceOnRealModels) {
  const auto dir = testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  int total = 0;
  for (const char* name :
       {"3torus.off", "eight.off", "double_torus_3holes.off", "anchor.off", "helmet.off",
        "couplingdown.off", "hand_868_holes2.off", "fertility.off", "sy.off", "joint.off"}) {
    SCOPED_TRACE(name);
    const mesh::TriangleMesh m = mesh::load_mesh((*dir / name).string());
    total += compare_kernels_on(m);
  }
  EXPECT_GE(total, 30);
}

}  // namespace
}  // namespace tailor::pd

namespace tailor::pd {
namespace {

// Many kernel calls at once (as when a search evaluates moves in parallel,
// each kernel itself parallel) give the answers of one call at a time.
TEST(Kernel, ConcurrentCallsAgreeWithSerialOnes) {
  criteria::LengthCriterion length;
  std::vector<SlicedGraph> regions;
  InitialDecompositionOptions options;
  options.on_sliced_graph = [&](const SlicedGraph& g) { regions.push_back(g); };
  initial_decomposition(testing::generated_surface(3, 8000), length, options);
  initial_decomposition(testing::generated_surface(5, 5000), length, options);
  ASSERT_GE(regions.size(), 8u);
  // Every variant, so that the meet stage's two workers run while other
  // kernel calls (and their workers) compete for the threads.
  const std::size_t n = regions.size();
  std::vector<AcrossCutResult> serial;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    for (const auto& variant : kVariants)
      for (const auto& g : regions) serial.push_back(shortest_across_cut_fast(g, variant));
  }
  constexpr std::size_t kRounds = 4;
  std::vector<AcrossCutResult> got(serial.size() * kRounds);
  tbb::parallel_for(std::size_t{0}, got.size(), [&](std::size_t i) {
    const std::size_t j = i % serial.size();
    got[i] = shortest_across_cut_fast(regions[j % n], kVariants[j / n]);
  });
  std::map<FastRoute, int> seen;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const std::size_t j = i % serial.size();
    const AcrossCutResult& want = serial[j];
    ++seen[got[i].route];
    EXPECT_EQ(got[i].route, want.route) << "region " << j % n << ", variant " << j / n;
    EXPECT_EQ(got[i].terminal, want.terminal) << "region " << j % n << ", variant " << j / n;
    EXPECT_EQ(got[i].cycle, want.cycle) << "region " << j % n << ", variant " << j / n;
    EXPECT_EQ(got[i].length, want.length) << "region " << j % n << ", variant " << j / n;
  }
  EXPECT_GT(seen[FastRoute::Meet] + seen[FastRoute::MeetThenStrip], 0);
  EXPECT_GT(seen[FastRoute::Strip], 0);
}

// A-moves (open gamma) and S-moves (closed gamma) give equally long cycles
// with either kernel. Pairing `order` joins both sides of the first cut loop
// first, which makes a one-holed torus: S-moves for sure.
TEST(Kernel, MovesAgreeBetweenKernels) {
  criteria::LengthCriterion length;
  int compared = 0, s_moves = 0;
  std::vector<Decomposition> decs;
  for (const mesh::TriangleMesh& m :
       {testing::generated_surface(2, 2500), testing::generated_surface(3, 4000)})
    for (const Pairing pairing : {Pairing::Nearest, Pairing::Order}) {
      InitialDecompositionOptions options;
      options.pairing = pairing;
      decs.push_back(initial_decomposition(m, length, options));
    }
  for (const Decomposition& dec : decs) {
    for (const MoveSpec& mv : available_moves(dec)) {
      const MoveResult fast = apply_move(dec, mv, length, KernelKind::Fast);
      const MoveResult ref = apply_move(dec, mv, length, KernelKind::Reference);
      ASSERT_EQ(fast.ok, ref.ok) << fast.failure << ref.failure;
      if (!fast.ok) continue;
      EXPECT_NEAR(fast.result.cycle_costs[mv.cycle], ref.result.cycle_costs[mv.cycle],
                  1e-9 * ref.result.cycle_costs[mv.cycle])
          << mv.code() << " on cycle " << mv.cycle;
      s_moves += mv.type == MoveType::S;
      ++compared;
    }
  }
  EXPECT_GT(compared, 8);
  EXPECT_GT(s_moves, 0);
}

}  // namespace
}  // namespace tailor::pd
