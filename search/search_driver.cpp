// Shared search machinery (see search_driver.h).
#include "search/search_driver.h"

#include <algorithm>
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
  for (double w : surface_weights)
    if (!(w > 0) || !std::isfinite(w)) return fail("surface weights must be positive numbers");
  return true;
}

std::vector<double> SearchState::surface_costs() const {
  std::vector<double> out;
  for (const auto& s : surfaces) out.push_back(s->total_cost);
  return out;
}

namespace {

double weighted_total(const std::vector<double>& costs, const std::vector<double>& weights) {
  double t = 0;
  for (std::size_t k = 0; k < costs.size(); ++k)
    t += (weights.empty() ? 1.0 : weights[k]) * costs[k];
  return t;
}

}  // namespace

SearchState make_state(std::vector<pd::Decomposition> surfaces,
                       const std::vector<double>& weights) {
  if (surfaces.empty()) throw InvalidInput("a search state needs at least one surface");
  if (!weights.empty() && weights.size() != surfaces.size())
    throw InvalidInput(
        fmt::format("{} surface weights given for {} surfaces", weights.size(), surfaces.size()));
  for (double w : weights)
    if (!(w > 0) || !std::isfinite(w)) throw InvalidInput("surface weights must be positive");
  const pd::Decomposition& first = surfaces.front();
  for (std::size_t k = 1; k < surfaces.size(); ++k) {
    const pd::Decomposition& d = surfaces[k];
    if (d.cycles.size() != first.cycles.size() || d.pants.size() != first.pants.size())
      throw InvalidInput(fmt::format(
          "surface {} has {} cycles and {} pants, surface 0 has {} and {}: not consistent", k,
          d.cycles.size(), d.pants.size(), first.cycles.size(), first.pants.size()));
    for (std::size_t p = 0; p < d.pants.size(); ++p)
      if (d.pants[p].slots != first.pants[p].slots)
        throw InvalidInput(fmt::format(
            "surface {}: pants {} has other boundary slots than on surface 0: not consistent", k,
            p));
  }
  SearchState s;
  std::vector<double> costs;
  for (pd::Decomposition& d : surfaces) {
    costs.push_back(d.total_cost);
    s.surfaces.push_back(std::make_shared<const pd::Decomposition>(std::move(d)));
  }
  s.total_cost = weighted_total(costs, weights);
  return s;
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

std::vector<std::size_t> state_key(const SearchState& state) {
  std::vector<std::size_t> key;
  for (const auto& s : state.surfaces) {
    const std::vector<std::size_t> k = state_key(*s);
    key.insert(key.end(), k.begin(), k.end());
    key.push_back(~std::size_t(0));  // separates the surfaces
  }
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

int SearchDriver::start(const SearchState& initial) {
  if (!options_.surface_weights.empty() &&
      static_cast<int>(options_.surface_weights.size()) != initial.n_surfaces())
    throw InvalidInput(fmt::format("{} surface weights given for {} surfaces",
                                   options_.surface_weights.size(), initial.n_surfaces()));
  SearchStep s;
  s.index = 0;
  s.state = std::make_shared<const SearchState>(initial);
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

int SearchDriver::step_of(const SearchState& state) const {
  const auto it = step_of_key_.find(state_key(state));
  return it == step_of_key_.end() ? -1 : it->second;
}

std::vector<Candidate> SearchDriver::evaluate(const std::shared_ptr<const SearchState>& from,
                                              int step) {
  // The PD-graphs of all surfaces are isomorphic, so surface 0's moves are everyone's.
  std::vector<pd::MoveSpec> moves = pd::available_moves(from->surface(0));
  if (!options_.frozen_cycles.empty())
    std::erase_if(moves, [&](const pd::MoveSpec& m) {
      return std::find(options_.frozen_cycles.begin(), options_.frozen_cycles.end(), m.cycle) !=
             options_.frozen_cycles.end();
    });
  const int n_surfaces = from->n_surfaces();
  std::vector<pd::MoveResult> results(moves.size() * n_surfaces);
  tbb::parallel_for(std::size_t(0), results.size(), [&](std::size_t t) {
    const std::size_t i = t / n_surfaces, k = t % n_surfaces;
    results[t] =
        pd::apply_move(from->surface(static_cast<int>(k)), moves[i], criterion_, options_.kernel);
  });
  std::vector<Candidate> out(moves.size());
  for (std::size_t i = 0; i < moves.size(); ++i) {
    Candidate& c = out[i];
    c.from_step = step;
    c.move = moves[i];
    c.ok = true;
    auto state = std::make_shared<SearchState>();
    std::vector<double> costs;
    for (int k = 0; k < n_surfaces; ++k) {
      pd::MoveResult& r = results[i * n_surfaces + k];
      c.seconds += r.seconds;
      if (!r.ok) {
        c.ok = false;
        if (c.failure.empty())
          c.failure = n_surfaces > 1 ? fmt::format("surface {}: {}", k, r.failure) : r.failure;
        continue;
      }
      costs.push_back(r.result.total_cost);
      state->surfaces.push_back(std::make_shared<const pd::Decomposition>(std::move(r.result)));
    }
    if (c.ok) {
      state->total_cost = weighted_total(costs, options_.surface_weights);
      c.cost = state->total_cost;
      c.state = std::move(state);
      c.outcome = visited(*c.state) ? Outcome::Visited : Outcome::Rejected;
    } else {
      c.cost = std::nan("");
      c.outcome = Outcome::Failed;
    }
  }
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
  r.best = *steps_[best].state;  // shares the surfaces' decompositions
  r.best_step = best;
  r.accepted_steps = n_steps() - 1;
  r.evaluated = evaluated_;
  r.seconds = elapsed();
}

void SearchDriver::report(const std::vector<Candidate>& rows) {
  if (observer_ && !rows.empty()) observer_->on_candidates(rows);
}

}  // namespace tailor::search
