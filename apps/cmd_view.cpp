// `tailor view DIR [--out FILE.html]`: one self-contained HTML page of any
// Tailor output (decomposition, search trajectory, consistent decomposition,
// map), and `tailor render DIR --out PREFIX`: PNGs of the same page rendered
// headlessly by Debian's chromium (apps/viewer/render.mjs, playwright-core).
#include <chrono>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "apps/commands.h"
#include "apps/page_render.h"
#include "apps/view_page.h"
#include "framework/core/error.h"
#include "framework/io/atomic_file.h"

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
  sub->add_option(
      "--chromium", o->chromium,
      fmt::format("The chromium executable (default $TAILOR_CHROMIUM or {})", default_chromium()));
  sub->add_flag("--no-search", o->no_search, "Leave out the search trajectory");
  sub->add_option("--step", o->step,
                  "Render this step of the search (default: the last; 0 = the initial PD)");
  sub->add_flag("-q,--quiet", o->quiet, "No progress output");
  return [o] {
    const auto t0 = std::chrono::steady_clock::now();
    RenderRequest r{.input = o->input,
                    .prefix = o->out,
                    .views = parse_views(o->views),
                    .chromium = o->chromium,
                    .step = o->step,
                    .no_search = o->no_search};
    std::tie(r.width, r.height) = parse_size(o->size);
    const RenderResult done = render_output(r);
    if (!o->quiet) {
      for (const auto& png : done.pngs) std::cerr << fmt::format("render: wrote {}\n", png);
      std::cerr << fmt::format("render: {} view{} of {} at {}x{} in {:.2f} s\n", r.views.size(),
                               r.views.size() == 1 ? "" : "s", done.kind, r.width, r.height,
                               since(t0));
    }
    return 0;
  };
}

}  // namespace tailor::apps
