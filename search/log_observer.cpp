// Trajectory logging of a search (see log_observer.h).
#include "search/log_observer.h"

#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "framework/core/profile.h"

namespace tailor::search {

LoggingObserver::LoggingObserver(TrajectoryLog& log, const SearchState& initial) : log_(log) {
  if (log.n_surfaces() != initial.n_surfaces())
    throw std::invalid_argument(fmt::format("a log of {} surfaces for a state of {}",
                                            log.n_surfaces(), initial.n_surfaces()));
  for (const auto& dec : initial.surfaces) {
    SurfaceIds s;
    s.n_input = dec->input_vertices;
    s.vertices.assign(dec->positions.begin(), dec->positions.begin() + dec->input_vertices);
    surfaces_.push_back(std::move(s));
    std::vector<std::vector<int>> loops;
    for (const auto& l : dec->boundary_loops) loops.emplace_back(l.begin(), l.end());
    log.write_boundary_loops(static_cast<int>(surfaces_.size()) - 1, loops);
  }
}

LoggingObserver::LoggingObserver(TrajectoryLog& log, const pd::Decomposition& initial)
    : LoggingObserver(log, make_state({initial})) {}

std::vector<int> LoggingObserver::global_ids(const pd::Decomposition& state, int surface) {
  SurfaceIds& s = surfaces_.at(surface);
  std::vector<int> ids(state.positions.size());
  for (Index v = 0; v < static_cast<Index>(state.positions.size()); ++v) {
    if (v < s.n_input) {
      ids[v] = v;
      continue;
    }
    std::string key(sizeof(double) * 3, '\0');
    std::memcpy(key.data(), state.positions[v].data(), sizeof(double) * 3);
    auto [it, inserted] = s.id_of_position.try_emplace(key, static_cast<int>(s.vertices.size()));
    if (inserted) s.vertices.push_back(state.positions[v]);
    ids[v] = it->second;
  }
  return ids;
}

StepRecord step_record(const pd::Decomposition& dec, const std::vector<int>& ids) {
  StepRecord r;
  for (const auto& c : dec.cycles) {
    std::vector<int> mapped;
    for (Index v : c) mapped.push_back(ids[v]);
    r.cycles.push_back(std::move(mapped));
  }
  r.cycle_costs = dec.cycle_costs;
  r.total_cost = dec.total_cost;
  for (const auto& p : dec.pants) {
    std::array<SlotRecord, 3> slots;
    for (int k = 0; k < 3; ++k) slots[k] = {p.slots[k].cycle, p.slots[k].side, p.slots[k].boundary};
    r.pants.push_back(slots);
  }
  for (const auto& t : dec.triangles) r.faces.push_back({ids[t[0]], ids[t[1]], ids[t[2]]});
  return r;
}

void LoggingObserver::on_step(const SearchStep& step) {
  const core::ScopedTimer timer("log_writing");
  const SearchState& state = *step.state;
  std::vector<StepRecord> per_surface;
  for (int k = 0; k < state.n_surfaces(); ++k)
    per_surface.push_back(step_record(state.surface(k), global_ids(state.surface(k), k)));
  StepRecord move = state.n_surfaces() == 1 ? per_surface[0] : StepRecord{};
  move.index = step.index;
  move.parent = step.parent;
  move.move = step.is_initial                     ? StepKind::Init
              : step.move.type == pd::MoveType::A ? StepKind::A
                                                  : StepKind::S;
  move.moved_cycle = step.is_initial ? -1 : step.move.cycle;
  move.alternative =
      step.is_initial || step.move.type == pd::MoveType::S ? -1 : step.move.alternative;
  move.seconds = step.seconds;
  move.elapsed = step.elapsed;
  move.total_cost = state.total_cost;
  // Keeps every /mesh covering every step so far.
  for (int k = 0; k < state.n_surfaces(); ++k)
    log_.write_mesh(k, surfaces_[k].vertices, per_surface[k].faces);
  if (state.n_surfaces() == 1)
    log_.append_step(move);
  else
    log_.append_step(move, per_surface);
}

void LoggingObserver::on_candidates(const std::vector<Candidate>& rows) {
  const core::ScopedTimer timer("log_writing");
  std::vector<CandidateRecord> out;
  for (const Candidate& c : rows) {
    CandidateRecord r{.step = c.from_step,
                      .cycle = c.move.cycle,
                      .move = c.move.type == pd::MoveType::A ? StepKind::A : StepKind::S,
                      .alternative = c.move.alternative,
                      .cost = c.ok ? c.cost : std::nan(""),
                      .seconds = c.seconds,
                      .outcome = c.outcome};
    if (surfaces_.size() > 1) {
      if (c.ok)
        r.surface_costs = c.surface_costs;
      else
        r.surface_costs.assign(surfaces_.size(), std::nan(""));
    }
    out.push_back(std::move(r));
  }
  log_.append_candidates(out);
}

void LoggingObserver::write_final_mesh(const SearchState& state) {
  const core::ScopedTimer timer("log_writing");
  for (int k = 0; k < state.n_surfaces(); ++k) {
    const pd::Decomposition& dec = state.surface(k);
    const std::vector<int> ids = global_ids(dec, k);
    std::vector<std::array<int, 3>> faces;
    for (const auto& t : dec.triangles) faces.push_back({ids[t[0]], ids[t[1]], ids[t[2]]});
    log_.write_mesh(k, surfaces_[k].vertices, faces);
  }
}

void LoggingObserver::write_final_mesh(const pd::Decomposition& state) {
  write_final_mesh(make_state({state}));
}

}  // namespace tailor::search
