// Shared machinery of the search strategies: parallel evaluation of a
// state's candidate moves on every surface (deterministic: results are
// indexed by move order), the visited set, step numbering, limits and
// observer calls.
#pragma once

#include <chrono>
#include <cstdint>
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
/// One key entry per cycle of `dec`, in cycle order (state_key sorts them).
std::vector<std::size_t> cycle_keys(const pd::Decomposition& dec);

/// Cycle matching (SearchOptions::cycle_matching): each surface's scale, its
/// initial total cycle cost over surface 0's (1 for surface 0).
std::vector<double> cycle_matching_scales(const SearchState& initial);
/// The matching term of a state (before its weight): over cycles c and
/// surfaces k >= 1, the part of |cost_k(c) / scale_k - cost_0(c)| above 25 %
/// of the two's mean.
double cycle_matching_term(const SearchState& state, const std::vector<double>& scale);
/// The key entry of cycle `c` alone.
std::size_t cycle_key(const pd::Decomposition& dec, int c);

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
  /// as evaluated from accepted step `from_step`. Incremental search: when
  /// `state` came from a move on a state evaluated before, the moves whose
  /// pants that move left unchanged are reused (Candidate::reused, no state
  /// yet); the others are evaluated in parallel.
  std::vector<Candidate> evaluate(const std::shared_ptr<const SearchState>& state, int from_step);
  /// Whether evaluated candidates keep their states (default) or only their
  /// costs and keys, materialize() applying the move again when a strategy
  /// takes one (bitwise the same state: moves are deterministic). Strategies
  /// that hold many candidates at once (beam, lookahead, exhaustive) drop
  /// them: a state is a copy of the mesh arrays, so width x moves states
  /// were alive at each depth of a beam (2.2 GB at width 8 on 100K vertices);
  /// taking one costs one more move. Kept states are also limited to
  /// kCandidateStateBudget bytes per evaluation (greedy at 1M vertices).
  void keep_candidate_states(bool keep) { keep_candidate_states_ = keep; }
  static constexpr std::size_t kCandidateStateBudget = std::size_t(1) << 30;
  /// Gives a reused candidate its state by applying its move to its origin.
  /// Should that fail after all, the candidate becomes Failed (ok = false).
  /// Returns c.ok: whether the candidate can be taken.
  bool materialize(Candidate& c);
  /// The accepted step holding a state of the same class, or -1.
  int step_of(const SearchState& state) const;
  int step_of(const Candidate& c) const;
  /// Accepts candidate `c` (evaluated from its from_step) as a new step; its
  /// state must exist (materialize() first).
  int accept(const Candidate& c);
  /// Reports a batch of candidates to the observer (after outcomes are final).
  void report(const std::vector<Candidate>& rows);

  /// The state of accepted step `step`. \pre the step is not retired, or is the best.
  const std::shared_ptr<const SearchState>& state(int step) const;
  /// Tells the driver that the strategy will not expand step `step` again:
  /// its state is released unless it is the best so far (then when it stops
  /// being the best). The log has it already; keeping every accepted state
  /// held a mesh copy per step (160 steps of a beam at 100K vertices: 1.4 GB).
  void retire(int step);
  /// Gives a retired step its state back (the same class, e.g. a
  /// materialized candidate that step_of() found to be this step).
  void restore(int step, const std::shared_ptr<const SearchState>& state);
  int n_steps() const { return static_cast<int>(steps_.size()); }
  bool out_of_time() const;
  double elapsed() const;
  int evaluated() const { return evaluated_; }
  int reused() const { return reused_; }
  void mark_visited(const SearchState& s) { visited_.insert(state_key(s)); }
  bool visited(const SearchState& s) const { return visited_.count(state_key(s)) > 0; }
  bool visited(const Candidate& c) const { return visited_.count(c.key) > 0; }
  void progress(const std::string& line) const {
    if (options_.progress) options_.progress(line);
  }
  const SearchOptions& options() const { return options_; }
  /// Fills `r` from the lowest-cost accepted state (ties: the earliest),
  /// with counts and time.
  void finish(SearchResult& r) const;

 private:
  /// Whether surface k > 0's moves follow surface 0's (options.move_guide).
  bool guided(int n_surfaces) const { return n_surfaces > 1 && bool(options_.move_guide); }
  /// The move on surface k of `from`; on a guided search (k > 0) along
  /// surface 0's result `first`, and failed without trying when that failed.
  pd::MoveResult apply_on_surface(const SearchState& from, int k, const pd::MoveSpec& move,
                                  const pd::MoveResult* first) const;

  /// A joint state's total: the weighted surface costs, plus the cycle
  /// matching term (SearchOptions::cycle_matching) over the cycles' costs.
  double joint_total(const std::vector<double>& surface_costs,
                     const std::vector<std::vector<double>>& cycle_costs) const;

  const criteria::Criterion& criterion_;
  SearchOptions options_;
  std::vector<double> matching_scale_;  // per surface, set by start()
  SearchObserver* observer_;
  std::vector<SearchStep> steps_;
  std::set<std::vector<std::size_t>> visited_;
  std::map<std::vector<std::size_t>, int> step_of_key_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_accept_;
  int evaluated_ = 0, reused_ = 0;
  bool keep_candidate_states_ = true;
  std::vector<double> step_costs_;
  std::vector<char> retired_;
  int best_step_ = 0;  // lowest cost, the earliest of equals

  // Incremental search. A state made by a move records its parent and the
  // pants the move replaced; an evaluated state records every move's result
  // in a few numbers, which its children reuse for moves whose pants were
  // not replaced (their region, hence their result, is the same).
  struct Lineage {
    std::uint64_t parent = 0;
    std::vector<int> changed_pants;
  };
  struct MoveRecord {
    pd::MoveSpec move;
    bool ok = false;
    std::string failure;
    // Per surface: the new cycle's cost and the change of the patch cost, so
    // a reused result's total is summed exactly as a computed one is (equal
    // states reached in another order must tie exactly, e.g. in a lookahead).
    std::vector<double> new_cycle_cost, patch_delta;
    std::vector<std::size_t> moved_cycle_key;  // per surface: the new cycle's key entry
  };
  std::shared_ptr<const SearchState> adopt(SearchState state, std::uint64_t parent,
                                           std::vector<int> changed_pants);
  std::uint64_t next_serial_ = 1;
  std::map<std::uint64_t, Lineage> lineage_;
  std::map<std::uint64_t, std::vector<MoveRecord>> records_;
};

/// Whether `a` is a strictly better cost than `b` (relative tolerance, so
/// rounding noise never counts as an improvement).
inline bool improves(double a, double b) { return a < b - 1e-12 * std::abs(b); }

}  // namespace tailor::search
