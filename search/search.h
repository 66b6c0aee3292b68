// Search over isotopy classes of pants decompositions (paper §3.2): the
// SearchStrategy plugin interface, its options and result, the observer that
// receives every evaluated candidate and accepted state (for the trajectory
// log), and the registry of built-in strategies (greedy, lookahead, beam,
// exhaustive, none).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framework/core/criterion.h"
#include "framework/pd/decomposition.h"
#include "framework/pd/moves.h"

namespace tailor::search {

struct SearchOptions {
  int max_steps = 100;      // accepted moves (greedy/lookahead) or depth levels (beam); >= 0
  double time_limit = 0;    // seconds of wall time; 0 = none
  int lookahead_depth = 2;  // lookahead: moves looked ahead per decision, >= 1
  int beam_width = 4;       // beam: states kept per depth, >= 1
  int beam_depth = 20;      // beam: depth limit, >= 1
  int max_states = 200;     // exhaustive: states evaluated at most, >= 1
  pd::KernelKind kernel = pd::KernelKind::Fast;
  /// One line per step for long runs; may be empty.
  std::function<void(const std::string&)> progress;
  bool is_valid(std::string* why) const;
};

/// A move evaluated from an accepted state.
struct Candidate {
  int from_step = 0;  // index of the accepted state it was evaluated from
  pd::MoveSpec move;
  bool ok = false;
  std::string failure;
  double cost = 0;  // total cost of the resulting decomposition (when ok)
  double seconds = 0;
  std::string outcome;  // "accepted", "rejected", "visited" or "failed"
  std::shared_ptr<const pd::Decomposition> state;
};

/// A state the search accepted (kept): the initial one is step 0.
struct SearchStep {
  int index = 0;
  int parent = -1;
  bool is_initial = true;
  pd::MoveSpec move;
  std::shared_ptr<const pd::Decomposition> state;
  double seconds = 0;  // time spent producing it
  double elapsed = 0;  // since the search started
};

class SearchObserver {
 public:
  virtual ~SearchObserver() = default;
  virtual void on_step(const SearchStep& /*step*/) {}
  virtual void on_candidates(const std::vector<Candidate>& /*rows*/) {}
};

struct SearchResult {
  pd::Decomposition best;
  int best_step = 0;
  int accepted_steps = 0;  // states accepted after the initial one
  int evaluated = 0;       // candidates evaluated
  std::string status;      // "converged", "max_steps", "time_limit", "max_states", "exhausted"
  double seconds = 0;
};

class SearchStrategy {
 public:
  SearchStrategy() = default;
  SearchStrategy(const SearchStrategy&) = delete;
  SearchStrategy& operator=(const SearchStrategy&) = delete;
  virtual ~SearchStrategy() = default;
  virtual std::string name() const = 0;
  virtual SearchResult run(const pd::Decomposition& initial, const criteria::Criterion& criterion,
                           const SearchOptions& options, SearchObserver* observer) const = 0;
};

/// \throw InvalidInput for unknown names.
std::unique_ptr<SearchStrategy> make_strategy(const std::string& name);
std::vector<std::string> strategy_names();

}  // namespace tailor::search
