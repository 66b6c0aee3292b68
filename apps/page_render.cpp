// Headless renders of viewer pages (see page_render.h).
#include "apps/page_render.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "apps/view_page.h"
#include "framework/core/error.h"
#include "framework/io/atomic_file.h"

#ifndef TAILOR_NODE_EXECUTABLE
#define TAILOR_NODE_EXECUTABLE "node"
#endif
#ifndef TAILOR_CHROMIUM_EXECUTABLE
#define TAILOR_CHROMIUM_EXECUTABLE "/usr/bin/chromium"
#endif

namespace tailor::apps {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kViews = {"front", "back", "left", "right", "top", "bottom", "iso"};

// Runs argv, its stdout and stderr to `log`; returns the exit status.
int run_process(const std::vector<std::string>& argv, const std::string& log) {
  const pid_t pid = fork();
  if (pid < 0) throw AlgorithmError("render: cannot start a process");
  if (pid == 0) {
    std::FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      dup2(fileno(f), 1);
      dup2(fileno(f), 2);
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    std::fprintf(stderr, "render: cannot run %s\n", args[0]);
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

}  // namespace

std::vector<std::string> parse_views(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream s(list);
  for (std::string v; std::getline(s, v, ',');) {
    if (std::find(kViews.begin(), kViews.end(), v) == kViews.end())
      throw InvalidInput(fmt::format(
          "--views: unknown view '{}' (known: front, back, left, right, top, bottom, iso)", v));
    out.push_back(v);
  }
  if (out.empty()) throw InvalidInput("--views: give at least one view");
  return out;
}

std::pair<int, int> parse_size(const std::string& size) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  std::istringstream s(size);
  if (!(s >> w >> x >> h) || x != 'x' || (s >> rest) || w < 64 || h < 64 || w > 8192 || h > 8192)
    throw InvalidInput(fmt::format(
        "--size: '{}' is not WIDTHxHEIGHT with 64..8192 pixels each (e.g. 1200x800)", size));
  return {w, h};
}

// --step K: the page opens at step K (checked against the log's steps).
void set_initial_step(nlohmann::json& data, int step) {
  if (step < 0) return;
  if (!data.contains("search"))
    throw InvalidInput("--step: this output has no search trajectory to step through");
  const int n = static_cast<int>(data["search"]["steps"].size());
  if (step >= n)
    throw InvalidInput(fmt::format("--step {}: the search has steps 0..{}", step, n - 1));
  data["initial_step"] = step;
}

std::string default_chromium() {
  const char* env = std::getenv("TAILOR_CHROMIUM");
  return env && *env ? env : TAILOR_CHROMIUM_EXECUTABLE;
}

bool renders_available(std::string* why) {
  try {
    viewer_dir();
  } catch (const InvalidInput& e) {
    if (why) *why = e.what();
    return false;
  }
  if (!fs::exists(default_chromium())) {
    if (why) *why = fmt::format("no chromium at {}", default_chromium());
    return false;
  }
  return true;
}

RenderResult render_output(const RenderRequest& o) {
  std::string chromium = o.chromium.empty() ? default_chromium() : o.chromium;
  if (!fs::exists(chromium))
    throw InvalidInput(
        fmt::format("render: no chromium at {} (install Debian's chromium: "
                    "scripts/install-deps.sh, or give --chromium)",
                    chromium));
  const std::string dir = viewer_dir();
  nlohmann::json data = view_data(o.input, {.no_search = o.no_search});
  set_initial_step(data, o.step);
  // The page goes to a private temporary folder, removed afterwards.
  std::string tmpl = (fs::temp_directory_path() / "tailor-render-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw AlgorithmError("render: cannot create a temporary folder");
  const fs::path tmp(tmpl);
  const std::string page = (tmp / "page.html").string(), log = (tmp / "render.log").string();
  io::write_text_atomically(page, view_page_html(data));
  if (auto parent = fs::path(o.prefix).parent_path(); !parent.empty())
    fs::create_directories(parent);
  std::string views;
  for (const auto& v : o.views) views += (views.empty() ? "" : ",") + v;
  const int rc =
      run_process({TAILOR_NODE_EXECUTABLE, (fs::path(dir) / "render.mjs").string(), page, o.prefix,
                   views, std::to_string(o.width), std::to_string(o.height), chromium},
                  log);
  const std::string problem = last_line(log);
  std::error_code ec;
  fs::remove_all(tmp, ec);
  if (rc != 0) throw AlgorithmError(problem.empty() ? "render: the renderer failed" : problem);
  RenderResult r;
  r.kind = data["kind"].get<std::string>();
  for (const auto& v : o.views) r.pngs.push_back(fmt::format("{}_{}.png", o.prefix, v));
  return r;
}

}  // namespace tailor::apps
