// Tests of the `tailor info` command: exit statuses, one-line errors, JSON report and options.
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "framework/io/read_mesh.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using tailor::testing::CommandResult;
using tailor::testing::run_cli;
using tailor::testing::scratch_dir;
using tailor::testing::write_text;
using Point = std::array<double, 3>;
using Face = std::vector<std::int64_t>;

std::string off_text(const std::vector<Point>& points, const std::vector<Face>& faces) {
  std::ostringstream s;
  s.precision(17);
  s << "OFF\n" << points.size() << " " << faces.size() << " 0\n";
  for (const Point& p : points) s << p[0] << " " << p[1] << " " << p[2] << "\n";
  for (const Face& f : faces) {
    s << f.size();
    for (auto v : f) s << " " << v;
    s << "\n";
  }
  return s.str();
}

const std::vector<Point> kTetraPoints = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const std::vector<Face> kTetraFaces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
const std::vector<Point> kOctaPoints = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                        {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
const std::vector<Face> kOctaFaces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                      {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};

/// A tetrahedron (vertices 0..3) plus an octahedron (4..9) far away.
std::string two_components_off() {
  std::vector<Point> pts = kTetraPoints;
  for (Point p : kOctaPoints) pts.push_back({p[0] + 5, p[1], p[2]});
  std::vector<Face> faces = kTetraFaces;
  for (Face f : kOctaFaces) {
    for (auto& v : f) v += 4;
    faces.push_back(f);
  }
  return off_text(pts, faces);
}

/// A Möbius strip: 8 x 1 quads, the strip's two sides swapped across the seam.
std::string moebius_off() {
  const int n = 8;
  std::vector<Point> pts;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    for (int j = 0; j < 2; ++j) {
      const double w = (j == 0 ? -0.5 : 0.5);
      pts.push_back({(2 + w * std::cos(a / 2)) * std::cos(a),
                     (2 + w * std::cos(a / 2)) * std::sin(a), w * std::sin(a / 2)});
    }
  }
  auto id = [&](int i, int j) -> std::int64_t {
    if (i == n) return 1 - j;  // twisted seam
    return 2 * i + j;
  };
  std::vector<Face> faces;
  for (int i = 0; i < n; ++i) {
    faces.push_back({id(i, 0), id(i + 1, 0), id(i + 1, 1)});
    faces.push_back({id(i, 0), id(i + 1, 1), id(i, 1)});
  }
  return off_text(pts, faces);
}

int count(const std::string& text, const std::string& part) {
  int n = 0;
  for (std::size_t pos = text.find(part); pos != std::string::npos; pos = text.find(part, pos + 1))
    ++n;
  return n;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

/// Runs `tailor info file` and checks the exit status and that exactly one
/// output line is an error, naming the file and containing `keyword`.
void expect_info_error(const fs::path& file, int expected_exit, const std::string& keyword) {
  const CommandResult r = run_cli("info '" + file.string() + "'");
  EXPECT_EQ(r.exit_code, expected_exit) << r.output;
  int error_lines = 0;
  for (const std::string& line : lines(r.output)) {
    if (line.rfind("error: ", 0) != 0) continue;
    ++error_lines;
    EXPECT_NE(line.find(file.string()), std::string::npos) << line;
    EXPECT_NE(line.find(keyword), std::string::npos) << "'" << keyword << "' not in: " << line;
  }
  EXPECT_EQ(error_lines, 1) << r.output;
  EXPECT_EQ(count(r.output, "error"), 1) << r.output;
  if (expected_exit == 1) {
    EXPECT_EQ(lines(r.output).size(), 1u) << r.output;
  }
}

nlohmann::json parse_json(const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    ADD_FAILURE() << "not JSON (" << e.what() << "):\n" << text;
    return nlohmann::json::object();
  }
}

/// The JSON object in an output that also has error lines (from stderr):
/// from the first line starting with '{' to the last '}'.
nlohmann::json json_part(const std::string& output) {
  std::size_t start = output.rfind('{', 0) == 0 ? 0 : output.find("\n{");
  const std::size_t end = output.rfind('}');
  if (start == std::string::npos || end == std::string::npos) {
    ADD_FAILURE() << "no JSON in:\n" << output;
    return nlohmann::json::object();
  }
  if (output[start] == '\n') ++start;
  return parse_json(output.substr(start, end + 1 - start));
}

const char* const kKeys[] = {"vertices",   "edges",      "faces",   "euler_characteristic",
                             "components", "boundaries", "genus",   "admits_pants_decomposition",
                             "cycles",     "pants",      "problems"};

