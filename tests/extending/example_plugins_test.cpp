// The worked examples of docs/extending.md, compiled and run: a criterion
// and a search strategy added from one file each, registered by name, found
// by make_criterion() / make_strategy(), listed with the built-ins, and
// working end to end (a valid decomposition, a search that never raises the
// cost). In a real addition each plugin is its own file under criteria/ or
// search/ (picked up by the build's glob) and these tests are its test.
#include <gtest/gtest.h>

#include "criteria/registry.h"
#include "framework/pd/initial_decomposition.h"
#include "framework/pd/validate.h"
#include "pd/pd_test_support.h"
#include "search/registry.h"
#include "search/strategies.h"

// ---- criteria/manhattan.cpp: the example criterion ----
namespace tailor::criteria {
namespace {

/// Edge weight = the L1 length |dx| + |dy| + |dz|: cycles prefer to run
/// along the coordinate axes.
class ManhattanCriterion final : public Criterion {
 public:
  std::string name() const override { return "example-manhattan"; }
  double edge_weight(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const VertexField&,
                     const VertexField&) const override {
    return (a - b).lpNorm<1>();
  }
};

}  // namespace

TAILOR_REGISTER_CRITERION(
        .name = "example-manhattan", .description = "L1 edge length (docs/extending.md example)",
        .rank = 100,
        .make = [](const CriterionOptions&) { return std::make_unique<ManhattanCriterion>(); });

}  // namespace tailor::criteria

// ---- search/first_improvement.cpp: the example strategy ----
namespace tailor::search {
namespace {

/// Takes the first improving move in move order instead of the best one.
class FirstImprovementSearch final : public SearchStrategy {
 public:
  std::string name() const override { return "example-first-improvement"; }
  using SearchStrategy::run;
  SearchResult run(const SearchState& initial, const criteria::Criterion& criterion,
                   const SearchOptions& options, SearchObserver* observer) const override {
    SearchDriver d(criterion, options, observer);  // evaluation, visited set, log, limits
    SearchResult r;
    run_chain(
        d, d.start(initial), options.max_steps,
        [&d](std::vector<Candidate>& cands, int cur) -> Candidate* {
          for (Candidate& c : cands)
            if (c.ok && c.outcome != Outcome::Visited && improves(c.cost, d.state(cur)->total_cost))
              return &c;
          return nullptr;  // no improving move: converged
        },
        r.status);
    d.finish(r);
    return r;
  }
};

}  // namespace

TAILOR_REGISTER_STRATEGY(
        .name = "example-first-improvement",
        .description = "the first improving move (docs/extending.md example)", .rank = 100,
        .make = [] { return std::make_unique<FirstImprovementSearch>(); });

}  // namespace tailor::search

// ---- the tests ----
namespace tailor {
namespace {

TEST(ExamplePlugins, AreRegisteredAfterTheBuiltIns) {
  const auto criteria = criteria::criterion_names();
  ASSERT_GE(criteria.size(), 6u);
  EXPECT_EQ(criteria.back(), "example-manhattan");  // rank 100: after the built-ins
  EXPECT_NE(criteria::CriterionRegistry::instance().help().find("L1 edge length"),
            std::string::npos);
  const auto strategies = search::strategy_names();
  EXPECT_EQ(strategies.back(), "example-first-improvement");
  // A second registration under a taken name is a programming error.
  EXPECT_THROW(search::StrategyRegistry::instance().add({.name = "greedy"}), std::logic_error);
}

TEST(ExamplePlugins, WorkEndToEnd) {
  const mesh::TriangleMesh m = testing::generated_surface(3, 3000);
  const auto manhattan = criteria::make_criterion("example-manhattan");
  const pd::Decomposition initial = pd::initial_decomposition(m, *manhattan, {});
  const auto strategy = search::make_strategy("example-first-improvement");
  const search::SearchResult r = strategy->run(initial, *manhattan, {}, nullptr);
  const pd::Decomposition& best = r.best_surface();
  const pd::ValidationReport v = pd::validate_decomposition(
      mesh::TriangleMesh(best.positions, best.triangles), best.cycles, &best.pants);
  EXPECT_TRUE(v.valid) << v.reason;
  EXPECT_LE(r.best.total_cost, initial.total_cost);
  EXPECT_EQ(r.status, search::SearchStatus::Converged);
}

}  // namespace
}  // namespace tailor
