// Search over isotopy classes of pants decompositions (paper §3.2, and §4.2
// for several surfaces at once): the SearchState a search moves through (one
// decomposition per surface), the SearchStrategy plugin interface, its
// options and result, the observer that receives every evaluated candidate
// and accepted state (for the trajectory log), and the registry of built-in
// strategies (greedy, lookahead, beam, exhaustive, none). Strategies never
// learn how many surfaces a state holds: a move is applied to every surface
// and the state's cost is the weighted sum of theirs.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/core/criterion.h"
#include "framework/core/plugin_options.h"
#include "framework/pd/decomposition.h"
#include "framework/pd/moves.h"
#include "search/vocabulary.h"

namespace tailor::search {

struct SearchOptions {
  // Limits every strategy honours; a strategy's own options (beam width,
  // lookahead depth, ...) are its plugin options (make_strategy).
  int max_steps = 100;    // accepted moves of a chain (greedy, lookahead, beam's tail); >= 0
  double time_limit = 0;  // seconds of wall time; 0 = none
  pd::KernelKind kernel = pd::KernelKind::Fast;
  /// Weight of each surface's cost in a joint state's total (§4.2); empty =
  /// 1 for every surface. Otherwise one positive weight per surface.
  std::vector<double> surface_weights;
  /// Joint searches: weight of the cycles' length matching. A state's total
  /// is then the weighted sum of the surfaces' costs plus this weight times
  /// sum over cycles c and surfaces k >= 1 of the part of |b - a| above 25 %
  /// of (a + b) / 2, with a = cost_0(c), b = cost_k(c) / s_k, where s_k is
  /// surface k's initial total cycle cost over surface 0's (its scale; the
  /// 25 % are the edge paths' noise between remeshes of one shape). Corresponding cycles of a
  /// different length ratio than the surfaces' bound pants of different shapes, and a map between
  /// them is distorted there; with a weight the search prefers decompositions whose corresponding
  /// cycles are alike. 0 = off (each surface's own costs only).
  double cycle_matching = 0;
  /// Cycles no move may replace (e.g. the cycles bounding surgery pairs, so
  /// each pair stays one pants with its two holes).
  std::vector<int> frozen_cycles;
  /// Incremental search: after a move, the moves whose pants it left
  /// unchanged keep their result (cost change, failure) instead of being
  /// evaluated again; a kept move is applied for real only when a strategy
  /// takes it. Off: every move is evaluated from every state (for ablations
  /// and to check that both give the same search).
  bool incremental = true;
  /// Joint searches: the guide of surface k's move (k >= 1), made from
  /// surface 0's route for the same move (pd::MoveResult::route, in surface
  /// 0's frame), so that corresponding cycles stay in corresponding places
  /// (consistent::move_guides() carries it by the surfaces' alignment). An
  /// empty guide, or no function, leaves that surface's move unguided.
  std::function<pd::ArcGuide(int surface, const std::vector<Eigen::Vector3d>& route)> move_guide;
  /// One line per step for long runs; may be empty.
  std::function<void(const std::string&)> progress;
  bool is_valid(std::string* why) const;
};

/// What a search moves through: one decomposition per surface, with
/// isomorphic PD-graphs (cycle c, pants p and slot (c, side) correspond), so
/// the same move applies to every surface. A single-surface search holds one.
struct SearchState {
  std::vector<std::shared_ptr<const pd::Decomposition>> surfaces;
  double total_cost = 0;  // sum over surfaces of weight * that surface's total cost
  /// Set by the search driver to tell its states apart (0: not one of its states).
  std::uint64_t serial = 0;

  int n_surfaces() const { return static_cast<int>(surfaces.size()); }
  const pd::Decomposition& surface(int k) const { return *surfaces[k]; }
  std::vector<double> surface_costs() const;
};

/// A state of the given decompositions (copied), with total cost under `weights`
/// (empty = all 1). \throw InvalidInput when the decompositions are not
/// consistent (different cycle counts or pants slots) or weights are bad.
SearchState make_state(std::vector<pd::Decomposition> surfaces,
                       const std::vector<double>& weights = {});

/// A move evaluated from an accepted state.
struct Candidate {
  int from_step = 0;  // index of the accepted state it was evaluated from
  pd::MoveSpec move;
  bool ok = false;
  std::string failure;  // why it failed (which surface, what went wrong)
  double cost = 0;      // total cost of the resulting state (when ok)
  double seconds = 0;   // evaluation time, summed over surfaces
  Outcome outcome = Outcome::Rejected;
  /// The resulting state; null for a reused candidate until
  /// SearchDriver::materialize() (strategies call it before using the state).
  std::shared_ptr<const SearchState> state;
  /// The state the move applies to.
  std::shared_ptr<const SearchState> origin;
  /// Each surface's total cost of the result (when ok).
  std::vector<double> surface_costs;
  /// The result's isomorphism-class key (see state_key), for visited checks
  /// without the state.
  std::vector<std::size_t> key;
  /// Incremental search: the result was carried over from the origin's
  /// parent (the move's pants were unchanged), not evaluated again.
  bool reused = false;
};

/// A state the search accepted (kept): the initial one is step 0.
struct SearchStep {
  int index = 0;
  int parent = -1;
  bool is_initial = true;
  pd::MoveSpec move;
  std::shared_ptr<const SearchState> state;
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
  SearchState best;
  int best_step = 0;
  int accepted_steps = 0;  // states accepted after the initial one
  int evaluated = 0;       // candidates evaluated (computed or reused)
  int reused = 0;          // of those, carried over by incremental search
  SearchStatus status = SearchStatus::None;
  double seconds = 0;
  /// The best state's decomposition of surface k.
  const pd::Decomposition& best_surface(int k = 0) const { return best.surface(k); }
};

class SearchStrategy {
 public:
  SearchStrategy() = default;
  SearchStrategy(const SearchStrategy&) = delete;
  SearchStrategy& operator=(const SearchStrategy&) = delete;
  virtual ~SearchStrategy() = default;
  virtual std::string name() const = 0;
  /// Searches from `initial` (one or more surfaces).
  virtual SearchResult run(const SearchState& initial, const criteria::Criterion& criterion,
                           const SearchOptions& options, SearchObserver* observer) const = 0;
  /// Single-surface convenience: searches from one decomposition.
  SearchResult run(const pd::Decomposition& initial, const criteria::Criterion& criterion,
                   const SearchOptions& options, SearchObserver* observer) const {
    return run(make_state({initial}, options.surface_weights), criterion, options, observer);
  }
};

/// A registered strategy with its options (a JSON object of the keys it
/// declares; missing keys take their defaults).
/// \throw InvalidInput for unknown names or invalid options (one line).
std::unique_ptr<SearchStrategy> make_strategy(
    const std::string& name, const nlohmann::json& options = nlohmann::json::object());
std::vector<std::string> strategy_names();
/// The options strategy `name` declares. \throw InvalidInput for unknown names.
const std::vector<core::OptionSpec>& strategy_option_specs(const std::string& name);

}  // namespace tailor::search
