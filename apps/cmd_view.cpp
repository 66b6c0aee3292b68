// `tailor view DIR [--out FILE.html]`: one self-contained HTML page of any
// Tailor output (decomposition, search trajectory, consistent decomposition,
// map), and `tailor render DIR --out PREFIX`: PNGs of the same page rendered
// headlessly by Debian's chromium (apps/viewer/render.mjs, playwright-core).
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "apps/commands.h"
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

struct ViewCliOptions {
  std::string input, out;
  int step = -1;
  bool no_search = false;
  bool quiet = false;
};

struct RenderCliOptions {
  std::string input, out;
  std::string views = "front";
  std::string size = "1200x800";
  std::string chromium;
  int step = -1;
  bool no_search = false;
  bool quiet = false;
};

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::string default_page_path(const std::string& input) {
  const fs::path in(input);
  if (fs::is_directory(in)) return (in / "view.html").string();
  fs::path p = in;
  return p.replace_extension(".html").string();
}

const std::vector<std::string> kViews = {"front", "back", "left", "right", "top", "bottom", "iso"};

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

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

}  // namespace

Runner add_view_command(CLI::App& app) {
  auto o = std::make_shared<ViewCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "view",
      "One self-contained HTML page of a Tailor output (decomposition, search, consistent, map)");
  sub->add_option("input", o->input,
                  "An output folder (decompose, consistent or map) or a trajectory log (.h5)")
      ->required();
  sub->add_option("--out", o->out,
                  "The page to write (default DIR/view.html, or LOG.html next to a log)");
  sub->add_flag("--no-search", o->no_search,
                "Leave out the search trajectory even when the folder has one");
  sub->add_option("--step", o->step, "Open at this step of the search (default: the last)");
  sub->add_flag("-q,--quiet", o->quiet, "No progress output");
  return [o] {
    const auto t0 = std::chrono::steady_clock::now();
    nlohmann::json data = view_data(o->input, {.no_search = o->no_search});
    set_initial_step(data, o->step);
    const std::string html = view_page_html(data);
    const std::string out = o->out.empty() ? default_page_path(o->input) : o->out;
    if (auto parent = fs::path(out).parent_path(); !parent.empty()) fs::create_directories(parent);
    io::write_text_atomically(out, html);
    if (!o->quiet)
      std::cerr << fmt::format(
          "view: {} ({} surface{}, {} pants{}), {:.1f} MB, {:.2f} s -> {}\n",
          data["kind"].get<std::string>(), data["surfaces"].size(),
          data["surfaces"].size() == 1 ? "" : "s", data["graph"].value("nodes", 0),
          data.contains("search") ? fmt::format(", {} steps", data["search"]["steps"].size()) : "",
          html.size() / 1e6, since(t0), out);
    return 0;
  };
}

Runner add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "render", "PNG renders of a Tailor output's page, headless (Debian's chromium)");
  sub->add_option("input", o->input, "An output folder or a trajectory log, as for `tailor view`")
      ->required();
  sub->add_option("--out", o->out, "Prefix of the PNGs: PREFIX_<view>.png")->required();
  sub->add_option("--views", o->views,
                  "Comma-separated views: front, back, left, right, top, bottom, iso")
      ->capture_default_str();
  sub->add_option("--size", o->size, "Image size WIDTHxHEIGHT in pixels")->capture_default_str();
  sub->add_option("--chromium", o->chromium,
                  fmt::format("The chromium executable (default $TAILOR_CHROMIUM or {})",
                              TAILOR_CHROMIUM_EXECUTABLE));
  sub->add_flag("--no-search", o->no_search, "Leave out the search trajectory");
  sub->add_option("--step", o->step,
                  "Render this step of the search (default: the last; 0 = the initial PD)");
  sub->add_flag("-q,--quiet", o->quiet, "No progress output");
  return [o] {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<std::string> views = parse_views(o->views);
    const auto [w, h] = parse_size(o->size);
    std::string chromium = o->chromium;
    if (chromium.empty()) {
      const char* env = std::getenv("TAILOR_CHROMIUM");
      chromium = env && *env ? env : TAILOR_CHROMIUM_EXECUTABLE;
    }
    if (!fs::exists(chromium))
      throw InvalidInput(
          fmt::format("render: no chromium at {} (install Debian's chromium: "
                      "scripts/install-deps.sh, or give --chromium)",
                      chromium));
    const std::string dir = viewer_dir();
    nlohmann::json data = view_data(o->input, {.no_search = o->no_search});
    set_initial_step(data, o->step);
    // The page goes to a private temporary folder, removed afterwards.
    std::string tmpl = (fs::temp_directory_path() / "tailor-render-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw AlgorithmError("render: cannot create a temporary folder");
    const fs::path tmp(tmpl);
    const std::string page = (tmp / "page.html").string(), log = (tmp / "render.log").string();
    io::write_text_atomically(page, view_page_html(data));
    if (auto parent = fs::path(o->out).parent_path(); !parent.empty())
      fs::create_directories(parent);
    const int rc =
        run_process({TAILOR_NODE_EXECUTABLE, (fs::path(dir) / "render.mjs").string(), page, o->out,
                     o->views, std::to_string(w), std::to_string(h), chromium},
                    log);
    const std::string problem = last_line(log);
    std::error_code ec;
    fs::remove_all(tmp, ec);
    if (rc != 0) throw AlgorithmError(problem.empty() ? "render: the renderer failed" : problem);
    if (!o->quiet) {
      for (const auto& v : views) std::cerr << fmt::format("render: wrote {}_{}.png\n", o->out, v);
      std::cerr << fmt::format("render: {} view{} of {} at {}x{} in {:.2f} s\n", views.size(),
                               views.size() == 1 ? "" : "s", data["kind"].get<std::string>(), w, h,
                               since(t0));
    }
    return 0;
  };
}

}  // namespace tailor::apps
