// The paper's greedy search (§3.2): take the best improving move until none
// improves.
#include "search/strategies.h"

namespace tailor::search {

const Candidate* best_candidate(const std::vector<Candidate>& cands, bool include_visited) {
  const Candidate* best = nullptr;
  for (const Candidate& c : cands) {
    if (!c.ok || (!include_visited && c.outcome == "visited")) continue;
    if (!best || c.cost < best->cost) best = &c;  // ties: the earlier move
  }
  return best;
}

SearchResult GreedySearch::run(const pd::Decomposition& initial,
                               const criteria::Criterion& criterion, const SearchOptions& options,
                               SearchObserver* observer) const {
  SearchDriver d(criterion, options, observer);
  int cur = d.start(initial);
  SearchResult r;
  r.status = "max_steps";
  for (int k = 0; k < options.max_steps; ++k) {
    if (d.out_of_time()) {
      r.status = "time_limit";
      break;
    }
    std::vector<Candidate> cands = d.expand(cur);
    Candidate* best = const_cast<Candidate*>(best_candidate(cands, false));
    if (!best || !improves(best->cost, d.state(cur)->total_cost)) {
      d.report(cands);
      r.status = "converged";
      break;
    }
    best->outcome = "accepted";
    d.report(cands);
    cur = d.accept(*best);
    ++r.accepted_steps;
  }
  d.finish(r);  // the last accepted state: costs strictly decrease
  return r;
}

}  // namespace tailor::search
