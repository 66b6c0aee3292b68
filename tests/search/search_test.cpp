// Invariants of the search strategies: every accepted state is a valid
// decomposition, greedy never increases the cost, beam (width >= 2) ends no
// worse than greedy, exhaustive returns the best state it reached, and
// results do not depend on the thread count.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "criteria/builtin.h"
#include "framework/core/error.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/initial_decomposition.h"
#include "framework/pd/validate.h"
#include "pd/pd_test_support.h"
#include "search/search.h"
#include "search/search_driver.h"
#include "search/search_test_support.h"
#include "test_support.h"

namespace tailor::search {
namespace {

void expect_valid(const SearchState& s) {
  ASSERT_EQ(s.n_surfaces(), 1);
  const pd::Decomposition& d = s.surface(0);
  const pd::ValidationReport r = pd::validate_decomposition(
      mesh::TriangleMesh(d.positions.to_vector(), d.triangles.to_vector()), d.cycles, &d.pants);
  EXPECT_TRUE(r.valid) << r.reason;
}

SearchResult run(const std::string& strategy, const pd::Decomposition& initial,
                 const SearchOptions& options, Recorder* rec = nullptr,
                 const nlohmann::json& own = nlohmann::json::object()) {
  criteria::LengthCriterion length;
  return make_strategy(strategy, own)->run(initial, length, options, rec);
}

// Small beams for the thread test; other strategies take their defaults.
nlohmann::json own_options(const std::string& strategy) {
  if (strategy == "beam") return {{"beam_width", 2}, {"beam_depth", 6}};
  return nlohmann::json::object();
}

pd::Decomposition initial_of(const mesh::TriangleMesh& m) {
  criteria::LengthCriterion length;
  return pd::initial_decomposition(m, length, {.pairing = pd::Pairing::Order});
}

void check_strategies(const pd::Decomposition& initial) {
  Recorder greedy_rec;
  const SearchResult greedy = run("greedy", initial, {}, &greedy_rec);
  ASSERT_FALSE(greedy_rec.steps.empty());
  for (std::size_t i = 0; i < greedy_rec.steps.size(); ++i) {
    expect_valid(*greedy_rec.steps[i].state);
    if (i > 0) {
      EXPECT_LT(greedy_rec.steps[i].state->total_cost, greedy_rec.steps[i - 1].state->total_cost);
      EXPECT_EQ(greedy_rec.steps[i].parent, static_cast<int>(i) - 1);
    }
  }
  EXPECT_LE(greedy.best.total_cost, initial.total_cost);
  EXPECT_EQ(greedy.status, SearchStatus::Converged);
  // Every candidate is logged with an outcome; exactly one accepted per step.
  int accepted = 0;
  for (const Candidate& c : greedy_rec.candidates) accepted += c.outcome == Outcome::Accepted;
  EXPECT_EQ(accepted, greedy.accepted_steps);

  Recorder beam_rec;
  const SearchResult beam =
      run("beam", initial, {}, &beam_rec, {{"beam_width", 2}, {"beam_depth", 30}});
  EXPECT_LE(beam.best.total_cost, greedy.best.total_cost * (1 + 1e-12));
  for (const auto& s : beam_rec.steps) expect_valid(*s.state);

  Recorder ex_rec;
  const SearchResult ex = run("exhaustive", initial, {}, &ex_rec, {{"max_states", 25}});
  double min_cost = ex_rec.steps[0].state->total_cost;
  for (const auto& s : ex_rec.steps) {
    expect_valid(*s.state);
    min_cost = std::min(min_cost, s.state->total_cost);
  }
  EXPECT_EQ(ex.best.total_cost, min_cost);
  EXPECT_LE(static_cast<int>(ex_rec.steps.size()), 25);

  const SearchResult look =
      run("lookahead", initial, {.max_steps = 5}, nullptr, {{"lookahead_depth", 2}});
  expect_valid(look.best);
  EXPECT_EQ(look.best.surface(0).total_cost, look.best.total_cost);
  EXPECT_LE(look.best.total_cost, initial.total_cost);
}

TEST(Search, StrategiesOnGeneratedSurfaces) {
  check_strategies(initial_of(testing::generated_surface(3, 3000)));
  check_strategies(initial_of(testing::with_holes(testing::generated_surface(2, 3000), 2)));
}

TEST(Search, StrategiesOnRealModels) {
  const auto dir = testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  for (const char* name : {"fertility.off", "double_torus_3holes.off", "sy.off"}) {
    SCOPED_TRACE(name);
    check_strategies(initial_of(mesh::load_mesh((*dir / name).string())));
  }
}

void expect_thread_independent(const pd::Decomposition& initial) {
  for (const char* strategy : {"greedy", "beam"}) {
    SCOPED_TRACE(strategy);
    SearchResult one, two;
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
      one = run(strategy, initial, {}, nullptr, own_options(strategy));
    }
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
      two = run(strategy, initial, {}, nullptr, own_options(strategy));
    }
    EXPECT_EQ(one.best_surface().cycles, two.best_surface().cycles);
    EXPECT_EQ(one.best.total_cost, two.best.total_cost);
    EXPECT_EQ(one.best_step, two.best_step);
  }
}

