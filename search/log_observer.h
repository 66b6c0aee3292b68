// Writes a search's trajectory to the HDF5 log: every accepted state as a
// step and every evaluated candidate as a row, for one surface or for every
// surface of a joint search. States on different branches (beam, exhaustive)
// refine a mesh independently, so refined vertices are given run-wide ids
// per surface: a refined vertex is identified by its position (edge
// midpoints are bitwise reproducible), which makes every step's cycles index
// into one vertex table per surface (/mesh/vertices, or
// /surfaces/NNN/mesh/vertices).
#pragma once

#include <unordered_map>

#include "search/search.h"
#include "search/trajectory_log.h"

namespace tailor::search {

using mesh::Index;

class LoggingObserver final : public SearchObserver {
 public:
  /// `log` must have as many surfaces as `initial`.
  LoggingObserver(TrajectoryLog& log, const SearchState& initial);
  /// Single-surface convenience.
  LoggingObserver(TrajectoryLog& log, const pd::Decomposition& initial);
  void on_step(const SearchStep& step) override;
  void on_candidates(const std::vector<Candidate>& rows) override;
  /// Writes each surface's /mesh with its run-wide vertices and the faces of `state`.
  void write_final_mesh(const SearchState& state);
  void write_final_mesh(const pd::Decomposition& state);
  /// Run-wide ids of a state's vertices on surface `surface`.
  std::vector<int> global_ids(const pd::Decomposition& state, int surface = 0);

 private:
  struct SurfaceIds {
    Index n_input = 0;
    std::vector<Eigen::Vector3d> vertices;
    std::unordered_map<std::string, int> id_of_position;
  };
  TrajectoryLog& log_;
  std::vector<SurfaceIds> surfaces_;
};

/// The log's view of a decomposition: cycles/pants/faces in run-wide ids.
StepRecord step_record(const pd::Decomposition& dec, const std::vector<int>& ids);

}  // namespace tailor::search
