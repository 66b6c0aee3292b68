// Beam search with the greedy chain kept inside the beam (and continued
// alone past the depth limit), so the result is never worse than greedy's.
#include <algorithm>

#include "search/registry.h"
#include "search/strategies.h"

namespace tailor::search {

TAILOR_REGISTER_STRATEGY(
        .name = "beam", .description = "the --beam-width cheapest states per depth, then greedy",
        .rank = 3,
        .options = {{.key = "beam_width",
                     .kind = core::OptionSpec::Kind::Integer,
                     .description = "States kept per depth",
                     .default_value = 4,
                     .min = 1},
                    {.key = "beam_depth",
                     .kind = core::OptionSpec::Kind::Integer,
                     .description = "Depth limit, then the greedy chain alone",
                     .default_value = 20,
                     .min = 1}},
        .make = [](const core::PluginOptions& o) {
          return std::make_unique<BeamSearch>(o.integer("beam_width"), o.integer("beam_depth"));
        });

SearchResult BeamSearch::run(const SearchState& initial, const criteria::Criterion& criterion,
                             const SearchOptions& options, SearchObserver* observer) const {
  SearchDriver d(criterion, options, observer);
  d.keep_candidate_states(false);  // many candidates alive at once: states on demand
  std::vector<int> beam{d.start(initial)};
  int greedy = 0;
  bool greedy_alive = true;
  SearchResult r;
  r.status = SearchStatus::DepthLimit;
  for (int depth = 1; depth <= depth_; ++depth) {
    if (d.out_of_time()) {
      r.status = SearchStatus::TimeLimit;
      break;
    }
    std::vector<std::vector<Candidate>> per_state;
    for (int s : beam) per_state.push_back(d.expand(s));
    // The greedy chain's next state.
    Candidate* greedy_child = nullptr;
    if (greedy_alive) {
      for (std::size_t b = 0; b < beam.size(); ++b)
        if (beam[b] == greedy) {
          auto* c = const_cast<Candidate*>(best_candidate(per_state[b], true));
          while (c && !d.materialize(*c))
            c = const_cast<Candidate*>(best_candidate(per_state[b], true));
          if (c && improves(c->cost, d.state(greedy)->total_cost)) greedy_child = c;
        }
      if (!greedy_child) greedy_alive = false;
    }
    std::vector<Candidate*> pool;
    for (auto& cands : per_state)
      for (Candidate& c : cands)
        if (c.ok && c.outcome != Outcome::Visited) pool.push_back(&c);
    std::stable_sort(pool.begin(), pool.end(),
                     [](const Candidate* a, const Candidate* b) { return a->cost < b->cost; });
    std::vector<int> next;
    if (greedy_child) {
      const int existing = d.step_of(*greedy_child);
      if (existing >= 0) {
        d.restore(existing, greedy_child->state);  // the same class, materialized above
        greedy = existing;
        if (std::find(beam.begin(), beam.end(), existing) != beam.end()) next.push_back(existing);
      } else {
        greedy_child->outcome = Outcome::Accepted;
        greedy = d.accept(*greedy_child);
        next.push_back(greedy);
      }
    }
    for (Candidate* c : pool) {
      if (static_cast<int>(next.size()) >= width_) break;
      if (c == greedy_child) continue;
      if (d.visited(*c)) {  // reached twice within this depth
        c->outcome = Outcome::Visited;
        continue;
      }
      if (!d.materialize(*c)) continue;
      c->outcome = Outcome::Accepted;
      next.push_back(d.accept(*c));
    }
    for (const auto& cands : per_state) d.report(cands);
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    if (next.empty()) {
      r.status = SearchStatus::Exhausted;
      break;
    }
    // States that left the beam are not expanded again (the greedy chain's is kept).
    for (int s : beam)
      if (s != greedy && std::find(next.begin(), next.end(), s) == next.end()) d.retire(s);
    beam = std::move(next);
  }
  // Past the depth limit, the greedy chain runs on alone until it
  // converges, so the result is never worse than greedy's.
  if (r.status == SearchStatus::DepthLimit && greedy_alive) {
    SearchStatus tail_status = SearchStatus::Converged;
    run_chain(d, greedy, options.max_steps, greedy_choice(d), tail_status);
    if (tail_status == SearchStatus::TimeLimit) r.status = SearchStatus::TimeLimit;
  }
  d.finish(r);
  return r;
}

}  // namespace tailor::search
