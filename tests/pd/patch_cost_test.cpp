// Criteria can score patches as well as cycles: a criterion with a patch
// term (here: the spread of patch areas) gets it added to the total cost of
// the initial decomposition and of every move result, and the search
// optimises that total.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "criteria/builtin.h"
#include "framework/pd/initial_decomposition.h"
#include "framework/pd/moves.h"
#include "pd/pd_test_support.h"
#include "search/search.h"

namespace tailor::pd {
namespace {

// Length plus the standard deviation of the pants' areas (balanced patches).
class AreaBalanceCriterion final : public criteria::Criterion {
 public:
  std::string name() const override { return "test-area-balance"; }
  bool moves_are_local() const override { return false; }  // the spread couples all pants
  double edge_weight(const Eigen::Vector3d& a, const Eigen::Vector3d& b, criteria::VertexField,
                     criteria::VertexField) const override {
    return (a - b).norm();
  }
  double patch_cost(const core::CowArray<Eigen::Vector3d>& p,
                    const core::CowArray<std::array<Index, 3>>& t,
                    const core::CowArray<int>& face_patch, int n) const override {
    return spread(p, t, face_patch, n);
  }
  static double spread(const core::CowArray<Eigen::Vector3d>& p,
                       const core::CowArray<std::array<Index, 3>>& t,
                       const core::CowArray<int>& face_patch, int n) {
    std::vector<double> area(n, 0.0);
    for (std::size_t f = 0; f < t.size(); ++f)
      area[face_patch[f]] += 0.5 * (p[t[f][1]] - p[t[f][0]]).cross(p[t[f][2]] - p[t[f][0]]).norm();
    double mean = 0, var = 0;
    for (double a : area) mean += a / n;
    for (double a : area) var += (a - mean) * (a - mean) / n;
    return std::sqrt(var);
  }
};

double cycles_only(const Decomposition& d) {
  double s = 0;
  for (double c : d.cycle_costs) s += c;
  return s;
}

TEST(PatchCost, AddedToInitialMovesAndSearch) {
  AreaBalanceCriterion criterion;
  const Decomposition dec = initial_decomposition(testing::generated_surface(3, 3000), criterion);
  const double term = AreaBalanceCriterion::spread(dec.positions, dec.triangles, dec.face_patch,
                                                   static_cast<int>(dec.pants.size()));
  EXPECT_GT(term, 0);
  EXPECT_NEAR(dec.total_cost, cycles_only(dec) + term, 1e-9 * dec.total_cost);
  for (const MoveSpec& mv : available_moves(dec)) {
    const MoveResult r = apply_move(dec, mv, criterion);
    ASSERT_TRUE(r.ok) << r.failure;
    const Decomposition& o = r.result;
    EXPECT_NEAR(
        o.total_cost,
        cycles_only(o) + AreaBalanceCriterion::spread(o.positions, o.triangles, o.face_patch,
                                                      static_cast<int>(o.pants.size())),
        1e-9 * o.total_cost);
  }
  const search::SearchResult s = search::make_strategy("greedy")->run(dec, criterion, {}, nullptr);
  EXPECT_LE(s.best.total_cost, dec.total_cost);
}

}  // namespace
}  // namespace tailor::pd
