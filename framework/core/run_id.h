// The id of this process's run (issue 31, folder completeness): a command that
// writes an output folder (decompose, consistent, map) draws one id at its
// start, and every file it writes that can carry it records it
// (decomposition.json, consistent.json, correspondence.json, metrics.json as
// "run_id"; the trajectory log and the .h5 map as root attribute "run_id"),
// so a reader can tell a folder whose parts come from different runs
// (apps/run_folder.h). Empty until a command sets it (library users and
// tests that write outputs directly record none).
#pragma once

#include <string>

namespace tailor::core {

/// A fresh id: 16 random hex digits (64 bits from the system's random
/// device), '-', the start time in UTC ("20250101T120000Z").
std::string new_run_id();
/// This process's run id ("" when none was set).
const std::string& current_run_id();
/// Sets it (once per command, before any output is written).
void set_current_run_id(const std::string& id);

}  // namespace tailor::core
