// String spellings of the search vocabulary (see vocabulary.h). Each table is
// the only place a spelling appears; parsing inverts the same table.
#include "search/vocabulary.h"

#include <utility>

namespace tailor::search {
namespace {

template <typename E, std::size_t N>
std::optional<E> parse_in(const std::array<E, N>& all, std::string_view text) {
  for (E e : all)
    if (to_string(e) == text) return e;
  return std::nullopt;
}

}  // namespace

std::string_view to_string(Outcome o) {
  switch (o) {
    case Outcome::Accepted:
      return "accepted";
    case Outcome::Rejected:
      return "rejected";
    case Outcome::Failed:
      return "failed";
    case Outcome::Visited:
      return "visited";
    case Outcome::Lookahead:
      return "lookahead";
  }
  return "unknown";
}

std::string_view describe(Outcome o) {
  switch (o) {
    case Outcome::Accepted:
      return "became an accepted state (a logged step)";
    case Outcome::Rejected:
      return "evaluated from an accepted state and not taken";
    case Outcome::Failed:
      return "the move could not be made; cost is NaN";
    case Outcome::Visited:
      return "led to a state reached before";
    case Outcome::Lookahead:
      return "evaluated inside a lookahead, from a state never accepted";
  }
  return "unknown";
}

std::string_view to_string(SearchStatus s) {
  switch (s) {
    case SearchStatus::None:
      return "none";
    case SearchStatus::Converged:
      return "converged";
    case SearchStatus::MaxSteps:
      return "max_steps";
    case SearchStatus::TimeLimit:
      return "time_limit";
    case SearchStatus::MaxStates:
      return "max_states";
    case SearchStatus::Exhausted:
      return "exhausted";
    case SearchStatus::DepthLimit:
      return "depth_limit";
    case SearchStatus::Interrupted:
      return "interrupted";
  }
  return "unknown";
}

std::string_view describe(SearchStatus s) {
  switch (s) {
    case SearchStatus::None:
      return "no search was run";
    case SearchStatus::Converged:
      return "no candidate improves the cost";
    case SearchStatus::MaxSteps:
      return "the budget of accepted moves ran out";
    case SearchStatus::TimeLimit:
      return "the time limit ran out";
    case SearchStatus::MaxStates:
      return "the budget of explored states ran out";
    case SearchStatus::Exhausted:
      return "every reachable state was explored";
    case SearchStatus::DepthLimit:
      return "the beam reached its depth limit";
    case SearchStatus::Interrupted:
      return "stopped from outside";
  }
  return "unknown";
}

std::string_view to_string(StepKind k) {
  switch (k) {
    case StepKind::Init:
      return "init";
    case StepKind::A:
      return "A";
    case StepKind::S:
      return "S";
  }
  return "unknown";
}

std::optional<Outcome> parse_outcome(std::string_view text) { return parse_in(kAllOutcomes, text); }
std::optional<SearchStatus> parse_search_status(std::string_view text) {
  return parse_in(kAllSearchStatuses, text);
}
std::optional<StepKind> parse_step_kind(std::string_view text) {
  return parse_in(kAllStepKinds, text);
}

}  // namespace tailor::search
