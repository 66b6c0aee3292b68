// Incremental search (moves whose pants the last move left unchanged keep
// their result) gives the same search as evaluating every move from every
// state: the same accepted moves with the same costs, the same candidates and
// outcomes, the same best decomposition, for every strategy, at 1 and 2
// threads, on generated and real models, with a field criterion too; and it
// reuses nothing for a criterion whose costs are not local.
#include <cmath>

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <Eigen/Geometry>

#include "criteria/builtin.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/initial_decomposition.h"
#include "pd/pd_test_support.h"
#include "search/search.h"
#include "search/search_test_support.h"
#include "test_support.h"

namespace tailor::search {
namespace {

struct SearchRun {
  SearchResult result;
  Recorder log;
};

// A strategy with its own options (JSON) and the shared limits.
struct StrategyRun {
  std::string name;
  nlohmann::json options;
  SearchOptions limits;
};

SearchRun run(const StrategyRun& s, const pd::Decomposition& initial,
              const criteria::Criterion& criterion, bool incremental, int threads) {
  SearchOptions options = s.limits;
  options.incremental = incremental;
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
  SearchRun r;
  r.result = make_strategy(s.name, s.options)->run(initial, criterion, options, &r.log);
  return r;
}

bool close(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); }

void expect_same_search(const SearchRun& a, const SearchRun& b) {
  ASSERT_EQ(a.log.steps.size(), b.log.steps.size());
  for (std::size_t i = 0; i < a.log.steps.size(); ++i) {
    const SearchStep &x = a.log.steps[i], &y = b.log.steps[i];
    EXPECT_EQ(x.parent, y.parent) << "step " << i;
    EXPECT_EQ(x.move.type, y.move.type) << "step " << i;
    EXPECT_EQ(x.move.cycle, y.move.cycle) << "step " << i;
    EXPECT_EQ(x.move.alternative, y.move.alternative) << "step " << i;
    EXPECT_TRUE(close(x.state->total_cost, y.state->total_cost)) << "step " << i;
  }
  ASSERT_EQ(a.log.candidates.size(), b.log.candidates.size());
  for (std::size_t i = 0; i < a.log.candidates.size(); ++i) {
    const Candidate &x = a.log.candidates[i], &y = b.log.candidates[i];
    EXPECT_EQ(x.move.cycle, y.move.cycle) << "candidate " << i;
    EXPECT_EQ(x.outcome, y.outcome) << "candidate " << i;
    EXPECT_EQ(x.ok, y.ok) << "candidate " << i;
    if (x.ok && y.ok) {
      EXPECT_TRUE(close(x.cost, y.cost)) << "candidate " << i;
    }
  }
  EXPECT_EQ(a.result.best_step, b.result.best_step);
  EXPECT_EQ(a.result.best_surface().cycles, b.result.best_surface().cycles);
  EXPECT_TRUE(close(a.result.best.total_cost, b.result.best.total_cost));
}

void check_model(const mesh::TriangleMesh& m, const criteria::Criterion& criterion) {
  const pd::Decomposition initial =
      pd::initial_decomposition(m, criterion, {.pairing = pd::Pairing::Order});
  const std::vector<StrategyRun> strategies = {
      {"greedy", {}, {}},
      {"beam", {{"beam_width", 3}, {"beam_depth", 4}}, {}},
      {"lookahead", {{"lookahead_depth", 2}}, {.max_steps = 2}},
      {"exhaustive", {{"max_states", 20}}, {}}};
  for (const StrategyRun& s : strategies) {
    const std::string& name = s.name;
    SCOPED_TRACE(name);
    const SearchRun full = run(s, initial, criterion, false, 2);
    const SearchRun inc1 = run(s, initial, criterion, true, 1);
    const SearchRun inc2 = run(s, initial, criterion, true, 2);
    EXPECT_EQ(full.result.reused, 0);
    // With 4 or more pants some move's pants survive an accepted move.
    if (full.result.accepted_steps > 0 && name != "exhaustive" && initial.pants.size() >= 4) {
      EXPECT_GT(inc1.result.reused, 0);
    }
    expect_same_search(inc1, full);
    expect_same_search(inc2, full);
  }
}

TEST(IncrementalSearch, SameSearchAsFullEvaluationOnGeneratedSurfaces) {
  const criteria::LengthCriterion length;
  check_model(testing::generated_surface(5, 2500), length);
  check_model(testing::with_holes(testing::generated_surface(3, 2000), 2), length);
}

TEST(IncrementalSearch, SameSearchAsFullEvaluationOnRealModels) {
  const auto dir = testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found (generated surfaces are checked)";
  const criteria::LengthCriterion length;
  const auto minima = criteria::make_criterion("minima");
  for (const char* name : {"double_torus_3holes.off", "sy.off", "genus2_24.off"}) {
    SCOPED_TRACE(name);
    const mesh::TriangleMesh m = mesh::load_mesh((*dir / name).string());
    check_model(m, length);
    check_model(m, *minima);
  }
}

// Length plus the spread of the pants' areas: a move changes every other
// move's cost change, so nothing may be reused.
class AreaSpread final : public criteria::Criterion {
 public:
  std::string name() const override { return "test-area-spread"; }
  double edge_weight(const Eigen::Vector3d& a, const Eigen::Vector3d& b, criteria::VertexField,
                     criteria::VertexField) const override {
    return (a - b).norm();
  }
  double patch_cost(const core::CowArray<Eigen::Vector3d>& p,
                    const core::CowArray<std::array<pd::Index, 3>>& t,
                    const core::CowArray<int>& face_patch, int n) const override {
    std::vector<double> area(n, 0.0);
    for (std::size_t f = 0; f < t.size(); ++f)
      area[face_patch[f]] += 0.5 * (p[t[f][1]] - p[t[f][0]]).cross(p[t[f][2]] - p[t[f][0]]).norm();
    double lo = area[0], hi = area[0];
    for (double a : area) lo = std::min(lo, a), hi = std::max(hi, a);
    return hi - lo;
  }
  bool moves_are_local() const override { return false; }
};

TEST(IncrementalSearch, NothingIsReusedForNonLocalCosts) {
  const AreaSpread spread;
  const pd::Decomposition initial = pd::initial_decomposition(
      testing::generated_surface(4, 3000), spread, {.pairing = pd::Pairing::Order});
  const SearchRun r = run({"greedy", {}, {}}, initial, spread, true, 2);
  EXPECT_EQ(r.result.reused, 0);
  expect_same_search(r, run({"greedy", {}, {}}, initial, spread, false, 2));
}

}  // namespace
}  // namespace tailor::search
