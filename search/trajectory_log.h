// The trajectory log of a decomposition search: an HDF5 file holding the final
// mesh, every accepted state (cycles, costs, pants) and every evaluated
// candidate, flushed after each step so that a killed run keeps its history.
// The file is created under a fresh name and renamed over the log's path once
// its header is written (a link at the path is replaced, never written through).
// A joint search of several surfaces (consistent decomposition) writes one
// file with a group per surface and shared steps and candidates.
// The schema is documented in docs/trajectory-log.md. This header is free of
// HDF5 (the writer is a pimpl); the reader backs `tailor validate FILE.h5`.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "search/sha256.h"
#include "search/vocabulary.h"

namespace tailor::search {

/// What the log records about the run (per surface) and its configuration.
struct RunInfo {
  std::string input_path;
  std::string input_sha256;  // hex, see sha256_of_file()
  long long input_vertices = 0, input_faces = 0;
  int genus = 0, boundaries = 0;
  std::string config_json;     // the full configuration
  std::string tailor_version;  // empty: the version this library was built as
};

/// One boundary slot of a pants: a side of a cycle (cycle >= 0, side +1 when
/// the pants lies left of the cycle's direction, -1 right; boundary -1) or an
/// original boundary loop (cycle -1, side 0, boundary >= 0).
struct SlotRecord {
  int cycle = -1;
  int side = 0;
  int boundary = -1;
  bool operator==(const SlotRecord&) const = default;
};

/// One accepted state of the search.
struct StepRecord {
  int index = 0;  // must be the number of steps appended before (0 = the initial PD)
  std::vector<std::vector<int>> cycles;  // vertex ids into the final /mesh/vertices
  std::vector<double> cycle_costs;       // one per cycle
  double total_cost = 0;
  StepKind move = StepKind::Init;
  int moved_cycle = -1;  // -1 for init
  int alternative = -1;  // -1 if none
  int parent = -1;       // step this one was produced from, -1 for init
  double seconds = 0;    // time spent producing this step
  double elapsed = 0;    // seconds since the run started
  std::vector<std::array<SlotRecord, 3>> pants;
  /// Optional: the faces of this step's mesh (ids into /mesh/vertices). When
  /// given they are stored as /steps/NNNNNN/faces, a hard link to the
  /// previous step's dataset when unchanged (so they cost space only when
  /// refinement changed the mesh); when empty, /mesh/faces is the only mesh.
  std::vector<std::array<int, 3>> faces;
};

/// One evaluated candidate move.
struct CandidateRecord {
  int step = 0;                 // the step the candidate was evaluated from
  int cycle = 0;                // the cycle moved
  StepKind move = StepKind::A;  // A or S
  int alternative = 0;          // which alternative of the move
  double cost = 0;              // total cost of the resulting decomposition, NaN if it failed
  double seconds = 0;           // evaluation time
  Outcome outcome = Outcome::Rejected;
  /// Joint logs: each surface's total cost (NaN where the move failed); empty otherwise.
  std::vector<double> surface_costs;
};

/// Writes a trajectory log. Not safe to call from several threads at once
/// without outside locking (calls on one object are serialized internally,
/// but the order of steps is the caller's). Errors throw std::runtime_error
/// naming the file and the problem.
class TrajectoryLog {
 public:
  /// Creates (or truncates) the log at `path` and writes the run's root
  /// attributes, with status "running".
  TrajectoryLog(const std::string& path, const RunInfo& info);
  /// A joint log of several surfaces (one RunInfo each; the first one's
  /// config_json is the run's). With one surface it is a single-surface log.
  TrajectoryLog(const std::string& path, const std::vector<RunInfo>& surfaces);
  /// Closes the file. Without a finish() before, sets status "aborted".
  ~TrajectoryLog();
  TrajectoryLog(const TrajectoryLog&) = delete;
  TrajectoryLog& operator=(const TrajectoryLog&) = delete;

