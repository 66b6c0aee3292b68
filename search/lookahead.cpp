// Lookahead search: each decision looks `lookahead_depth` moves ahead.
#include <limits>

#include "search/registry.h"
#include "search/strategies.h"

namespace tailor::search {

TAILOR_REGISTER_STRATEGY(
        .name = "lookahead",
        .description = "the first move of the cheapest --lookahead-depth sequence", .rank = 2,
        .options = {{.key = "lookahead_depth",
                     .kind = core::OptionSpec::Kind::Integer,
                     .description = "Moves looked ahead per decision",
                     .default_value = 2,
                     .min = 1}},
        .make = [](const core::PluginOptions& o) {
          return std::make_unique<LookaheadSearch>(o.integer("lookahead_depth"));
        });
namespace {

// The lowest cost reachable from `state` within `depth` more moves
// (including the state itself). Every evaluation is reported.
double min_reachable(SearchDriver& d, const std::shared_ptr<const SearchState>& state, int depth,
                     int from_step) {
  double best = state->total_cost;
  if (depth == 0 || d.out_of_time()) return best;
  std::vector<Candidate> cands = d.evaluate(state, from_step);
  for (Candidate& c : cands) {
    if (c.outcome == Outcome::Rejected) c.outcome = Outcome::Lookahead;
    if (!c.ok || c.outcome == Outcome::Visited) continue;
    if (depth == 1) {
      best = std::min(best, c.cost);  // a leaf: its cost is enough (no state needed)
    } else if (d.materialize(c)) {
      best = std::min(best, min_reachable(d, c.state, depth - 1, from_step));
    }
  }
  d.report(cands);
  return best;
}

}  // namespace

SearchResult LookaheadSearch::run(const SearchState& initial, const criteria::Criterion& criterion,
                                  const SearchOptions& options, SearchObserver* observer) const {
  SearchDriver d(criterion, options, observer);
  d.keep_candidate_states(false);  // many candidates alive at once: states on demand
  SearchResult r;
  run_chain(
      d, d.start(initial), options.max_steps,
      [&](std::vector<Candidate>& cands, int cur) -> Candidate* {
        double best_seq = std::numeric_limits<double>::infinity();
        Candidate* first = nullptr;
        for (Candidate& c : cands) {
          if (!c.ok || c.outcome == Outcome::Visited) continue;
          if (depth_ > 1 && !d.materialize(c)) continue;
          const double v = depth_ > 1 ? min_reachable(d, c.state, depth_ - 1, cur) : c.cost;
          if (v < best_seq) {  // ties: the earlier first move
            best_seq = v;
            first = &c;
          }
        }
        return first && improves(best_seq, d.state(cur)->total_cost) ? first : nullptr;
      },
      r.status);
  d.finish(r);  // the best state accepted (a lookahead step may go uphill on the way)
  return r;
}

}  // namespace tailor::search
