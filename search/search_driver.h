// Shared machinery of the search strategies: parallel evaluation of a
// state's candidate moves on every surface (deterministic: results are
// indexed by move order), the visited set, step numbering, limits and
// observer calls.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "search/search.h"

namespace tailor::search {

/// A key identifying the isotopy class of a decomposition well enough to
/// detect revisits: for each cycle its set of input-mesh vertices (refined
/// vertices differ between runs of the same class) and its rounded cost.
std::vector<std::size_t> state_key(const pd::Decomposition& dec);
/// The same for a joint state: the surfaces' keys in surface order.
std::vector<std::size_t> state_key(const SearchState& state);

class SearchDriver {
 public:
  SearchDriver(const criteria::Criterion& criterion, const SearchOptions& options,
               SearchObserver* observer);

  /// Records the initial state as step 0 and returns its index.
  int start(const SearchState& initial);
  /// Evaluates every move of accepted state `step` in parallel (every
  /// surface of every candidate is one task; a move that fails on any surface
  /// fails). Candidates whose result was visited before get Outcome::Visited;
  /// failures Outcome::Failed; the rest Outcome::Rejected until one is accepted.
  std::vector<Candidate> expand(int step);
  /// Evaluates every move of any state (e.g. inside a lookahead), reported
  /// as evaluated from accepted step `from_step`.
  std::vector<Candidate> evaluate(const std::shared_ptr<const SearchState>& state, int from_step);
  /// The accepted step holding a state of the same class, or -1.
  int step_of(const SearchState& state) const;
  /// Accepts candidate `c` (evaluated from its from_step) as a new step.
  int accept(const Candidate& c);
  /// Reports a batch of candidates to the observer (after outcomes are final).
  void report(const std::vector<Candidate>& rows);

  const std::shared_ptr<const SearchState>& state(int step) const { return steps_[step].state; }
  int n_steps() const { return static_cast<int>(steps_.size()); }
  bool out_of_time() const;
  double elapsed() const;
  int evaluated() const { return evaluated_; }
  void mark_visited(const SearchState& s) { visited_.insert(state_key(s)); }
  bool visited(const SearchState& s) const { return visited_.count(state_key(s)) > 0; }
  void progress(const std::string& line) const {
    if (options_.progress) options_.progress(line);
  }
  const SearchOptions& options() const { return options_; }
  /// Fills `r` from the lowest-cost accepted state (ties: the earliest),
  /// with counts and time.
  void finish(SearchResult& r) const;

 private:
  const criteria::Criterion& criterion_;
  SearchOptions options_;
  SearchObserver* observer_;
  std::vector<SearchStep> steps_;
  std::set<std::vector<std::size_t>> visited_;
  std::map<std::vector<std::size_t>, int> step_of_key_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_accept_;
  int evaluated_ = 0;
};

/// Whether `a` is a strictly better cost than `b` (relative tolerance, so
/// rounding noise never counts as an improvement).
inline bool improves(double a, double b) { return a < b - 1e-12 * std::abs(b); }

}  // namespace tailor::search
