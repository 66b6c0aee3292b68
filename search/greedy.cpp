// The paper's greedy search (§3.2): take the best improving move until none
// improves.
#include "search/registry.h"
#include "search/strategies.h"

namespace tailor::search {

TAILOR_REGISTER_STRATEGY(
        .name = "greedy", .description = "the cheapest improving move until none improves",
        .rank = 1,
        .make = [](const core::PluginOptions&) { return std::make_unique<GreedySearch>(); });

const Candidate* best_candidate(const std::vector<Candidate>& cands, bool include_visited) {
  const Candidate* best = nullptr;
  for (const Candidate& c : cands) {
    if (!c.ok || (!include_visited && c.outcome == Outcome::Visited)) continue;
    if (!best || c.cost < best->cost) best = &c;  // ties: the earlier move
  }
  return best;
}

int run_chain(SearchDriver& d, int cur, int max_steps, const Chooser& choose,
              SearchStatus& status) {
  status = SearchStatus::MaxSteps;
  for (int k = 0; k < max_steps; ++k) {
    if (d.out_of_time()) {
      status = SearchStatus::TimeLimit;
      break;
    }
    std::vector<Candidate> cands = d.expand(cur);
    Candidate* pick = choose(cands, cur);
    // A reused pick gets its state now; should it fail after all, choose again.
    while (pick && !d.materialize(*pick)) pick = choose(cands, cur);
    if (pick) pick->outcome = Outcome::Accepted;
    d.report(cands);
    if (!pick) {
      status = SearchStatus::Converged;
      break;
    }
    const int prev = cur;
    cur = d.accept(*pick);
    d.retire(prev);  // a chain never goes back
  }
  return cur;
}

Chooser greedy_choice(const SearchDriver& d) {
  return [&d](std::vector<Candidate>& cands, int cur) -> Candidate* {
    auto* best = const_cast<Candidate*>(best_candidate(cands, false));
    return best && improves(best->cost, d.state(cur)->total_cost) ? best : nullptr;
  };
}

SearchResult GreedySearch::run(const SearchState& initial, const criteria::Criterion& criterion,
                               const SearchOptions& options, SearchObserver* observer) const {
  SearchDriver d(criterion, options, observer);
  SearchResult r;
  run_chain(d, d.start(initial), options.max_steps, greedy_choice(d), r.status);
  d.finish(r);  // the last accepted state: costs strictly decrease
  return r;
}

}  // namespace tailor::search
