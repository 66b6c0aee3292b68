// Headless renders of viewer pages (`tailor render`, and the pictures of an
// experiment's summary): the page of an output is written to a private
// temporary folder and apps/viewer/render.mjs screenshots it in Debian's
// chromium (playwright-core, software WebGL).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace tailor::apps {

struct RenderRequest {
  std::string input;   // an output folder or a trajectory log, as for `tailor view`
  std::string prefix;  // PNGs are PREFIX_<view>.png
  std::vector<std::string> views = {"front"};
  int width = 1200, height = 800;
  std::string chromium;  // empty: $TAILOR_CHROMIUM, else the one the build found
  int step = -1;         // a search step (-1: the last)
  bool no_search = false;
};

struct RenderResult {
  std::vector<std::string> pngs;
  std::string kind;  // the page's kind (decomposition, search, consistent, map)
};

/// The known views, checked: front, back, left, right, top, bottom, iso.
/// \throw InvalidInput naming an unknown one.
std::vector<std::string> parse_views(const std::string& comma_separated);
/// "WIDTHxHEIGHT", 64..8192 each. \throw InvalidInput otherwise.
std::pair<int, int> parse_size(const std::string& size);
/// The chromium a render uses when none is given.
std::string default_chromium();
/// Whether renders can run here (the viewer is built, chromium is there).
bool renders_available(std::string* why = nullptr);
/// --step K: the page opens at step K. \throw InvalidInput when the output
/// has no search or no such step.
void set_initial_step(nlohmann::json& data, int step);

/// \throw InvalidInput (no chromium, no viewer, bad request), ReadError
/// (unreadable output), AlgorithmError (the browser failed; its one line).
RenderResult render_output(const RenderRequest& request);

}  // namespace tailor::apps