void expect_keys(const nlohmann::json& j) {
  ASSERT_TRUE(j.is_object()) << j.dump();
  for (const char* k : kKeys) EXPECT_TRUE(j.contains(k)) << "no key " << k << " in " << j.dump();
}

TEST(InfoCli, UnreadableFilesExitWith1) {
  const fs::path dir = scratch_dir("unreadable");
  expect_info_error(dir / "missing.off", 1, "cannot open");
  write_text(dir / "empty.off", "");
  expect_info_error(dir / "empty.off", 1, "empty file");
  write_text(dir / "truncated.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n");
  expect_info_error(dir / "truncated.off", 1, "truncated");
  write_text(dir / "truncated_face.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1");
  expect_info_error(dir / "truncated_face.off", 1, "truncated");
  write_text(dir / "mesh.xyz", "hello world\nthis is not a mesh\n");
  expect_info_error(dir / "mesh.xyz", 1, "unknown mesh format");
  std::vector<Face> faces = kTetraFaces;
  faces[3] = {1, 2, 7};
  write_text(dir / "range.off", off_text(kTetraPoints, faces));
  expect_info_error(dir / "range.off", 1, "out of range");
  expect_info_error(dir, 1, "directory");
}

TEST(InfoCli, UnusableMeshesExitWith2) {
  const fs::path dir = scratch_dir("unusable");
  {
    std::vector<Point> pts = kTetraPoints;
    pts[1][1] = std::nan("");
    write_text(dir / "nan.off", off_text(pts, kTetraFaces));
    expect_info_error(dir / "nan.off", 2, "NaN");
  }
  {
    const std::vector<Point> pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
    write_text(dir / "edge.off", off_text(pts, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}));
    expect_info_error(dir / "edge.off", 2, "non-manifold edge");
  }
  {
    // Two tetrahedra sharing only vertex 3.
    std::vector<Point> pts = kTetraPoints;
    for (int k = 1; k < 4; ++k)
      pts.push_back({kTetraPoints[k][0], kTetraPoints[k][1], kTetraPoints[k][2] + 1});
    std::vector<Face> faces = kTetraFaces;
    for (const Face& f : kTetraFaces) {
      Face g;
      for (auto v : f) g.push_back(v == 0 ? 3 : v + 3);
      faces.push_back(g);
    }
    write_text(dir / "vertex.off", off_text(pts, faces));
    expect_info_error(dir / "vertex.off", 2, "non-manifold vertex");
  }
  write_text(dir / "moebius.off", moebius_off());
  expect_info_error(dir / "moebius.off", 2, "non-orientable");
  write_text(dir / "two.off", two_components_off());
  expect_info_error(dir / "two.off", 2, "components");
  {
    std::vector<Face> faces = kTetraFaces;
    faces.push_back({2, 3, 2});
    write_text(dir / "repeated.off", off_text(kTetraPoints, faces));
    expect_info_error(dir / "repeated.off", 2, "vertex 2 twice");
  }
  {
    std::vector<Face> faces = kTetraFaces;
    faces[1] = {0, 3, 1};
    write_text(dir / "flipped.off", off_text(kTetraPoints, faces));
    expect_info_error(dir / "flipped.off", 2, "not consistently oriented");
  }
  write_text(dir / "nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  expect_info_error(dir / "nofaces.off", 2, "empty");
}

