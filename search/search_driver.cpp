// Shared search machinery (see search_driver.h).
#include "search/search_driver.h"

#include <cmath>
#include <functional>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "framework/core/error.h"

namespace tailor::search {

bool SearchOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (max_steps < 0) return fail("--max-steps must be >= 0");
  if (time_limit < 0) return fail("--time-limit must be >= 0 (0 = none)");
  if (lookahead_depth < 1) return fail("--lookahead-depth must be >= 1");
  if (beam_width < 1) return fail("--beam-width must be >= 1");
  if (beam_depth < 1) return fail("--beam-depth must be >= 1");
  if (max_states < 1) return fail("--max-states must be >= 1");
  return true;
}

std::vector<std::size_t> state_key(const pd::Decomposition& dec) {
  std::vector<std::size_t> key;
  for (std::size_t c = 0; c < dec.cycles.size(); ++c) {
    std::vector<pd::Index> original;
    for (pd::Index v : dec.cycles[c])
      if (v < dec.input_vertices) original.push_back(v);
    std::sort(original.begin(), original.end());
    std::size_t h = std::hash<long long>()(std::llround(dec.cycle_costs[c] * 1e6));
    for (pd::Index v : original) h = h * 1000003u ^ std::hash<pd::Index>()(v);
    key.push_back(h);
  }
  std::sort(key.begin(), key.end());
  return key;
}

SearchDriver::SearchDriver(const criteria::Criterion& criterion, const SearchOptions& options,
                           SearchObserver* observer)
    : criterion_(criterion), options_(options), observer_(observer) {
  std::string why;
  if (!options_.is_valid(&why)) throw InvalidInput(why);
  start_ = last_accept_ = std::chrono::steady_clock::now();
}

double SearchDriver::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool SearchDriver::out_of_time() const {
  return options_.time_limit > 0 && elapsed() >= options_.time_limit;
}

int SearchDriver::start(const pd::Decomposition& initial) {
  SearchStep s;
  s.index = 0;
  s.state = std::make_shared<const pd::Decomposition>(initial);
  s.elapsed = elapsed();
  steps_.push_back(s);
  mark_visited(initial);
  step_of_key_[state_key(initial)] = 0;
  if (observer_) observer_->on_step(s);
  progress(fmt::format("step 0: initial decomposition, cost {:.6g}", initial.total_cost));
  last_accept_ = std::chrono::steady_clock::now();
  return 0;
}

std::vector<Candidate> SearchDriver::expand(int step) { return evaluate(steps_[step].state, step); }

int SearchDriver::step_of(const pd::Decomposition& dec) const {
  const auto it = step_of_key_.find(state_key(dec));
  return it == step_of_key_.end() ? -1 : it->second;
}

std::vector<Candidate> SearchDriver::evaluate(const std::shared_ptr<const pd::Decomposition>& from,
                                              int step) {
  const std::vector<pd::MoveSpec> moves = pd::available_moves(*from);
  std::vector<Candidate> out(moves.size());
  tbb::parallel_for(std::size_t(0), moves.size(), [&](std::size_t i) {
    Candidate& c = out[i];
    c.from_step = step;
    c.move = moves[i];
    pd::MoveResult r = pd::apply_move(*from, moves[i], criterion_, options_.kernel);
    c.ok = r.ok;
    c.failure = r.failure;
    c.seconds = r.seconds;
    if (r.ok) {
      c.cost = r.result.total_cost;
      c.state = std::make_shared<const pd::Decomposition>(std::move(r.result));
    } else {
      c.cost = std::nan("");
    }
  });
  for (Candidate& c : out)
    c.outcome = !c.ok ? "failed" : visited(*c.state) ? "visited" : "rejected";
  evaluated_ += static_cast<int>(out.size());
  return out;
}

int SearchDriver::accept(const Candidate& c) {
  SearchStep s;
  s.index = static_cast<int>(steps_.size());
  s.parent = c.from_step;
  s.is_initial = false;
  s.move = c.move;
  s.state = c.state;
  const auto now = std::chrono::steady_clock::now();
  s.seconds = std::chrono::duration<double>(now - last_accept_).count();
  last_accept_ = now;
  s.elapsed = elapsed();
  steps_.push_back(s);
  mark_visited(*c.state);
  step_of_key_[state_key(*c.state)] = s.index;
  if (observer_) observer_->on_step(s);
  progress(fmt::format(
      "step {}: {}-move on cycle {}{} from step {}, cost {:.6g} ({} moves evaluated, {:.2f} s)",
      s.index, c.move.code(), c.move.cycle,
      c.move.type == pd::MoveType::A ? fmt::format(" (alternative {})", c.move.alternative) : "",
      c.from_step, c.cost, evaluated_, s.elapsed));
  return s.index;
}

void SearchDriver::finish(SearchResult& r) const {
  int best = 0;
  for (int s = 0; s < n_steps(); ++s)
    if (steps_[s].state->total_cost < steps_[best].state->total_cost) best = s;
  r.best = *steps_[best].state;
  r.best_step = best;
  r.accepted_steps = n_steps() - 1;
  r.evaluated = evaluated_;
  r.seconds = elapsed();
}

void SearchDriver::report(const std::vector<Candidate>& rows) {
  if (observer_ && !rows.empty()) observer_->on_candidates(rows);
}

}  // namespace tailor::search
