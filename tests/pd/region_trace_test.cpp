// Moves in their region (the default): a move copies the pants it changes
// into a decomposition of their own, in the whole mesh's level-1 vertex
// order, and traces cycles in their region's own mesh; the result is the
// whole-mesh move's, with the same refinement, cycles, labels and costs
// (every search breaks ties the same way). Checked on the initial
// decomposition and on every move of generated surfaces of genus 3 to 10
// (regions from a half to a tenth of the mesh) and of real models (closed, with
// boundaries, a CAD mesh with many exact ties) when ../shared/models is present.
#include <gtest/gtest.h>

#include "criteria/builtin.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/homotopic_cycle.h"
#include "framework/pd/initial_decomposition.h"
#include "framework/pd/moves.h"
#include "pd/pd_test_support.h"
#include "test_support.h"

namespace tailor::pd {
namespace {

// Restores the process-wide setting when a test ends.
struct RegionTracing {
  explicit RegionTracing(bool on) : before(region_tracing()) { set_region_tracing(on); }
  ~RegionTracing() { set_region_tracing(before); }
  bool before;
};

Decomposition initial(const mesh::TriangleMesh& m, bool region) {
  const RegionTracing scope(region);
  criteria::LengthCriterion length;
  return initial_decomposition(m, length);
}

void expect_same(const Decomposition& a, const Decomposition& b) {
  EXPECT_EQ(a.cycles, b.cycles);
  EXPECT_EQ(a.pants, b.pants);
  EXPECT_EQ(a.positions.size(), b.positions.size()) << "the same refinement";
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.face_patch, b.face_patch);
  EXPECT_EQ(a.total_cost, b.total_cost);
}

void check_surface(const mesh::TriangleMesh& m) {
  const Decomposition whole = initial(m, false), region = initial(m, true);
  expect_same(whole, region);
  criteria::LengthCriterion length;
  for (const MoveSpec& move : available_moves(region)) {
    SCOPED_TRACE(::testing::Message()
                 << "move on cycle " << move.cycle << ", alternative " << move.alternative);
    MoveResult a, b;
    {
      const RegionTracing scope(false);
      a = apply_move(region, move, length);
    }
    {
      const RegionTracing scope(true);
      b = apply_move(region, move, length);
    }
    ASSERT_EQ(a.ok, b.ok) << a.failure << " / " << b.failure;
    if (a.ok) expect_same(a.result, b.result);
  }
}

TEST(RegionTrace, SameCyclesAsOnTheWholeMeshOnGeneratedSurfaces) {
  for (int genus : {3, 6, 10}) {
    SCOPED_TRACE(::testing::Message() << "genus " << genus);
    check_surface(testing::generated_surface(genus, 5000));
  }
}

TEST(RegionTrace, SameCyclesAsOnTheWholeMeshOnRealModels) {
  const auto dir = testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  // A closed model, models with boundaries, and a CAD mesh (many exact ties).
  for (const char* name :
       {"fertility.off", "hand_868_holes2.off", "double_torus_3holes.off", "joint_small.off"}) {
    SCOPED_TRACE(name);
    check_surface(mesh::load_mesh((*dir / name).string()));
  }
}

}  // namespace
}  // namespace tailor::pd
