// The worked examples of docs/extending.md, compiled and run: a criterion
// and a search strategy added from one file each, registered by name, found
// by make_criterion() / make_strategy(), listed with the built-ins, and
// working end to end (a valid decomposition, a search that never raises the
// cost). In a real addition each plugin is its own file under criteria/ or
// search/ (picked up by the build's glob) and these tests are its test.
#include <gtest/gtest.h>

#include "criteria/registry.h"
#include "framework/core/error.h"
#include "framework/pd/initial_decomposition.h"
#include "framework/pd/validate.h"
#include "pd/pd_test_support.h"
#include "search/registry.h"
#include "search/strategies.h"

// ---- criteria/manhattan.cpp: the example criterion ----
namespace tailor::criteria {
namespace {

/// Edge weight = the L1 length |dx| + |dy| + z_weight |dz|: cycles prefer
/// to run along the coordinate axes (and, with z_weight > 1, across z).
class ManhattanCriterion final : public Criterion {
 public:
  explicit ManhattanCriterion(double z_weight) : z_weight_(z_weight) {}
  std::string name() const override { return "example-manhattan"; }
  double edge_weight(const Eigen::Vector3d& a, const Eigen::Vector3d& b, VertexField,
                     VertexField) const override {
    const Eigen::Vector3d d = (a - b).cwiseAbs();
    return d.x() + d.y() + z_weight_ * d.z();
  }

 private:
  double z_weight_;
};

}  // namespace

// The option's spec gives the CLI flag --z-weight, its help, its check
// (a number > 0) and its default; the factory gets it validated.
TAILOR_REGISTER_CRITERION(
        .name = "example-manhattan", .description = "L1 edge length (docs/extending.md example)",
        .rank = 100,
        .options = {{.key = "z_weight",
                     .kind = core::OptionSpec::Kind::Number,
                     .description = "Weight of |dz| in the L1 length",
                     .default_value = 1.0,
                     .min = 0,
                     .min_exclusive = true}},
        .make = [](const core::PluginOptions& o) {
          return std::make_unique<ManhattanCriterion>(o.number("z_weight"));
        });

}  // namespace tailor::criteria

// ---- search/first_improvement.cpp: the example strategy ----
namespace tailor::search {
namespace {

/// Takes the first move in move order that improves the cost by at least
/// `min_gain` (a fraction of the current cost) instead of the best one.
class FirstImprovementSearch final : public SearchStrategy {
 public:
  explicit FirstImprovementSearch(double min_gain) : min_gain_(min_gain) {}
  std::string name() const override { return "example-first-improvement"; }
  using SearchStrategy::run;
  SearchResult run(const SearchState& initial, const criteria::Criterion& criterion,
                   const SearchOptions& options, SearchObserver* observer) const override {
    SearchDriver d(criterion, options, observer);  // evaluation, visited set, log, limits
    SearchResult r;
    run_chain(
        d, d.start(initial), options.max_steps,
        [&](std::vector<Candidate>& cands, int cur) -> Candidate* {
          const double now = d.state(cur)->total_cost;
          for (Candidate& c : cands)
            if (c.ok && c.outcome != Outcome::Visited && improves(c.cost, now) &&
                now - c.cost >= min_gain_ * now)
              return &c;
          return nullptr;  // no improving move: converged
        },
        r.status);
    d.finish(r);
    return r;
  }

 private:
  double min_gain_;
};

}  // namespace

TAILOR_REGISTER_STRATEGY(
        .name = "example-first-improvement",
        .description = "the first improving move (docs/extending.md example)", .rank = 100,
        .options = {{.key = "min_gain",
                     .kind = core::OptionSpec::Kind::Number,
                     .description = "Least relative gain of a taken move",
                     .default_value = 0.0,
                     .min = 0,
                     .max = 1}},
        .make = [](const core::PluginOptions& o) {
          return std::make_unique<FirstImprovementSearch>(o.number("min_gain"));
        });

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
      mesh::TriangleMesh(best.positions.to_vector(), best.triangles.to_vector()), best.cycles,
      &best.pants);
  EXPECT_TRUE(v.valid) << v.reason;
  EXPECT_LE(r.best.total_cost, initial.total_cost);
  EXPECT_EQ(r.status, search::SearchStatus::Converged);
}

TEST(ExamplePlugins, OptionsAreDeclaredCheckedAndRoundTrip) {
  // The registries list the options with their flags (the CLI's --z-weight, --min-gain).
  bool z = false, gain = false;
  for (const auto& o : criteria::CriterionRegistry::instance().shared_options())
    z = z || (o.spec.flag() == "--z-weight" &&
              o.owners == std::vector<std::string>{"example-manhattan"});
  for (const auto& o : search::StrategyRegistry::instance().shared_options())
    gain = gain || o.spec.flag() == "--min-gain";
  EXPECT_TRUE(z);
  EXPECT_TRUE(gain);
  // Defaults, given values, one-line errors.
  const auto& specs = criteria::criterion_option_specs("example-manhattan");
  const core::PluginOptions defaults("criterion 'example-manhattan'", specs);
  EXPECT_EQ(defaults.number("z_weight"), 1.0);
  const core::PluginOptions given("criterion 'example-manhattan'", specs, {{"z_weight", 3.0}});
  EXPECT_EQ(given.number("z_weight"), 3.0);
  // JSON round trip: what a run records builds the same options again.
  const core::PluginOptions again("criterion 'example-manhattan'", specs, given.to_json());
  EXPECT_EQ(again.to_json(), given.to_json());
  for (const nlohmann::json& bad :
       {nlohmann::json{{"z_weight", 0.0}}, nlohmann::json{{"z_weight", "heavy"}},
        nlohmann::json{{"alpha_m", 1.0}}}) {
    try {
      criteria::make_criterion("example-manhattan", bad);
      ADD_FAILURE() << bad.dump() << " accepted";
    } catch (const InvalidInput& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("example-manhattan"), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
  EXPECT_THROW(search::make_strategy("example-first-improvement", {{"min_gain", 2.0}}),
               InvalidInput);
  // The option changes the criterion: z costs three times as much.
  const auto heavy = criteria::make_criterion("example-manhattan", {{"z_weight", 3.0}});
  const Eigen::Vector3d o(0, 0, 0), up(0, 0, 1);
  EXPECT_EQ(heavy->edge_weight(o, up, {}, {}), 3.0);
}

}  // namespace
}  // namespace tailor
