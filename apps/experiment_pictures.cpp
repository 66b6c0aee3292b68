// Pictures in an experiment's summary (see experiment_pictures.h).
#include "apps/experiment_pictures.h"

#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "apps/page_render.h"
#include "apps/summary_text.h"
#include "framework/core/error.h"
#include "framework/io/atomic_file.h"

namespace tailor::apps {
namespace {

namespace fs = std::filesystem;

std::vector<std::map<std::string, std::string>> read_summary_rows(const fs::path& tsv) {
  std::ifstream in(tsv);
  if (!in) throw ReadError(fmt::format("{}: cannot open", tsv.string()));
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, '\t');) cells.push_back(c);
    return cells;
  };
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i)
      row[header[i]] = tsv_unescape(cells[i]);
    rows.push_back(std::move(row));
  }
  return rows;
}

double number(const std::string& s) {
  try {
    return std::stod(s);
  } catch (const std::exception&) {
    return std::nan("");
  }
}

std::string file_safe(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return s;
}

}  // namespace

int add_summary_pictures(const std::string& dir, int models, bool quiet) {
  if (models <= 0) return 0;
  auto warn = [&](const std::string& s) {
    if (!quiet) std::cerr << "warning: " << s << "\n";
  };
  std::string why;
  if (!renders_available(&why)) {
    warn(fmt::format("no pictures in the summary ({})", why));
    return 0;
  }
  const fs::path root(dir);
  // The best job of every model, models in summary order: the lowest final
  // cost among the jobs with the model's first criterion (costs of different
  // criteria do not compare).
  std::vector<std::string> order;
  std::map<std::string, std::map<std::string, std::string>> best;
  for (auto& row : read_summary_rows(root / "summary.tsv")) {
    if (row["status"] != "ok" || !std::isfinite(number(row["final_cost"]))) continue;
    const std::string model = row["model"];
    if (!best.count(model))
      order.push_back(model), best[model] = row;
    else if (row["criterion"] == best[model]["criterion"] &&
             number(row["final_cost"]) < number(best[model]["final_cost"]))
      best[model] = row;
  }
  std::ostringstream md;
  md << "\n## Pictures\n\nPer model the job with the lowest final cost under the model's first "
        "criterion (`tailor render`, iso view): the initial decomposition and the result of its "
        "search.\n\n| model | job | criterion | search | initial | final |\n"
        "|---|---|---|---|---|---|\n";
  int written = 0, shown = 0;
  fs::create_directories(root / "pictures");
  for (const std::string& model : order) {
    if (shown == models) break;
    const auto& row = best[model];
    const fs::path out = root / "jobs" / row.at("id") / "out";
    if (!fs::exists(out)) continue;
    std::array<std::string, 2> cells;
    for (int k = 0; k < 2; ++k) {
      const std::string name =
          fmt::format("{}_{}_{}", file_safe(model), row.at("id"), k == 0 ? "initial" : "final");
      RenderRequest r{.input = out.string(),
                      .prefix = (root / "pictures" / name).string(),
                      .views = {"iso"},
                      .width = 480,
                      .height = 360,
                      .step = k == 0 ? 0 : -1};
      try {
        render_output(r);
        cells[k] = fmt::format("![](pictures/{}_iso.png)", name);
        ++written;
      } catch (const std::exception& e) {
        cells[k] = "–";
        if (k == 1 || std::string(e.what()).find("no search") == std::string::npos)
          warn(fmt::format("no picture of job {} ({})", row.at("id"), e.what()));
      }
    }
    md << fmt::format(
        "| {} | {} | {} | {} | {} | {} |\n", markdown_cell(model), markdown_cell(row.at("id")),
        markdown_cell(row.count("criterion") ? row.at("criterion") : ""),
        markdown_cell(row.count("search") ? row.at("search") : ""), cells[0], cells[1]);
    ++shown;
  }
  const fs::path summary = root / "summary.md";
  std::ifstream in(summary);
  std::ostringstream text;
  text << in.rdbuf();
  io::write_text_atomically(summary.string(), text.str() + md.str());
  return written;
}

}  // namespace tailor::apps