TEST(Search, SameResultForAnyThreadCount) {
  expect_thread_independent(initial_of(testing::generated_surface(4, 4000)));
  const auto dir = testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found (generated surface checked)";
  expect_thread_independent(initial_of(mesh::load_mesh((*dir / "fertility.off").string())));
}

TEST(Search, LimitsAreHonoured) {
  const pd::Decomposition initial = initial_of(testing::generated_surface(3, 3000));
  Recorder rec;
  const SearchResult r = run("greedy", initial, {.max_steps = 1}, &rec);
  EXPECT_LE(r.accepted_steps, 1);
  EXPECT_LE(rec.steps.size(), 2u);
  const SearchResult none = run("none", initial, {});
  EXPECT_EQ(none.best_surface().cycles, initial.cycles);
  EXPECT_THROW(run("greedy", initial, {.max_steps = -1}), tailor::InvalidInput);
  EXPECT_THROW(make_strategy("simulated-annealing"), tailor::InvalidInput);
}

// A strategy may retire the steps it will not expand again: their states are
// released (the best one only when it stops being the best), and a retired
// step's state is an error, not a dangling pointer. Candidates without kept
// states get bitwise the same state when taken.
TEST(SearchDriver, RetiredStepsReleaseTheirStatesAndDroppedCandidatesComeBackTheSame) {
  criteria::LengthCriterion length;
  const pd::Decomposition initial = initial_of(testing::generated_surface(3, 3000));
  SearchOptions options;
  SearchDriver keep(length, options, nullptr), drop(length, options, nullptr);
  drop.keep_candidate_states(false);
  const int s0 = keep.start(make_state({initial}));
  drop.start(make_state({initial}));
  std::vector<Candidate> a = keep.expand(s0), b = drop.expand(s0);
  ASSERT_EQ(a.size(), b.size());
  Candidate* best = nullptr;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].ok, b[k].ok);
    if (!a[k].ok) continue;
    EXPECT_TRUE(a[k].state);
    EXPECT_FALSE(b[k].state) << "no state kept";
    EXPECT_EQ(a[k].cost, b[k].cost);
    EXPECT_EQ(a[k].key, b[k].key);
    ASSERT_TRUE(drop.materialize(b[k]));
    EXPECT_EQ(b[k].state->total_cost, a[k].state->total_cost);
    EXPECT_EQ(b[k].state->surface(0).cycles, a[k].state->surface(0).cycles);
    EXPECT_EQ(b[k].state->surface(0).triangles, a[k].state->surface(0).triangles);
    if (!best || a[k].cost < best->cost) best = &a[k];
  }
  ASSERT_TRUE(best && best->cost < initial.total_cost);
  // Accept the best move: step 1 becomes the best; retiring step 0 frees it.
  const int s1 = keep.accept(*best);
  keep.retire(s0);
  EXPECT_THROW(keep.state(s0), std::logic_error);
  EXPECT_TRUE(keep.state(s1));
  // The best step keeps its state when retired; the result is still there.
  keep.retire(s1);
  EXPECT_TRUE(keep.state(s1));
  SearchResult r;
  keep.finish(r);
  EXPECT_EQ(r.best_step, s1);
  EXPECT_EQ(r.best.total_cost, best->cost);
  keep.restore(s0, std::make_shared<const SearchState>(make_state({initial})));
  EXPECT_EQ(keep.state(s0)->total_cost, initial.total_cost);
}

// The result's state total is the best surface's total (one surface, weight 1).
TEST(Search, ResultTotalIsTheBestSurfacesTotal) {
  const pd::Decomposition initial = initial_of(testing::generated_surface(3, 3000));
  for (const std::string& strategy : strategy_names()) {
    SCOPED_TRACE(strategy);
    const SearchResult r = run(strategy, initial, {.max_steps = 3}, nullptr, own_options(strategy));
    EXPECT_EQ(r.best.total_cost, r.best_surface().total_cost);
  }
}

}  // namespace
}  // namespace tailor::search
