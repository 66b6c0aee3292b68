// The data and HTML of a viewer page (`tailor view`, `tailor render`): any
// output Tailor writes (a decompose folder, a consistent or map folder, a
// trajectory log) turned into one JSON object with the meshes, pants labels,
// cycles, PD-graph and search steps as base64 typed arrays, inlined with the
// bundled viewer script (apps/viewer, built by CMake from npm packages pinned
// in its package-lock.json) into one self-contained HTML file.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace tailor::apps {

struct ViewOptions {
  /// Leave out the search (steps, candidates) even when a log is present.
  bool no_search = false;
  /// Per-step pants labels are computed while the steps' faces sum to at
  /// most this many (later steps then show the final labels with their own
  /// cycles); the last step is always labelled.
  long long label_budget_faces = 30'000'000;
};

/// The page data for `input`: a folder with decomposition.json, consistent.json
/// (and metrics.json for a map), or a trajectory log (.h5).
/// \throw ReadError for missing or unreadable files (a truncated log),
/// InvalidInput for a folder that is not Tailor output.
nlohmann::json view_data(const std::string& input, const ViewOptions& options = {});

/// The folder holding the built viewer (viewer.bundle.js, page.html, the
/// render scripts and their node_modules): $TAILOR_VIEWER_DIR, else the one
/// this build made. \throw InvalidInput when the viewer was not built.
std::string viewer_dir();

/// The self-contained page: the template with the data and the bundle inlined.
std::string view_page_html(const nlohmann::json& data);

}  // namespace tailor::apps
