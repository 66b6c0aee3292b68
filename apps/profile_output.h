// The run profile (framework/core/profile.h) as the CLI writes it: a JSON
// object of per-phase seconds and counts for decomposition.json (and the
// log's root attributes), and `--profile`'s table of kernel calls,
// DIR/profile.h5 (schema in docs/profiling.md).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/core/profile.h"

namespace tailor::apps {

/// The counters, plus the run's top-level phases (`phase_<name>_seconds`).
std::map<std::string, double> profile_values(
    const core::Profile& profile, const std::vector<std::pair<std::string, double>>& phases);

nlohmann::json profile_json(const std::map<std::string, double>& values);

/// Writes DIR/profile.h5 atomically: /kernel_calls/{nodes, cut_points,
/// searches, settled, route, seconds} (one row per call, in call order) and
/// the values as root attributes. \throw std::runtime_error naming the file.
void write_profile_table(const std::string& dir, const core::Profile& profile,
                         const std::map<std::string, double>& values);

}  // namespace tailor::apps
