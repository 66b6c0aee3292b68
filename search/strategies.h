// The built-in search strategies. See docs/search.md for what each does and
// the guarantees tests check (greedy never increases the cost; beam with
// width >= 2 ends no worse than greedy; exhaustive returns the best state it
// reached; all give the same result for any thread count).
#pragma once

#include <functional>

#include "search/search.h"
#include "search/search_driver.h"

namespace tailor::search {

/// The lowest-cost successful candidate (ties: the earliest move), or null.
const Candidate* best_candidate(const std::vector<Candidate>& cands, bool include_visited);

/// Picks the candidate to accept from state `cur`, or null to stop.
using Chooser = std::function<Candidate*(std::vector<Candidate>& cands, int cur)>;
/// The chain shared by greedy, lookahead and beam's tail: from step `cur`,
/// expand, let `choose` pick, accept, until it declines (SearchStatus::Converged), the
/// step budget runs out (SearchStatus::MaxSteps) or the time limit (SearchStatus::TimeLimit).
/// Returns the last accepted step and sets `status`.
/// Greedy's choice: the cheapest candidate if it lowers the cost.
Chooser greedy_choice(const SearchDriver& d);

int run_chain(SearchDriver& d, int cur, int max_steps, const Chooser& choose, SearchStatus& status);

class NoSearch final : public SearchStrategy {
 public:
  std::string name() const override { return "none"; }
  using SearchStrategy::run;
  SearchResult run(const SearchState& initial, const criteria::Criterion& criterion,
                   const SearchOptions& options, SearchObserver* observer) const override;
};

class GreedySearch final : public SearchStrategy {
 public:
  std::string name() const override { return "greedy"; }
  using SearchStrategy::run;
  SearchResult run(const SearchState& initial, const criteria::Criterion& criterion,
                   const SearchOptions& options, SearchObserver* observer) const override;
};

/// At each step looks `lookahead_depth` moves ahead and takes the first move
/// of the cheapest sequence, if that sequence ends below the current cost.
class LookaheadSearch final : public SearchStrategy {
 public:
  explicit LookaheadSearch(int lookahead_depth = 2) : depth_(lookahead_depth) {}
  std::string name() const override { return "lookahead"; }
  using SearchStrategy::run;
  SearchResult run(const SearchState& initial, const criteria::Criterion& criterion,
                   const SearchOptions& options, SearchObserver* observer) const override;

 private:
  int depth_;
};

/// Keeps the `beam_width` cheapest new states per depth (always including
/// the greedy chain's next state) up to `beam_depth`, then lets the greedy
/// chain finish alone; returns the best state seen.
class BeamSearch final : public SearchStrategy {
 public:
  BeamSearch(int beam_width = 4, int beam_depth = 20) : width_(beam_width), depth_(beam_depth) {}
  std::string name() const override { return "beam"; }
  using SearchStrategy::run;
  SearchResult run(const SearchState& initial, const criteria::Criterion& criterion,
                   const SearchOptions& options, SearchObserver* observer) const override;

 private:
  int width_, depth_;
};

/// Breadth-first over the reachable states until `max_states` are kept;
/// returns the best of them (the reference the other strategies are
/// measured against).
class ExhaustiveSearch final : public SearchStrategy {
 public:
  explicit ExhaustiveSearch(int max_states = 200) : max_states_(max_states) {}
  std::string name() const override { return "exhaustive"; }
  using SearchStrategy::run;
  SearchResult run(const SearchState& initial, const criteria::Criterion& criterion,
                   const SearchOptions& options, SearchObserver* observer) const override;

 private:
  int max_states_;
};

}  // namespace tailor::search