TEST(InfoCli, OtherFormatsAreRead) {
  const fs::path dir = scratch_dir("formats");
  write_text(dir / "tetra.obj",
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const CommandResult r = run_cli("info --json '" + (dir / "tetra.obj").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = parse_json(r.output);
  EXPECT_EQ(j.value("vertices", -1), 4);
  EXPECT_EQ(j.value("genus", -1), 0);
}

TEST(InfoCli, ReorientTurnsExit2Into0) {
  const fs::path dir = scratch_dir("reorient");
  std::vector<Face> faces = kTetraFaces;
  faces[1] = {0, 3, 1};
  const fs::path f = dir / "flipped.off";
  write_text(f, off_text(kTetraPoints, faces));
  EXPECT_EQ(run_cli("info '" + f.string() + "'").exit_code, 2);
  const CommandResult r = run_cli("info --reorient '" + f.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("flipped 1 faces"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("error"), std::string::npos) << r.output;
}

// A flat square of 2 x 2 unit cells (3 x 3 points), as quads or split into
// two triangles each, all counter-clockwise.
std::vector<Point> square_points() {
  std::vector<Point> pts;
  for (int j = 0; j <= 2; ++j)
    for (int i = 0; i <= 2; ++i) pts.push_back({double(i), double(j), 0});
  return pts;
}
std::vector<Face> square_faces(bool triangles) {
  std::vector<Face> faces;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const std::int64_t a = j * 3 + i;
      if (triangles) {
        faces.push_back({a, a + 1, a + 4});
        faces.push_back({a, a + 4, a + 3});
      } else {
        faces.push_back({a, a + 1, a + 4, a + 3});
      }
    }
  return faces;
}

TEST(InfoCli, ReorientOpenMesh) {
  // The square split into 8 triangles, one of them flipped.
  const std::vector<Point> pts = square_points();
  std::vector<Face> faces = square_faces(/*triangles=*/true);
  std::swap(faces[2][1], faces[2][2]);
  const fs::path f = scratch_dir("reorient_open") / "square.off";
  write_text(f, off_text(pts, faces));
  expect_info_error(f, 2, "not consistently oriented");
  const CommandResult r = run_cli("info --json --reorient '" + f.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = json_part(r.output);
  EXPECT_EQ(j["faces"], 8);
  EXPECT_EQ(j["boundaries"], 1);
  EXPECT_TRUE(j["problems"].empty()) << j["problems"].dump();
}

TEST(InfoCli, GeneratedGenus3Json) {
  const fs::path dir = scratch_dir("genus3");
  const fs::path f = dir / "g3.off";
  const CommandResult gen =
      run_cli("generate --genus 3 --vertices 2000 --out '" + f.string() + "'");
  ASSERT_EQ(gen.exit_code, 0) << gen.output;
  ASSERT_TRUE(fs::exists(f));
  const auto soup = tailor::io::read_mesh(f.string());

  const CommandResult r = run_cli("info --json '" + f.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = parse_json(r.output);  // nothing but JSON on a usable mesh
  expect_keys(j);
  EXPECT_EQ(j["vertices"], soup.points.size());
  EXPECT_EQ(j["faces"], soup.n_faces());
  EXPECT_NEAR(j["vertices"].get<double>(), 2000, 200);
  EXPECT_EQ(2 * j["edges"].get<int>(), 3 * j["faces"].get<int>());
  EXPECT_EQ(j["euler_characteristic"], -4);
  EXPECT_EQ(j["vertices"].get<int>() - j["edges"].get<int>() + j["faces"].get<int>(), -4);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["boundaries"], 0);
  EXPECT_EQ(j["genus"], 3);
  EXPECT_EQ(j["admits_pants_decomposition"], true);
  EXPECT_EQ(j["cycles"], 6);
  EXPECT_EQ(j["pants"], 4);
  EXPECT_TRUE(j["problems"].is_array());
  EXPECT_TRUE(j["problems"].empty()) << j["problems"].dump();
  EXPECT_EQ(j.value("usable", false), true);
  EXPECT_EQ(j.value("readable", false), true);
  EXPECT_FALSE(j.contains("why_no_decomposition"));

  // The text report says the same.
  const CommandResult t = run_cli("info '" + f.string() + "'");
  EXPECT_EQ(t.exit_code, 0) << t.output;
  EXPECT_NE(t.output.find("genus:       3"), std::string::npos) << t.output;
  EXPECT_NE(t.output.find("euler char.: -4"), std::string::npos) << t.output;
  EXPECT_NE(t.output.find("pants decomposition: yes, 6 cycles, 4 pants"), std::string::npos)
      << t.output;
  EXPECT_EQ(t.output.find("error"), std::string::npos) << t.output;
}

TEST(InfoCli, SphereJsonHasNoDecomposition) {
  const fs::path dir = scratch_dir("sphere");
  const fs::path f = dir / "octa.off";
  write_text(f, off_text(kOctaPoints, kOctaFaces));
  const CommandResult r = run_cli("info --json '" + f.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = parse_json(r.output);
  expect_keys(j);
  EXPECT_EQ(j["vertices"], 6);
  EXPECT_EQ(j["edges"], 12);
  EXPECT_EQ(j["faces"], 8);
  EXPECT_EQ(j["euler_characteristic"], 2);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_EQ(j["boundaries"], 0);
  EXPECT_EQ(j["admits_pants_decomposition"], false);
  EXPECT_TRUE(j["cycles"].is_null()) << j.dump();
  EXPECT_TRUE(j["pants"].is_null()) << j.dump();
  EXPECT_TRUE(j["problems"].empty());
  ASSERT_TRUE(j.contains("why_no_decomposition"));
  EXPECT_NE(j["why_no_decomposition"].get<std::string>().find("sphere"), std::string::npos);
  EXPECT_EQ(j.value("surface_type", ""), "sphere");

  const CommandResult t = run_cli("info '" + f.string() + "'");
  EXPECT_EQ(t.exit_code, 0) << t.output;
  EXPECT_NE(t.output.find("pants decomposition: none"), std::string::npos) << t.output;
}

TEST(InfoCli, BoundaryReportInJsonAndText) {
  // The square of 2 x 2 quads: one boundary loop of 8 edges, length 8.
  const std::vector<Point> pts = square_points();
  const std::vector<Face> faces = square_faces(/*triangles=*/false);
  const fs::path f = scratch_dir("boundary") / "square.off";
  write_text(f, off_text(pts, faces));
  const CommandResult r = run_cli("info --json '" + f.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = parse_json(r.output);
  EXPECT_EQ(j["faces"], 8);
  EXPECT_EQ(j["boundaries"], 1);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_EQ(j["boundary_sizes"], nlohmann::json::array({8}));
  ASSERT_EQ(j["boundary_lengths"].size(), 1u);
  EXPECT_NEAR(j["boundary_lengths"][0].get<double>(), 8.0, 1e-12);
  EXPECT_EQ(j.value("surface_type", ""), "disk");
  const CommandResult t = run_cli("info '" + f.string() + "'");
  EXPECT_NE(t.output.find("boundaries:  1 (edges per loop: 8)"), std::string::npos) << t.output;
}

TEST(InfoCli, UnusableJsonReport) {
  const fs::path dir = scratch_dir("unusable_json");
  const fs::path f = dir / "moebius.off";
  write_text(f, moebius_off());
  const CommandResult r = run_cli("info --json '" + f.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  const nlohmann::json j = json_part(r.output);
  expect_keys(j);
  EXPECT_EQ(j.value("usable", true), false);
  EXPECT_EQ(j.value("readable", false), true);
  EXPECT_EQ(j["vertices"], 16);
  EXPECT_EQ(j["faces"], 16);
  for (const char* k : {"edges", "euler_characteristic", "genus", "boundaries", "cycles", "pants"})
    EXPECT_TRUE(j[k].is_null()) << k << ": " << j.dump();
  EXPECT_EQ(j["admits_pants_decomposition"], false);
  ASSERT_EQ(j["problems"].size(), 1u) << j.dump();
  EXPECT_NE(j["problems"][0].get<std::string>().find("non-orientable"), std::string::npos);
}

TEST(InfoCli, UnreadableJsonReport) {
  const fs::path f = scratch_dir("unreadable_json") / "missing.off";
  const CommandResult r = run_cli("info --json '" + f.string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const nlohmann::json j = json_part(r.output);
  EXPECT_EQ(j.value("readable", true), false);
  ASSERT_TRUE(j.contains("problems"));
  ASSERT_EQ(j["problems"].size(), 1u);
  EXPECT_NE(j["problems"][0].get<std::string>().find("cannot open"), std::string::npos);
}

TEST(InfoCli, LargestComponentTurnsExit2Into0) {
  const fs::path f = scratch_dir("largest") / "two.off";
  write_text(f, two_components_off());
  {
    const CommandResult r = run_cli("info --json '" + f.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    const nlohmann::json j = json_part(r.output);
    EXPECT_EQ(j["components"], 2);
    EXPECT_EQ(j["faces"], 12);
  }
  const CommandResult r = run_cli("info --json --largest-component '" + f.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = parse_json(r.output);
  expect_keys(j);
  EXPECT_EQ(j["components"], 2);  // of the input
  EXPECT_EQ(j["faces"], 8);       // the octahedron was kept
  EXPECT_EQ(j["vertices"], 6);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_TRUE(j["problems"].empty());
  bool found = false;
  for (const auto& w : j["warnings"])
    found |= w.get<std::string>().find("largest") != std::string::npos;
  EXPECT_TRUE(found) << j["warnings"].dump();

  const CommandResult t = run_cli("info --largest-component '" + f.string() + "'");
  EXPECT_EQ(t.exit_code, 0) << t.output;
  EXPECT_NE(t.output.find("warning: "), std::string::npos) << t.output;
}

TEST(InfoCli, UsageErrors) {
  EXPECT_EQ(run_cli("info").exit_code, 1);
  EXPECT_EQ(run_cli("info --no-such-flag x.off").exit_code, 1);
}

}  // namespace