  /// Replaces /mesh with these positions and faces (call after every step
  /// whose mesh grew, and at the end), then flushes.
  void write_mesh(const std::vector<Eigen::Vector3d>& positions,
                  const std::vector<std::array<int, 3>>& faces);
  /// The same for one surface of a joint log.
  void write_mesh(int surface, const std::vector<Eigen::Vector3d>& positions,
                  const std::vector<std::array<int, 3>>& faces);
  /// Records the order in which boundary slots index the surface's original
  /// boundary loops (/mesh/boundary_vertices + boundary_offsets; vertex ids
  /// of the input), then flushes. Once per surface.
  void write_boundary_loops(int surface, const std::vector<std::vector<int>>& loops);
  /// Adds /steps/NNNNNN for `step` (its index must be steps_written()), then
  /// flushes. Single-surface logs only.
  void append_step(const StepRecord& step);
  /// Joint logs: `move` gives the shared part (index, move, parent, times,
  /// the joint total cost), `surfaces` each surface's cycles, pants, faces and
  /// total cost. With one surface and `surfaces` empty, the same as above.
  void append_step(const StepRecord& move, const std::vector<StepRecord>& surfaces);
  /// Appends rows to /candidates (and, in a joint log, their surface costs to
  /// /candidate_surface_costs), then flushes.
  void append_candidates(const std::vector<CandidateRecord>& rows);
  /// Root attributes profile_<name> (per-phase seconds and counts of the
  /// run, see framework/core/profile.h), then flushes.
  void write_profile(const std::map<std::string, double>& values);
  /// Records final_step, final_cost and the search's status, then flushes.
  void finish(int final_step, double final_cost, SearchStatus status);

  const std::string& path() const;
  int steps_written() const;
  int n_surfaces() const;
  long long candidates_written() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ---- Reading (for `tailor validate FILE.h5 --step K` and tests) ----

/// One logged state (of one surface, for a joint log), as read back.
struct LoggedStep {
  std::vector<std::vector<int>> cycles;
  std::vector<std::array<SlotRecord, 3>> pants;
  double total_cost = 0;              // this surface's total cost
  double joint_total_cost = 0;        // the state's (weighted) total; = total_cost for one surface
  std::vector<double> surface_costs;  // joint logs: every surface's total cost
  StepKind move = StepKind::Init;
  std::vector<double> cycle_costs;
  int moved_cycle = -1, alternative = -1, parent = -1;
  double seconds = 0, elapsed = 0;
  std::vector<std::array<int, 3>> faces;  // empty if the step stored none (use /mesh/faces)
};

/// The log's mesh (of one surface) and run description.
struct TrajectoryContents {
  int n_surfaces = 1;
  /// The boundary loops in slot order (empty: logs that did not record them;
  /// then topological order).
  std::vector<std::vector<int>> boundary_loops;
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<int, 3>> faces;
  int n_steps = 0;
  std::string config_json;
  int genus = 0, boundaries = 0;
  std::string input_path, input_sha256;
  /// A SearchStatus spelling once finished; "running" while a writer is live
  /// (or was killed), "aborted" when it was closed without finishing.
  std::string status;
  long long n_candidates = 0;
};

/// Reads /mesh (of `surface` in a joint log) and the run's attributes. Throws
/// tailor::ReadError ("<path>: <problem>") when the file is missing, not
/// HDF5, not a log, or has no such surface.
TrajectoryContents read_trajectory_mesh(const std::string& path, int surface = 0);
/// Reads /steps/NNNNNN (of `surface`). Throws tailor::ReadError when it is
/// missing or malformed.
LoggedStep read_trajectory_step(const std::string& path, int step, int surface = 0);
/// Reads every /candidates row. Throws tailor::ReadError like the others.
std::vector<CandidateRecord> read_trajectory_candidates(const std::string& path);

}  // namespace tailor::search
