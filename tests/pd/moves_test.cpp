// Tests of A-moves and S-moves: every available move on several surfaces
// gives a valid decomposition whose patches realise the claimed pants, only
// the moved cycle changes, the input is untouched, and the move really
// changes the class (A: the pants partition of the boundaries changes;
// S: the new cycle meets the old one and differs from it).
#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "criteria/builtin.h"
#include "framework/core/error.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/initial_decomposition.h"
#include "framework/pd/moves.h"
#include "framework/pd/pd_graph.h"
#include "framework/pd/validate.h"
#include "pd/pd_test_support.h"
#include "test_support.h"

namespace tailor::pd {
namespace {

// How the pants group the boundary slots, ignoring which side of the moved
// cycle is which (the new cycle's orientation is arbitrary).
std::set<std::set<BoundaryRef>> partition(const Decomposition& d, int moved) {
  std::set<std::set<BoundaryRef>> out;
  for (const auto& p : d.pants) {
    std::set<BoundaryRef> s;
    for (const auto& r : p.slots) s.insert(r.cycle == moved ? BoundaryRef{r.cycle, 0, -1} : r);
    out.insert(s);
  }
  return out;
}

int check_all_moves(const mesh::TriangleMesh& m) {
  criteria::LengthCriterion length;
  const Decomposition dec = initial_decomposition(m, length);
  const Decomposition copy = dec;
  int checked = 0, s_moves = 0;
  for (const MoveSpec& mv : available_moves(dec)) {
    SCOPED_TRACE(::testing::Message()
                 << mv.code() << " on cycle " << mv.cycle << " alt " << mv.alternative);
    const MoveResult r = apply_move(dec, mv, length);
    EXPECT_TRUE(r.ok) << r.failure;
    if (!r.ok) continue;
    const Decomposition& out = r.result;
    const ValidationReport v = validate_decomposition(
        mesh::TriangleMesh(out.positions.to_vector(), out.triangles.to_vector()), out.cycles,
        &out.pants);
    EXPECT_TRUE(v.valid) << v.reason;
    // Vertex ids of the input state stay valid: its positions are a prefix.
    EXPECT_GE(out.positions.size(), dec.positions.size());
    if (out.positions.size() < dec.positions.size()) continue;
    EXPECT_TRUE(std::equal(dec.positions.begin(), dec.positions.end(), out.positions.begin()));
    for (std::size_t c = 0; c < dec.cycles.size(); ++c) {
      if (static_cast<int>(c) != mv.cycle) {
        EXPECT_EQ(out.cycles[c], dec.cycles[c]);
      }
    }
    EXPECT_NE(out.cycles[mv.cycle], dec.cycles[mv.cycle]);
    EXPECT_NEAR(out.total_cost,
                length.cycle_cost(out.positions, out.fields, out.cycles[mv.cycle]) -
                    dec.cycle_costs[mv.cycle] + dec.total_cost,
                1e-9 * dec.total_cost);
    if (mv.type == MoveType::A) {
      EXPECT_NE(partition(out, mv.cycle), partition(dec, mv.cycle));
    } else {
      ++s_moves;
      const auto& a = dec.cycles[mv.cycle];
      const auto& b = out.cycles[mv.cycle];
      bool meet = false;
      for (Index x : b) meet = meet || std::find(a.begin(), a.end(), x) != a.end();
      EXPECT_TRUE(meet) << "an S-move's cycle crosses the old one";
      const PdGraph g =
          build_pd_graph(out.pants, static_cast<int>(out.cycles.size()), out.boundaries);
      EXPECT_TRUE(g.edges[mv.cycle].is_self_loop());
    }
    ++checked;
  }
  EXPECT_EQ(dec.cycles, copy.cycles);  // input untouched
  EXPECT_EQ(dec.positions.size(), copy.positions.size());
  return checked;
}

TEST(Moves, AllMovesOnGeneratedSurfaces) {
  EXPECT_GE(check_all_moves(testing::generated_surface(2, 2500)), 3);
  EXPECT_GT(check_all_moves(testing::generated_surface(3, 4000)), 6);
  EXPECT_GT(check_all_moves(testing::with_holes(testing::generated_surface(2, 3000), 2)), 4);
}

TEST(Moves, AllMovesOnRealModels) {
  const auto dir = testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  for (const char* name : {"3torus.off", "eight.off", "double_torus_3holes.off", "helmet.off",
                           "hand_868_holes2.off"}) {
    SCOPED_TRACE(name);
    EXPECT_GT(check_all_moves(mesh::load_mesh((*dir / name).string())), 0);
  }
}

TEST(Moves, RejectsMovesThatDoNotExist) {
  criteria::LengthCriterion length;
  const Decomposition dec = initial_decomposition(testing::generated_surface(2, 2000), length);
  const PdGraph g = build_pd_graph(dec.pants, 3, 0);
  for (int c = 0; c < 3; ++c) {
    const MoveType wrong = g.edges[c].is_self_loop() ? MoveType::A : MoveType::S;
    EXPECT_THROW(apply_move(dec, {wrong, c, 0}, length), tailor::InvalidInput);
  }
  EXPECT_THROW(apply_move(dec, {MoveType::A, 7, 0}, length), tailor::InvalidInput);
}

}  // namespace
}  // namespace tailor::pd
