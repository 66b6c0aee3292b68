// Trajectory logging of a search (see log_observer.h).
#include "search/log_observer.h"

#include <cstring>

namespace tailor::search {

LoggingObserver::LoggingObserver(TrajectoryLog& log, const pd::Decomposition& initial)
    : log_(log), n_input_(initial.input_vertices) {
  vertices_.assign(initial.positions.begin(), initial.positions.begin() + initial.input_vertices);
}

std::vector<int> LoggingObserver::global_ids(const pd::Decomposition& state) {
  std::vector<int> ids(state.positions.size());
  for (Index v = 0; v < static_cast<Index>(state.positions.size()); ++v) {
    if (v < n_input_) {
      ids[v] = v;
      continue;
    }
    std::string key(sizeof(double) * 3, '\0');
    std::memcpy(key.data(), state.positions[v].data(), sizeof(double) * 3);
    auto [it, inserted] = id_of_position_.try_emplace(key, static_cast<int>(vertices_.size()));
    if (inserted) vertices_.push_back(state.positions[v]);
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
  const std::vector<int> ids = global_ids(*step.state);
  StepRecord r = step_record(*step.state, ids);
  r.index = step.index;
  r.parent = step.parent;
  r.move = step.is_initial ? "init" : std::string(1, step.move.code());
  r.moved_cycle = step.is_initial ? -1 : step.move.cycle;
  r.alternative = step.is_initial || step.move.type == pd::MoveType::S ? -1 : step.move.alternative;
  r.seconds = step.seconds;
  r.elapsed = step.elapsed;
  log_.write_mesh(vertices_, r.faces);  // keeps /mesh covering every step so far
  log_.append_step(r);
}

void LoggingObserver::on_candidates(const std::vector<Candidate>& rows) {
  std::vector<CandidateRecord> out;
  for (const Candidate& c : rows)
    out.push_back({c.from_step, c.move.cycle, c.move.code(), c.move.alternative,
                   c.ok ? c.cost : std::nan(""), c.seconds, c.outcome});
  log_.append_candidates(out);
}

void LoggingObserver::write_final_mesh(const pd::Decomposition& state) {
  const std::vector<int> ids = global_ids(state);
  std::vector<std::array<int, 3>> faces;
  for (const auto& t : state.triangles) faces.push_back({ids[t[0]], ids[t[1]], ids[t[2]]});
  log_.write_mesh(vertices_, faces);
}

}  // namespace tailor::search
