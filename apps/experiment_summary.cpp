// summary.tsv / summary.md from the job records (see experiment_summary.h).
#include "apps/experiment_summary.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "apps/cross_evaluation.h"
#include "apps/experiment_runner.h"
#include "apps/experiment_suite.h"
#include "apps/summary_text.h"
#include "criteria/builtin.h"
#include "framework/core/error.h"
#include "framework/io/atomic_file.h"
#include "framework/io/json_file.h"

namespace tailor::apps {

namespace fs = std::filesystem;
using mesh::Index;

namespace {

nlohmann::json read_or_null(const fs::path& p) {
  try {
    if (!fs::is_regular_file(p)) return nullptr;
    return io::read_json_file(p.string(), "record");
  } catch (const std::exception&) {
    return nullptr;
  }
}

std::string cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return fmt::format("{:.6g}", v.get<double>());
  return v.dump();
}

// The job's cross-evaluation: written by the job itself (decompose
// --cross-evaluate), else computed once here and kept in jobs/<id>/evaluation.json.
nlohmann::json job_evaluation(const fs::path& job) {
  for (const fs::path& f : {job / "out" / "evaluation.json", job / "evaluation.json"})
    if (nlohmann::json j = read_or_null(f); !j.is_null()) return j;
  nlohmann::json out = cross_evaluation_of_folder((job / "out").string());
  if (!out.empty())
    io::write_text_atomically((job / "evaluation.json").string(), out.dump(1) + "\n");
  return out;
}

const std::vector<std::string>& map_columns() {
  static const std::vector<std::string> c = {"map_flipped_ab",  "map_flipped_ba", "map_unmapped_ab",
                                             "map_unmapped_ba", "map_sd_ab",      "map_sd_ba",
                                             "map_round_trip",  "map_eps_mean",   "map_s",
                                             "map_vertices_a",  "map_vertices_b"};
  return c;
}

// The quality of a map job (its metrics.json, see docs/mapping.md): flipped
// and unmapped triangles/vertices and symmetric Dirichlet energy both ways,
// the A->B->A round trip (mean, fraction of the bounding-box diagonal), the
// mean flattening distortion eps of the chosen hexagon layout, seconds.
void add_map_columns(const nlohmann::json& m, nlohmann::json& row) {
  if (m.is_null()) return;
  for (const auto& [dir, suffix] : {std::pair{"a_to_b", "ab"}, std::pair{"b_to_a", "ba"}}) {
    const nlohmann::json mm =
        m.value(dir, nlohmann::json::object()).value("metrics", nlohmann::json::object());
    row[std::string("map_flipped_") + suffix] = mm.value("flipped_triangles", 0);
    row[std::string("map_unmapped_") + suffix] = mm.value("unmapped_vertices", 0);
    row[std::string("map_sd_") + suffix] = mm.value("symmetric_dirichlet", 0.0);
  }
  row["map_round_trip"] = m.value("a_to_b", nlohmann::json::object()).value("round_trip_mean", 0.0);
  // The mapped meshes' sizes (a coarse input is mapped at its refined resolution).
  const nlohmann::json surfaces = m.value("surfaces", nlohmann::json::object());
  for (const auto& [side, column] :
       {std::pair{"a", "map_vertices_a"}, std::pair{"b", "map_vertices_b"}})
    row[column] = surfaces.value(side, nlohmann::json::object()).value("vertices", 0);
  double eps = 0;
  int n = 0;
  for (const auto& h : m.value("half_patches", nlohmann::json::array())) {
    const std::string layout = h.value("layout", "");
    for (const char* side : {"eps_a", "eps_b"})
      if (h.contains(side) && h[side].contains(layout)) {
        eps += h[side][layout].get<double>();
        ++n;
      }
  }
  if (n > 0) row["map_eps_mean"] = eps / n;
  row["map_s"] = m.value("seconds", 0.0);
}

// Least-squares fit log t = a log V + b log g + c over the ok rows with t,
// V, g > 0; a (and b when the genus varies) are the empirical exponents.
std::string scaling_fit(const std::vector<nlohmann::json>& rows, const std::string& column) {
  std::vector<std::array<double, 3>> pts;
  std::set<double> vs, gs;
  for (const auto& r : rows) {
    if (r.value("status", "") != "ok" || !r.contains(column) || !r[column].is_number()) continue;
    const double t = r[column].get<double>(), v = r.value("vertices", 0.0),
                 g = r.value("genus", 0.0);
    if (t <= 0 || v <= 0 || g <= 0) continue;
    pts.push_back({std::log(v), std::log(g), std::log(t)});
    vs.insert(v);
    gs.insert(g);
  }
  // A fit needs sizes spread over at least a factor 2.
  if (pts.size() < 3 || vs.size() < 2 || *vs.rbegin() < 2 * *vs.begin()) return "";
  const bool with_genus = gs.size() >= 2;
  const int k = with_genus ? 3 : 2;
  Eigen::MatrixXd A(pts.size(), k);
  Eigen::VectorXd y(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    A(i, 0) = pts[i][0];
    if (with_genus) A(i, 1) = pts[i][1];
    A(i, k - 1) = 1;
    y(i) = pts[i][2];
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(y);
  const Eigen::VectorXd res = y - A * x;
  const double mean = y.mean();
  const double ss_tot = (y.array() - mean).square().sum();
  const double r2 = ss_tot > 0 ? 1 - res.squaredNorm() / ss_tot : 1;
  return fmt::format("| {} | {} | {:.2f} | {} | {:.3f} |\n", column, pts.size(), x(0),
                     with_genus ? fmt::format("{:.2f}", x(1)) : "", r2);
}

std::string scaling_fit_section(const std::vector<nlohmann::json>& rows) {
  std::string body;
  for (const char* column : {"init_pd_s", "move_s", "search_s", "total_s"})
    body += scaling_fit(rows, column);
  if (body.empty()) return "";
  return "\n## Scaling fit\n\nLeast squares of log t = a log V + b log g + c over the ok jobs "
         "(V = input vertices, g = genus; b only when the genus varies). `init_pd_s` is the "
         "initial decomposition (cut system, pants cycles, labeling), `move_s` the mean seconds "
         "of one evaluated move.\n\n| time | jobs | a (V) | b (genus) | R^2 "
         "|\n|---|---|---|---|---|\n" +
         body;
}

}  // namespace

SummaryCounts write_experiment_summary(const std::string& dir) {
  refuse_links_in_experiment_folder(dir);  // nothing written through a link
  const fs::path jobs = fs::path(dir) / "jobs";
  if (!fs::is_directory(jobs))
    throw ReadError(fmt::format("{}: no jobs folder (not an experiment output?)", dir));
  std::vector<nlohmann::json> rows;
  static const std::vector<std::string> phases = {"read",         "checks", "cut_system",
                                                  "pants_cycles", "search", "total"};
  for (const auto& e : fs::directory_iterator(jobs)) {
    if (!e.is_directory() || e.path().extension() == ".partial") continue;
    const nlohmann::json rec = read_or_null(e.path() / "job.json");
    if (rec.is_null()) continue;
    nlohmann::json row;
    row["id"] = rec.value("id", "");
    row["model"] = fs::path(rec.value("model", "")).filename().string();
    for (const auto& key : experiment_config_keys())
      row[key] = rec["config"].contains(key) ? rec["config"][key] : nlohmann::json();
    row["repeat"] = rec.value("repeat", 0);
    row["status"] = rec.value("status", "");
    // A consistent or map job: the joint search in consistent.json, the sizes
    // and timings of its first surface.
    const std::string command = rec.value("command", "decompose");
    row["command"] = command;
    const fs::path out = e.path() / "out";
    nlohmann::json dec, joint;
    if (command == "decompose") {
      dec = read_or_null(out / "decomposition.json");
    } else {
      joint = read_or_null(out / "consistent.json");
      if (!joint.is_null() && !joint.value("surfaces", nlohmann::json::array()).empty())
        dec = read_or_null(out / joint["surfaces"][0].value("decomposition", ""));
    }
    if (command == "map") add_map_columns(read_or_null(out / "metrics.json"), row);
    if (!dec.is_null()) {
      row["vertices"] = dec.value("input_vertices", 0);
      row["genus"] = dec.value("genus", 0);
      row["boundaries"] = dec.value("boundaries", 0);
      const nlohmann::json s =
          (joint.is_null() ? dec : joint).value("search", nlohmann::json::object());
      const double initial = s.value("initial_cost", 0.0),
                   final_cost =
                       joint.is_null() ? dec.value("total_cost", 0.0) : s.value("final_cost", 0.0);
      row["initial_cost"] = initial;
      row["final_cost"] = final_cost;
      const double reduction = initial > 0 ? 100 * (initial - final_cost) / initial : 0.0;
      row["reduction_percent"] = std::abs(reduction) < 1e-9 ? 0.0 : reduction;
      row["accepted_steps"] = s.value("accepted_steps", 0);
      row["evaluated_moves"] = s.value("evaluated", 0);
      row["reused_moves"] = s.value("reused", 0);
      row["search_status"] = s.value("status", "");
      const nlohmann::json t = dec.value("timings", nlohmann::json::object());
      for (const auto& ph : phases) row[ph + "_s"] = t.contains(ph) ? t[ph] : nlohmann::json();
      row["init_pd_s"] =
          t.value("cut_system", 0.0) + t.value("pants_cycles", 0.0) + t.value("labeling", 0.0);
      // The profile's counters (framework/core/profile.h).
      const nlohmann::json p =
          (joint.is_null() ? dec : joint).value("profile", nlohmann::json::object());
      if (!p.empty()) {
        row["kernel_calls"] = p.value("kernel_calls", 0);
        row["kernel_s"] = p.value("kernel_seconds", 0.0);
        row["refinement_splits"] = p.value("refinement_splits", 0);
        row["log_writing_s"] = p.value("log_writing_seconds", 0.0);
        const double calls = p.value("a_move_calls", 0.0) + p.value("s_move_calls", 0.0);
        row["move_s"] =
            calls > 0
                ? nlohmann::json((p.value("a_move_seconds", 0.0) + p.value("s_move_seconds", 0.0)) /
                                 calls)
                : nlohmann::json();
      }
    }
    if (row["status"] == "ok" && command == "decompose") {
      const nlohmann::json evaluation = job_evaluation(e.path());  // outlives the loop
      for (const auto& [k, v] : evaluation.items()) row[k] = v;
    }
    row["job_seconds"] = rec.value("seconds", 0.0);
    row["peak_rss_mb"] = rec.value("peak_rss_kb", 0L) / 1024.0;
    row["error"] = rec.value("error", "");
    rows.push_back(row);
  }
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return std::tie(a["model"], a["id"]) < std::tie(b["model"], b["id"]);
  });
  // Optional columns appear when some row has a value.
  auto any = [&](const std::string& c) {
    return std::any_of(rows.begin(), rows.end(),
                       [&](const auto& r) { return r.contains(c) && !r[c].is_null(); });
  };
  std::vector<std::string> columns = {"id"};
  if (std::any_of(rows.begin(), rows.end(),
                  [](const auto& r) { return r["command"] != "decompose"; }))
    columns.push_back("command");
  for (const char* c : {"model", "vertices", "genus", "boundaries"}) columns.push_back(c);
  for (const auto& key : experiment_config_keys())
    if (any(key)) columns.push_back(key);
  for (const char* c : {"repeat", "status", "search_status", "initial_cost", "final_cost",
                        "reduction_percent", "accepted_steps", "evaluated_moves", "reused_moves"})
    columns.push_back(c);
  if (any("eval_length")) {
    for (const auto& name : criteria::criterion_names()) columns.push_back("eval_" + name);
    columns.push_back("pants_area_cv");
  }
  for (const auto& c : map_columns())
    if (any(c)) columns.push_back(c);
  for (const auto& ph : phases) columns.push_back(ph + "_s");
  for (const char* c : {"init_pd_s", "move_s", "kernel_calls", "kernel_s", "refinement_splits",
                        "log_writing_s", "job_seconds", "peak_rss_mb", "error"})
    columns.push_back(c);

  std::ostringstream tsv, md;
  SummaryCounts counts;
  for (std::size_t i = 0; i < columns.size(); ++i) tsv << (i ? "\t" : "") << columns[i];
  tsv << "\n";
  md << fmt::format("# Experiment summary: {}\n\n",
                    markdown_cell(fs::path(dir).filename().string()));
  md << "|";
  for (const auto& c : columns) md << " " << c << " |";
  md << "\n|";
  for (std::size_t i = 0; i < columns.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& r : rows) {
    ++counts.jobs;
    (r["status"] == "ok" ? counts.ok : counts.failed)++;
    md << "|";
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const std::string v = r.contains(columns[i]) ? cell(r[columns[i]]) : "";
      tsv << (i ? "\t" : "") << tsv_escape(v);
      md << " " << markdown_cell(v) << " |";
    }
    tsv << "\n";
    md << "\n";
  }
  md << fmt::format("\n{} jobs: {} ok, {} failed.\n", counts.jobs, counts.ok, counts.failed);
  md << scaling_fit_section(rows);
  io::write_text_atomically((fs::path(dir) / "summary.tsv").string(), tsv.str());
  io::write_text_atomically((fs::path(dir) / "summary.md").string(), md.str());
  return counts;
}

}  // namespace tailor::apps
