// Implementation of the shared test helpers.
#include "test_support.h"

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "criteria/builtin.h"
#include "framework/consistent/alignment.h"
#include "framework/io/read_mesh.h"
#include "framework/mesh/mesh_check.h"
#include "search/search.h"

namespace tailor::testing {

std::optional<std::filesystem::path> shared_models_dir() {
  if (const char* env = std::getenv("TAILOR_MODELS")) {
    std::filesystem::path p(env);
    if (std::filesystem::exists(p / "MANIFEST.tsv")) return p;
  }
  const std::filesystem::path p =
      std::filesystem::path(TAILOR_SOURCE_DIR) / ".." / "shared" / "models";
  if (std::filesystem::exists(p / "MANIFEST.tsv")) return std::filesystem::canonical(p);
  return std::nullopt;
}

std::filesystem::path scratch_dir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string id = name;
  if (info) id = std::string(info->test_suite_name()) + "." + info->name() + "." + name;
  for (char& c : id)
    if (c == '/') c = '_';
  std::filesystem::path dir = std::filesystem::path(TAILOR_TEST_TMP) / id;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

CommandResult run_shell(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

CommandResult run_cli(const std::string& args) {
  return run_shell(std::string(TAILOR_CLI) + " " + args);
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::vector<std::map<std::string, std::string>> read_tsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string f;
    while (std::getline(ss, f, '\t')) out.push_back(f);
    if (!s.empty() && s.back() == '\t') out.push_back("");
    return out;
  };
  if (std::getline(in, line)) header = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size(); ++i) row[header[i]] = i < f.size() ? f[i] : "";
    rows.push_back(row);
  }
  return rows;
}

std::vector<std::map<std::string, std::string>> without_timings(
    std::vector<std::map<std::string, std::string>> rows) {
  for (auto& r : rows)
    for (auto it = r.begin(); it != r.end();)
      it = (it->first.ends_with("_s") || it->first == "job_seconds" || it->first == "peak_rss_mb")
               ? r.erase(it)
               : std::next(it);
  return rows;
}

namespace {
std::vector<std::string> without_examples(std::vector<std::string> names) {
  std::erase_if(names, [](const std::string& n) { return n.rfind("example-", 0) == 0; });
  return names;
}
}  // namespace

std::vector<std::string> cli_criteria() { return without_examples(criteria::criterion_names()); }
std::vector<std::string> cli_strategies() { return without_examples(search::strategy_names()); }

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::filesystem::path generated_surface_file(const std::filesystem::path& dir, int genus,
                                             int vertices) {
  const std::filesystem::path p = dir / fmt::format("g{}_{}.off", genus, vertices);
  const auto r = run_cli(
      fmt::format("generate --genus {} --vertices {} --out {}", genus, vertices, p.string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return p;
}

std::filesystem::path bent_surface_file(const std::filesystem::path& dir, int genus, int vertices,
                                        double bend, double taper) {
  const std::filesystem::path p = dir / fmt::format("g{}_{}_bent{}.off", genus, vertices, bend);
  const auto r =
      run_cli(fmt::format("generate --genus {} --vertices {} --bend {} --taper {} --out {}", genus,
                          vertices, bend, taper, p.string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return p;
}

std::filesystem::path sheared_surface_file(const std::filesystem::path& dir, int genus,
                                           int vertices) {
  const mesh::PolygonSoup soup = io::read_off(generated_surface_file(dir, genus, vertices));
  std::string text = fmt::format("OFF\n{} {} 0\n", soup.points.size(), soup.n_faces());
  for (const auto& [x, y, z] : soup.points)  // triangular in (x, y, z): no self-intersections
    text += fmt::format("{:.17g} {:.17g} {:.17g}\n", x, 1.2 * y + 0.05 * x * x,
                        z + 0.07 * x * y + 0.02 * y * y);
  for (std::size_t f = 0; f + 1 < soup.face_offsets.size(); ++f) {
    text += std::to_string(soup.face_offsets[f + 1] - soup.face_offsets[f]);
    for (auto i = soup.face_offsets[f]; i < soup.face_offsets[f + 1]; ++i)
      text += fmt::format(" {}", soup.face_vertices[i]);
    text += '\n';
  }
  const std::filesystem::path p = dir / fmt::format("g{}_{}_sheared.off", genus, vertices);
  write_text(p, text);
  return p;
}

std::vector<consistent::SurgeryPlan> corresponding_surgery_plans(
    const mesh::TriangleMesh& a, const mesh::TriangleMesh& b, int n_points,
    std::vector<std::pair<int, int>> pairs) {
  const consistent::SurfaceFrame f = consistent::surface_frame(a);
  const consistent::Similarity to_b = consistent::align_surfaces(a, b).b_to_a.inverse();
  consistent::SurgeryPlan pa, pb;
  for (int k = 0; k < n_points; ++k) {
    const Eigen::Vector3d axis = f.axes.col(2 - k / 2) * (k % 2 ? -1.0 : 1.0);
    mesh::Index best = 0;
    for (mesh::Index v = 0; v < a.n_vertices(); ++v)
      if ((a.position(v) - f.centroid).dot(axis) > (a.position(best) - f.centroid).dot(axis))
        best = v;
    pa.points.push_back({.vertex = best});
    pb.points.push_back({.xyz = to_b.apply(a.position(best))});
  }
  pa.pairs = pb.pairs = std::move(pairs);
  return {pa, pb};
}

void write_equator_surgery_plan(const std::filesystem::path& mesh_path,
                                const std::filesystem::path& plan) {
  const mesh::TriangleMesh m = mesh::load_mesh(mesh_path.string());
  Eigen::Vector3d hi = m.position(0), lo = m.position(0);
  for (const auto& p : m.positions()) {
    if (p.x() > hi.x()) hi = p;
    if (p.x() < lo.x()) lo = p;
  }
  write_text(plan, fmt::format(R"({{"points": [{{"xyz": [{}, {}, {}]}}, {{"xyz": [{}, {}, {}]}}],
                             "pairs": [[0, 1]]}})",
                               hi.x(), hi.y(), hi.z(), lo.x(), lo.y(), lo.z()));
}

int count_occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

void expect_one_line_refusal(const CommandResult& r, const std::string& fragment) {
  EXPECT_TRUE(r.exit_code == 1 || r.exit_code == 2) << r.exit_code << ": " << r.output;
  EXPECT_EQ(count_occurrences(r.output, "error: ") + count_occurrences(r.output, "invalid: "), 1)
      << r.output;
  EXPECT_EQ(count_occurrences(r.output, "\n"), 1) << r.output;
  EXPECT_NE(r.output.find(fragment), std::string::npos) << r.output;
}

}  // namespace tailor::testing
