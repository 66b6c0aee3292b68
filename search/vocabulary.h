// The search's vocabulary, in one place: what happened to an evaluated
// candidate (Outcome), why a search stopped (SearchStatus) and the kind of a
// logged step (StepKind). Each is an enum with exactly one string spelling,
// used by every strategy, the trajectory log (writer and reader, whose HDF5
// enum codes are the numeric values below), the JSON output and the plots.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace tailor::search {

/// What a search did with an evaluated candidate move. The numeric values are
/// the codes of the log's /candidates `outcome` enum: never renumber them.
enum class Outcome : std::int8_t {
  Accepted = 0,   // became an accepted state (a logged step)
  Rejected = 1,   // evaluated from an accepted state and not taken
  Failed = 2,     // the move could not be made (no valid cycle); cost is NaN
  Visited = 3,    // led to a state already reached, so it was not considered again
  Lookahead = 4,  // evaluated inside a lookahead (a state that was never accepted)
};

/// Why a search stopped.
enum class SearchStatus : std::int8_t {
  None,         // strategy "none": no search was run
  Converged,    // no candidate improves the cost (greedy, lookahead, beam's tail)
  MaxSteps,     // the --max-steps budget of accepted moves ran out
  TimeLimit,    // the --time-limit ran out
  MaxStates,    // exhaustive: the --max-states budget ran out
  Exhausted,    // every reachable state was explored (exhaustive) or the beam ran dry
  DepthLimit,   // beam: the depth limit was reached (and the greedy tail had ended)
  Interrupted,  // stopped from outside (a progress callback or a signal)
};

/// The kind of a logged step: the initial decomposition or the move that made it.
enum class StepKind : std::int8_t { Init, A, S };

std::string_view to_string(Outcome o);
std::string_view to_string(SearchStatus s);
std::string_view to_string(StepKind k);
/// One-line meaning, for help texts and docs.
std::string_view describe(Outcome o);
std::string_view describe(SearchStatus s);

std::optional<Outcome> parse_outcome(std::string_view text);
std::optional<SearchStatus> parse_search_status(std::string_view text);
std::optional<StepKind> parse_step_kind(std::string_view text);

inline constexpr std::array<Outcome, 5> kAllOutcomes = {
    Outcome::Accepted, Outcome::Rejected, Outcome::Failed, Outcome::Visited, Outcome::Lookahead};
inline constexpr std::array<SearchStatus, 8> kAllSearchStatuses = {
    SearchStatus::None,       SearchStatus::Converged,  SearchStatus::MaxSteps,
    SearchStatus::TimeLimit,  SearchStatus::MaxStates,  SearchStatus::Exhausted,
    SearchStatus::DepthLimit, SearchStatus::Interrupted};
inline constexpr std::array<StepKind, 3> kAllStepKinds = {StepKind::Init, StepKind::A, StepKind::S};

}  // namespace tailor::search
