// Shared search machinery (see search_driver.h).
#include "search/search_driver.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "framework/core/error.h"
#include "framework/core/profile.h"
#include "framework/pd/pd_graph.h"

namespace tailor::search {

bool SearchOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (max_steps < 0) return fail("--max-steps must be >= 0");
  if (time_limit < 0) return fail("--time-limit must be >= 0 (0 = none)");
  for (double w : surface_weights)
    if (!(w > 0) || !std::isfinite(w)) return fail("surface weights must be positive numbers");
  if (!(cycle_matching >= 0) || !std::isfinite(cycle_matching))
    return fail("the cycle matching weight must be a number >= 0");
  return true;
}

std::vector<double> SearchState::surface_costs() const {
  std::vector<double> out;
  for (const auto& s : surfaces) out.push_back(s->total_cost);
  return out;
}

namespace {

// The part of a decomposition's total that is not its cycles' costs, summed
// in cycle order as the total was (exactly 0 for cycle-only criteria).
double patch_part(const pd::Decomposition& d) {
  double cycles = 0;
  for (double c : d.cycle_costs) cycles += c;
  return d.total_cost - cycles;
}

// The total of `d` with cycle `cycle` costing `cost` and the patch part
// changed by `patch_delta`, summed as pd::apply_move sums it.
double total_with(const pd::Decomposition& d, int cycle, double cost, double patch_delta) {
  double total = 0;
  for (std::size_t c = 0; c < d.cycle_costs.size(); ++c)
    total += static_cast<int>(c) == cycle ? cost : d.cycle_costs[c];
  const double patch = patch_part(d) + patch_delta;
  return patch == 0 ? total : total + patch;
}

double weighted_total(const std::vector<double>& costs, const std::vector<double>& weights) {
  double t = 0;
  for (std::size_t k = 0; k < costs.size(); ++k)
    t += (weights.empty() ? 1.0 : weights[k]) * costs[k];
  return t;
}

// Every surface's cycle costs, `moved` replaced by `moved_costs[k]` on surface
// k (moved < 0: none).
std::vector<std::vector<double>> cycle_costs_of(const SearchState& s, int moved = -1,
                                                const std::vector<double>& moved_costs = {}) {
  std::vector<std::vector<double>> out;
  for (int k = 0; k < s.n_surfaces(); ++k) {
    out.push_back(s.surface(k).cycle_costs);
    if (moved >= 0) out.back()[moved] = moved_costs[k];
  }
  return out;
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
  std::vector<std::size_t> key = cycle_keys(dec);
  std::sort(key.begin(), key.end());
  return key;
}

std::size_t cycle_key(const pd::Decomposition& dec, int c) {
  std::vector<pd::Index> original;
  for (pd::Index v : dec.cycles[c])
    if (v < dec.input_vertices) original.push_back(v);
  std::sort(original.begin(), original.end());
  std::size_t h = std::hash<long long>()(std::llround(dec.cycle_costs[c] * 1e6));
  for (pd::Index v : original) h = h * 1000003u ^ std::hash<pd::Index>()(v);
  return h;
}

std::vector<std::size_t> cycle_keys(const pd::Decomposition& dec) {
  std::vector<std::size_t> key;
  for (std::size_t c = 0; c < dec.cycles.size(); ++c)
    key.push_back(cycle_key(dec, static_cast<int>(c)));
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

std::vector<double> cycle_matching_scales(const SearchState& initial) {
  std::vector<double> scale(initial.n_surfaces(), 1.0);
  auto cycle_total = [&](int k) {
    double t = 0;
    for (double c : initial.surface(k).cycle_costs) t += c;
    return t;
  };
  for (int k = 1; k < initial.n_surfaces(); ++k)
    if (cycle_total(0) > 0 && cycle_total(k) > 0) scale[k] = cycle_total(k) / cycle_total(0);
  return scale;
}

double cycle_matching_term(const std::vector<std::vector<double>>& cycle_costs,
                           const std::vector<double>& scale) {
  // Differences up to kMatchingSlack of the pair's mean are free: edge paths
  // of two meshes of one shape differ that much (a coarse mesh's zigzag), and
  // charging them sent anchor / anchor_dense into another basin (symmetric
  // Dirichlet 5.0 -> 21.8). Pants of different shapes differ by factors.
  constexpr double kMatchingSlack = 0.25;
  double mismatch = 0;
  for (std::size_t k = 1; k < cycle_costs.size(); ++k)
    for (std::size_t c = 0; c < cycle_costs[0].size(); ++c) {
      const double a = cycle_costs[0][c], b = cycle_costs[k][c] / scale[k];
      mismatch += std::max(0.0, std::abs(b - a) - kMatchingSlack * 0.5 * (a + b));
    }
  return mismatch;
}

double cycle_matching_term(const SearchState& state, const std::vector<double>& scale) {
  return cycle_matching_term(cycle_costs_of(state), scale);
}

double SearchDriver::joint_total(const std::vector<double>& surface_costs,
                                 const std::vector<std::vector<double>>& cycle_costs) const {
  const double total = weighted_total(surface_costs, options_.surface_weights);
  // (Scales exist once start() ran; before, or for another surface count, no term.)
  if (options_.cycle_matching <= 0 || cycle_costs.size() < 2 ||
      matching_scale_.size() != cycle_costs.size())
    return total;
  return total + options_.cycle_matching * cycle_matching_term(cycle_costs, matching_scale_);
}

int SearchDriver::start(const SearchState& initial) {
  if (!options_.surface_weights.empty() &&
      static_cast<int>(options_.surface_weights.size()) != initial.n_surfaces())
    throw InvalidInput(fmt::format("{} surface weights given for {} surfaces",
                                   options_.surface_weights.size(), initial.n_surfaces()));
  SearchStep s;
  s.index = 0;
  SearchState copy = initial;
  matching_scale_ = cycle_matching_scales(initial);
  if (options_.cycle_matching > 0)
    copy.total_cost = joint_total(initial.surface_costs(), cycle_costs_of(initial));
  copy.serial = next_serial_++;
  s.state = std::make_shared<const SearchState>(std::move(copy));
  s.elapsed = elapsed();
  steps_.push_back(s);
  step_costs_ = {s.state->total_cost};
  retired_ = {0};
  best_step_ = 0;
  mark_visited(initial);
  step_of_key_[state_key(initial)] = 0;
  if (observer_) observer_->on_step(s);
  progress(fmt::format("step 0: initial decomposition, cost {:.6g}", s.state->total_cost));
  last_accept_ = std::chrono::steady_clock::now();
  return 0;
}

std::vector<Candidate> SearchDriver::expand(int step) { return evaluate(state(step), step); }

const std::shared_ptr<const SearchState>& SearchDriver::state(int step) const {
  if (!steps_.at(step).state)
    throw std::logic_error(fmt::format("search: step {} was retired and has no state", step));
  return steps_[step].state;
}

void SearchDriver::retire(int step) {
  retired_.at(step) = 1;
  if (step != best_step_) steps_[step].state.reset();
}

void SearchDriver::restore(int step, const std::shared_ptr<const SearchState>& state) {
  if (!steps_.at(step).state) steps_[step].state = state;
}

int SearchDriver::step_of(const SearchState& state) const {
  const auto it = step_of_key_.find(state_key(state));
  return it == step_of_key_.end() ? -1 : it->second;
}

int SearchDriver::step_of(const Candidate& c) const {
  const auto it = step_of_key_.find(c.key);
  return it == step_of_key_.end() ? -1 : it->second;
}

namespace {

// The PD-graph of a state (surface 0's: all surfaces' are the same).
pd::PdGraph graph_of(const SearchState& s) {
  const pd::Decomposition& d = s.surface(0);
  return pd::build_pd_graph(d.pants, static_cast<int>(d.cycles.size()), d.boundaries);
}

// The pants a move on `cycle` replaces: those on both sides of the cycle
// (one for an S-move); the result keeps their indices.
std::vector<int> replaced_pants(const pd::PdGraph& graph, int cycle) {
  const pd::PdGraphEdge& e = graph.edges[cycle];
  return {e.left.pants, e.right.pants};
}

}  // namespace

std::shared_ptr<const SearchState> SearchDriver::adopt(SearchState state,
                                                       std::uint64_t parent_serial,
                                                       std::vector<int> changed_pants) {
  state.serial = next_serial_++;
  lineage_[state.serial] = {parent_serial, std::move(changed_pants)};
  return std::make_shared<const SearchState>(std::move(state));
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
  const pd::PdGraph graph = graph_of(*from);

  // Incremental search: the moves whose pants the last move left unchanged
  // keep their record from the parent state.
  std::vector<const MoveRecord*> kept(moves.size(), nullptr);
  if (options_.incremental && criterion_.moves_are_local()) {
    const auto lin = lineage_.find(from->serial);
    const auto parent = lin == lineage_.end() ? records_.end() : records_.find(lin->second.parent);
    if (parent != records_.end()) {
      const std::vector<int>& changed = lin->second.changed_pants;
      auto is_changed = [&](int p) {
        return std::find(changed.begin(), changed.end(), p) != changed.end();
      };
      for (std::size_t i = 0; i < moves.size(); ++i) {
        const pd::PdGraphEdge& e = graph.edges[moves[i].cycle];
        if (is_changed(e.left.pants) || is_changed(e.right.pants)) continue;
        for (const MoveRecord& r : parent->second)
          if (r.move.type == moves[i].type && r.move.cycle == moves[i].cycle &&
              r.move.alternative == moves[i].alternative) {
            kept[i] = &r;
            break;
          }
      }
    }
  }
  std::vector<std::size_t> todo;  // (move, surface) tasks to evaluate
  for (std::size_t i = 0; i < moves.size(); ++i)
    if (!kept[i])
      for (int k = 0; k < n_surfaces; ++k) todo.push_back(i * n_surfaces + k);
  // A result's few numbers, taken before its decomposition may be dropped.
  struct Summary {
    double total = 0, new_cycle_cost = 0, patch = 0;
    std::size_t moved_key = 0;
  };
  // Keep the candidates' states only while they fit a memory budget: every
  // state is a copy of the mesh arrays (about 100 bytes per vertex), and at
  // 1M vertices the 138 moves of genus 24 took 12 GB. Dropped states are
  // made again, bitwise the same, when a strategy takes the move.
  std::size_t state_bytes = 0;
  for (int k = 0; k < n_surfaces; ++k) {
    const pd::Decomposition& d = from->surface(k);
    state_bytes += d.positions.size() * sizeof(Eigen::Vector3d) + d.fields.bytes() +
                   d.triangles.size() *
                       (sizeof(std::array<pd::Index, 3>) + 3 * sizeof(pd::Index) + sizeof(int));
  }
  const bool keep =
      keep_candidate_states_ && state_bytes * todo.size() / n_surfaces <= kCandidateStateBudget;
  std::vector<pd::MoveResult> results(moves.size() * n_surfaces);
  std::vector<Summary> summaries(results.size());
  // Guided joint search: surface 0's moves first, then the others along
  // their routes (a move surface 0 cannot make fails as a whole).
  const bool guided_search = guided(n_surfaces);
  auto evaluate_tasks = [&](const std::vector<std::size_t>& tasks) {
    tbb::parallel_for(std::size_t(0), tasks.size(), [&](std::size_t t) {
      const std::size_t i = tasks[t] / n_surfaces, k = tasks[t] % n_surfaces;
      pd::MoveResult& r = results[tasks[t]];
      r = apply_on_surface(*from, static_cast<int>(k), moves[i],
                           guided_search && k > 0 ? &results[i * n_surfaces] : nullptr);
      if (!r.ok) return;
      summaries[tasks[t]] = {r.result.total_cost, r.result.cycle_costs[moves[i].cycle],
                             patch_part(r.result), cycle_key(r.result, moves[i].cycle)};
      if (!keep) r.result = pd::Decomposition{};
    });
  };
  if (guided_search) {
    std::vector<std::size_t> first, rest;
    for (std::size_t t : todo) (t % n_surfaces == 0 ? first : rest).push_back(t);
    evaluate_tasks(first);
    evaluate_tasks(rest);
  } else {
    evaluate_tasks(todo);
  }

  std::vector<std::vector<std::size_t>> from_keys;  // per surface, per cycle
  for (int k = 0; k < n_surfaces; ++k) from_keys.push_back(cycle_keys(from->surface(k)));
  // A result's class key: `from`'s cycle keys with the moved cycle's replaced.
  auto key_of = [&](int cycle, const std::vector<std::size_t>& moved) {
    std::vector<std::size_t> key;
    for (int k = 0; k < n_surfaces; ++k) {
      std::vector<std::size_t> ck = from_keys[k];
      ck[cycle] = moved[k];
      std::sort(ck.begin(), ck.end());
      key.insert(key.end(), ck.begin(), ck.end());
      key.push_back(~std::size_t(0));  // as state_key(SearchState)
    }
    return key;
  };

  std::vector<Candidate> out(moves.size());
  std::vector<MoveRecord> records(moves.size());
  for (std::size_t i = 0; i < moves.size(); ++i) {
    Candidate& c = out[i];
    MoveRecord& rec = records[i];
    c.from_step = step;
    c.move = moves[i];
    c.origin = from;
    if (kept[i]) {
      rec = *kept[i];
      c.reused = true;
      c.ok = rec.ok;
      c.failure = rec.failure;
      if (c.ok)
        for (int k = 0; k < n_surfaces; ++k)
          c.surface_costs.push_back(total_with(from->surface(k), moves[i].cycle,
                                               rec.new_cycle_cost[k], rec.patch_delta[k]));
    } else {
      rec.move = moves[i];
      rec.ok = true;
      auto state = SearchState{};
      for (int k = 0; k < n_surfaces; ++k) {
        pd::MoveResult& r = results[i * n_surfaces + k];
        c.seconds += r.seconds;
        if (!r.ok) {
          rec.ok = false;
          if (rec.failure.empty())
            rec.failure = n_surfaces > 1 ? fmt::format("surface {}: {}", k, r.failure) : r.failure;
          continue;
        }
        const Summary& sum = summaries[i * n_surfaces + k];
        c.surface_costs.push_back(sum.total);
        rec.new_cycle_cost.push_back(sum.new_cycle_cost);
        rec.patch_delta.push_back(sum.patch - patch_part(from->surface(k)));
        rec.moved_cycle_key.push_back(sum.moved_key);
        if (keep)
          state.surfaces.push_back(std::make_shared<const pd::Decomposition>(std::move(r.result)));
      }
      c.ok = rec.ok;
      c.failure = rec.failure;
      if (c.ok && keep) {
        state.total_cost =
            joint_total(c.surface_costs, cycle_costs_of(*from, moves[i].cycle, rec.new_cycle_cost));
        c.state = adopt(std::move(state), from->serial, replaced_pants(graph, moves[i].cycle));
      }
    }
    if (c.ok) {
      c.cost =
          joint_total(c.surface_costs, cycle_costs_of(*from, moves[i].cycle, rec.new_cycle_cost));
      c.key = key_of(moves[i].cycle, rec.moved_cycle_key);
      c.outcome = visited(c) ? Outcome::Visited : Outcome::Rejected;
    } else {
      c.surface_costs.clear();
      c.cost = std::nan("");
      c.outcome = Outcome::Failed;
    }
  }
  records_[from->serial] = std::move(records);
  const int n_reused = static_cast<int>(
      std::count_if(out.begin(), out.end(), [](const Candidate& c) { return c.reused; }));
  evaluated_ += static_cast<int>(out.size());
  reused_ += n_reused;
  core::profile_count("moves_reused", n_reused);
  return out;
}

pd::MoveResult SearchDriver::apply_on_surface(const SearchState& from, int k,
                                              const pd::MoveSpec& move,
                                              const pd::MoveResult* first) const {
  pd::ArcGuide guide, cycle_guide;
  if (first) {
    if (!first->ok) return {};
    guide = options_.move_guide(k, first->route);
    cycle_guide = options_.move_guide(k, first->cycle_route);
  }
  return pd::apply_move(from.surface(k), move, criterion_, options_.kernel,
                        guide.empty() ? nullptr : &guide,
                        cycle_guide.empty() ? nullptr : &cycle_guide);
}

bool SearchDriver::materialize(Candidate& c) {
  if (c.state || !c.ok) return c.ok;
  const SearchState& from = *c.origin;
  const int n = from.n_surfaces();
  std::vector<pd::MoveResult> results(n);
  // As evaluate() made them: surface 0 first, the others along its route
  // (a failure of surface 0 is reported below as its own).
  const bool guided_search = guided(n);
  if (guided_search) results[0] = apply_on_surface(from, 0, c.move, nullptr);
  tbb::parallel_for(guided_search ? 1 : 0, n, [&](int k) {
    results[k] = apply_on_surface(from, k, c.move, guided_search ? &results[0] : nullptr);
  });
  SearchState state;
  std::vector<double> costs;
  for (int k = 0; k < n; ++k) {
    c.seconds += results[k].seconds;
    if (!results[k].ok) {
      // The reused result said it works: a region assumption broke. Keep going.
      c.ok = false;
      c.failure = fmt::format("{}reused move failed when applied: {}",
                              n > 1 ? fmt::format("surface {}: ", k) : "", results[k].failure);
      c.outcome = Outcome::Failed;
      c.cost = std::nan("");
      return false;
    }
    costs.push_back(results[k].result.total_cost);
    state.surfaces.push_back(
        std::make_shared<const pd::Decomposition>(std::move(results[k].result)));
  }
  state.total_cost = joint_total(costs, cycle_costs_of(state));
  c.surface_costs = costs;
  c.cost = state.total_cost;  // the same as predicted up to rounding
  c.state = adopt(std::move(state), from.serial, replaced_pants(graph_of(from), c.move.cycle));
  core::profile_count("moves_materialized");
  return true;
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
  step_costs_.push_back(c.state->total_cost);
  retired_.push_back(0);
  if (c.state->total_cost < step_costs_[best_step_]) {
    const int old = best_step_;
    best_step_ = s.index;
    if (retired_[old]) steps_[old].state.reset();
  }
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
  r.best = *state(best_step_);  // shares the surfaces' decompositions
  r.best_step = best_step_;
  r.accepted_steps = n_steps() - 1;
  r.evaluated = evaluated_;
  r.reused = reused_;
  r.seconds = elapsed();
}

void SearchDriver::report(const std::vector<Candidate>& rows) {
  if (observer_ && !rows.empty()) observer_->on_candidates(rows);
}

}  // namespace tailor::search
