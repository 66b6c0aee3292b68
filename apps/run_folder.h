// Output folders that are complete and of one run (issue 31 item 11). A
// command writing an output folder (decompose, consistent, map) first marks
// it as in progress, DIR/.tailor-run {"schema": "tailor-run", "run_id",
// "state": "in-progress", "command", "pid", "started"} written atomically,
// after removing stale temporary files of a killed run (`*.tmp.*` in DIR and
// its subfolders); every file it writes records the run id
// (framework/core/run_id.h); it rewrites the marker with "state": "complete"
// last. Readers of a folder (validate, view, morph, map --from) refuse, in
// one line, a folder whose marker is not complete, or one of whose parts
// (decomposition.json, consistent.json, correspondence.json, metrics.json,
// each surface's decomposition.json, trajectory.h5, the map .h5) carries
// another run id, or none. A folder written before run ids existed (no
// marker, no part with a run id) is still read.
#pragma once

#include <string>

namespace tailor::apps {

/// The marker's file name inside an output folder.
inline constexpr const char* kRunMarker = ".tailor-run";

/// Marks `dir` (which must exist) as being written by this process's run:
/// draws the run id unless one is set (or takes `adopt_id`, for `map --from
/// DIR` into DIR itself), removes stale `*.tmp.*` files and folders of a
/// killed run, writes the in-progress marker. Idempotent for a folder this
/// process already began.
void begin_run_folder(const std::string& dir, const std::string& command,
                      const std::string& adopt_id = "");
/// Rewrites the marker with state "complete" (after every output).
void finish_run_folder(const std::string& dir);

/// The run id of a complete folder's marker, "" when it has none (an older
/// tailor's folder). \throw ReadError when the marker is unreadable.
std::string folder_run_id(const std::string& dir);

/// Why folder `dir` must not be read (one line, naming the folder and what
/// to do), or "" when it is complete and all its parts carry its run id, or
/// it is an older tailor's folder.
std::string run_folder_problem(const std::string& dir);
/// For a file given by its path (a decomposition.json, consistent.json):
/// the problem of its folder when that folder has a marker, else "".
std::string run_folder_problem_of_file(const std::string& file);

}  // namespace tailor::apps
