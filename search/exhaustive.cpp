// Exhaustive breadth-first search over reachable states up to a budget, and
// the trivial "none" strategy.
#include <deque>

#include <fmt/format.h>

#include "framework/core/error.h"
#include "search/registry.h"
#include "search/strategies.h"

namespace tailor::search {

SearchResult ExhaustiveSearch::run(const SearchState& initial, const criteria::Criterion& criterion,
                                   const SearchOptions& options, SearchObserver* observer) const {
  SearchDriver d(criterion, options, observer);
  d.keep_candidate_states(false);  // many candidates alive at once: states on demand
  std::deque<int> queue{d.start(initial)};
  SearchResult r;
  r.status = SearchStatus::Exhausted;
  while (!queue.empty()) {
    if (d.n_steps() >= max_states_) {
      r.status = SearchStatus::MaxStates;
      break;
    }
    if (d.out_of_time()) {
      r.status = SearchStatus::TimeLimit;
      break;
    }
    const int s = queue.front();
    queue.pop_front();
    std::vector<Candidate> cands = d.expand(s);
    d.retire(s);  // expanded once: breadth-first never comes back
    for (Candidate& c : cands) {
      if (!c.ok || d.visited(c)) {
        if (c.ok) c.outcome = Outcome::Visited;
        continue;
      }
      if (d.n_steps() >= max_states_) break;
      if (!d.materialize(c)) continue;
      c.outcome = Outcome::Accepted;
      queue.push_back(d.accept(c));
    }
    d.report(cands);
  }
  d.finish(r);
  return r;
}

SearchResult NoSearch::run(const SearchState& initial, const criteria::Criterion& criterion,
                           const SearchOptions& options, SearchObserver* observer) const {
  SearchDriver d(criterion, options, observer);
  d.start(initial);
  SearchResult r;
  r.best = initial;
  r.status = SearchStatus::None;
  r.seconds = d.elapsed();
  return r;
}

TAILOR_REGISTER_STRATEGY(
        .name = "none", .description = "the initial decomposition", .rank = 0,
        .make = [](const core::PluginOptions&) { return std::make_unique<NoSearch>(); });
TAILOR_REGISTER_STRATEGY(
        .name = "exhaustive", .description = "breadth-first until --max-states, the best of them",
        .rank = 4,
        .options = {{.key = "max_states",
                     .kind = core::OptionSpec::Kind::Integer,
                     .description = "States kept at most",
                     .default_value = 200,
                     .min = 1}},
        .make = [](const core::PluginOptions& o) {
          return std::make_unique<ExhaustiveSearch>(o.integer("max_states"));
        });

std::vector<std::string> strategy_names() { return StrategyRegistry::instance().names(); }

const std::vector<core::OptionSpec>& strategy_option_specs(const std::string& name) {
  return StrategyRegistry::instance().get(name, "search strategy").options;
}

std::unique_ptr<SearchStrategy> make_strategy(const std::string& name,
                                              const nlohmann::json& options) {
  const auto& entry = StrategyRegistry::instance().get(name, "search strategy");
  return entry.make(core::PluginOptions(fmt::format("search '{}'", name), entry.options, options));
}

}  // namespace tailor::search
