// Writes a search's trajectory to the HDF5 log: every accepted state as a
// step and every evaluated candidate as a row. States on different branches
// (beam, exhaustive) refine the mesh independently, so refined vertices are
// given run-wide ids: a refined vertex is identified by its position (edge
// midpoints are bitwise reproducible), which makes every step's cycles index
// into one vertex table, /mesh/vertices.
#pragma once

#include <unordered_map>

#include "search/search.h"
#include "search/trajectory_log.h"

namespace tailor::search {

using mesh::Index;

class LoggingObserver final : public SearchObserver {
 public:
  LoggingObserver(TrajectoryLog& log, const pd::Decomposition& initial);
  void on_step(const SearchStep& step) override;
  void on_candidates(const std::vector<Candidate>& rows) override;
  /// Writes /mesh with the run-wide vertices and the faces of `state`.
  void write_final_mesh(const pd::Decomposition& state);
  /// Run-wide ids of a state's vertices.
  std::vector<int> global_ids(const pd::Decomposition& state);

 private:
  TrajectoryLog& log_;
  Index n_input_;
  std::vector<Eigen::Vector3d> vertices_;
  std::unordered_map<std::string, int> id_of_position_;
};

/// The log's view of a decomposition: cycles/pants/faces in run-wide ids.
StepRecord step_record(const pd::Decomposition& dec, const std::vector<int>& ids);

}  // namespace tailor::search
