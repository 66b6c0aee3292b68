// Regression tests of issue 31 (hostile or careless inputs and tampered
// outputs): every refusal is one "error:" line with exit 1 or 2, never a
// crash. A map .h5 with a face index off the mesh (view used to SIGSEGV),
// short or negative; metrics.json with markup where numbers belong; a model
// named with HTML and "<!--<script>" (the page must stay inert and load);
// JSON nested 10^5 deep in every JSON input; JSON numbers that used to be
// truncated (4294967296 -> 0, 5.7 -> 5) in surgery, correspondence, suite and
// decomposition.json; model names with '|', HTML, tab and newline in the
// experiment summary.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

#include <cmath>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <nlohmann/json.hpp>

#include "apps/map_file_checks.h"
#include "apps/summary_text.h"
#include "framework/io/hdf5_file.h"
#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;
using apps::map_face_problem;
using apps::markdown_cell;
using apps::metrics_are_numeric;
using apps::tsv_escape;
using apps::tsv_unescape;

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// A refusal: the exit status, one "error:" line naming `fragment`.
void expect_refusal(const CommandResult& r, const std::string& fragment, int exit_code = -1) {
  if (exit_code >= 0)
    EXPECT_EQ(r.exit_code, exit_code) << r.output;
  else
    EXPECT_TRUE(r.exit_code == 1 || r.exit_code == 2) << r.exit_code << ": " << r.output;
  EXPECT_EQ(count(r.output, "error: "), 1) << r.output;
  EXPECT_NE(r.output.find(fragment), std::string::npos) << r.output;
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// A copy of the map file `src` at `dst` with one direction's face indices
// changed by `edit` (the readers check only the datasets and root attributes).
void copy_map_with(const fs::path& src, const fs::path& dst, const std::string& group,
                   const std::function<void(std::vector<std::int32_t>&)>& edit) {
  std::vector<std::int32_t> face[2];
  std::vector<double> bary[2], position[2];
  std::map<std::string, std::string> strings;
  std::map<std::string, std::int64_t> ints;
  const char* groups[2] = {"a_to_b", "b_to_a"};
  {
    const io::H5Reader in(src.string());
    for (const char* a : {"schema", "input_a", "input_b", "mesh_a", "mesh_b", "metrics_json"})
      strings[a] = in.attr_string("/", a);
    if (in.has_attr("/", "run_id")) strings["run_id"] = in.attr_string("/", "run_id");
    for (const char* a : {"schema_version", "vertices_a", "vertices_b", "faces_a", "faces_b"})
      ints[a] = in.attr_i64("/", a);
    for (int k = 0; k < 2; ++k) {
      std::size_t rows = 0, cols = 0;
      face[k] = in.read_i32(std::string(groups[k]) + "/face", &rows, &cols);
      bary[k] = in.read_f64(std::string(groups[k]) + "/barycentric", &rows, &cols);
      position[k] = in.read_f64(std::string(groups[k]) + "/position", &rows, &cols);
    }
  }
  io::H5Writer out(dst.string());
  for (const auto& [name, value] : strings) out.attr("/", name, value);
  for (const auto& [name, value] : ints) out.attr("/", name, value);
  for (int k = 0; k < 2; ++k) {
    if (group == groups[k]) edit(face[k]);
    out.group(groups[k]);
    out.write(std::string(groups[k]) + "/face", face[k]);
    out.write(std::string(groups[k]) + "/barycentric", bary[k], 3);
    out.write(std::string(groups[k]) + "/position", position[k], 3);
  }
  out.commit();
}

class HardeningMap : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per test process (ctest runs each test of the suite in its
    // own, in parallel): named by the gtest filter, which names the test.
    std::string name = "hardening_map_" + ::testing::GTEST_FLAG(filter);
    for (char& c : name)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
    dir_ = scratch_dir(name.substr(0, 120));
    const fs::path a = generated_surface_file(dir_, 2, 1500);
    const fs::path b = bent_surface_file(dir_, 2, 2000, 30, 0.1);
    const auto r =
        run_cli("map -q " + a.string() + " " + b.string() + " --out " + (dir_ / "m").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  // A copy of the map folder; returns it and the path of its map file.
  static std::pair<fs::path, fs::path> copy_folder(const std::string& name) {
    const fs::path copy = dir_ / name;
    fs::remove_all(copy);
    fs::copy(dir_ / "m", copy, fs::copy_options::recursive);
    const nlohmann::json metrics = read_json(copy / "metrics.json");
    return {copy, copy / metrics["files"]["map"].get<std::string>()};
  }
  static fs::path dir_;
};
fs::path HardeningMap::dir_;

TEST_F(HardeningMap, FaceIndicesOffTheMeshAreRefusedByEveryReader) {
  const fs::path original = dir_ / "m" / read_json(dir_ / "m" / "metrics.json")["files"]["map"];
  struct Case {
    std::string name, group, fragment;
    std::function<void(std::vector<std::int32_t>&)> edit;
  };
  const std::vector<Case> cases = {
      {"far", "a_to_b", "has face 1000000", [](auto& f) { f[0] = 1000000; }},
      {"negative", "a_to_b", "has face -7", [](auto& f) { f[3] = -7; }},
      {"short", "a_to_b", "values for", [](auto& f) { f.pop_back(); }},
      {"reverse", "b_to_a", "has face 2147483647",
       [](auto& f) { f.back() = std::numeric_limits<std::int32_t>::max(); }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const auto [folder, map_file] = copy_folder("tampered_" + c.name);
    copy_map_with(original, map_file, c.group, c.edit);
    const auto view = run_cli("view " + folder.string());
    expect_refusal(view, c.fragment, 1);
    EXPECT_NE(view.output.find(c.group + "/face"), std::string::npos) << view.output;
    EXPECT_FALSE(fs::exists(folder / "view.html"));
    const std::string direction = c.group == "a_to_b" ? "a-to-b" : "b-to-a";
    expect_refusal(run_cli(fmt::format("morph {} --frames 2 --direction {} --out {}",
                                       folder.string(), direction, (folder / "frames").string())),
                   c.fragment, 1);
    const auto validate = run_cli("validate " + folder.string());
    EXPECT_EQ(validate.exit_code, 1) << validate.output;
    EXPECT_NE(validate.output.find("invalid: "), std::string::npos) << validate.output;
  }
  // The untouched copy still works (-1, unmapped, is allowed by the check).
  const auto [folder, map_file] = copy_folder("untouched");
  copy_map_with(original, map_file, "a_to_b", [](auto&) {});
  EXPECT_EQ(run_cli("view -q " + folder.string()).exit_code, 0);
  EXPECT_EQ(map_face_problem({-1, 0, 4}, 5), "");
  EXPECT_EQ(map_face_problem({0, 5}, 5), "vertex 1 has face 5, outside -1..4");
}

// Overwrites value `index` of the double dataset `name` of an HDF5 file in place.
void poke_value(const fs::path& file, const std::string& name, std::size_t index, double value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t ds = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  const hid_t space = H5Dget_space(ds);
  std::vector<double> data(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  ASSERT_GE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), 0);
  ASSERT_LT(index, data.size());
  data[index] = value;
  ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), 0);
  H5Sclose(space);
  H5Dclose(ds);
  H5Fclose(f);
}

// Issue 31 item 10: NaN maps were accepted by view and morph. (Barycentric
// coordinates, read by morph's texture transfer only, are checked the same
// way: map_value_problem below.)
TEST_F(HardeningMap, NonFiniteMapValuesAreRefusedByViewAndMorph) {
  struct Case {
    std::string name, dataset, direction, fragment;
    std::size_t index;
    double value;
  };
  const std::vector<Case> cases = {
      {"nan_position", "a_to_b/position", "a-to-b", "a_to_b/position: vertex 2 has the value nan",
       7, std::numeric_limits<double>::quiet_NaN()},
      {"inf_position", "b_to_a/position", "b-to-a", "b_to_a/position: vertex 0 has the value inf",
       0, std::numeric_limits<double>::infinity()},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const auto [folder, map_file] = copy_folder("nonfinite_" + c.name);
    poke_value(map_file, c.dataset, c.index, c.value);
    expect_refusal(run_cli("view " + folder.string()), c.fragment, 1);
    expect_refusal(run_cli(fmt::format("morph {} --frames 2 --direction {} --out {}",
                                       folder.string(), c.direction, (folder / "frames").string())),
                   c.fragment, 1);
    EXPECT_FALSE(fs::exists(folder / "frames"));
  }
  EXPECT_EQ(apps::map_value_problem({0, 1, 2, std::nan(""), 0, 0}, {-1, 3}),
            "vertex 1 has the value nan (a map holds finite numbers)");
  EXPECT_EQ(apps::map_value_problem({std::nan(""), 1, 2, 0, 0, 0}, {-1, 3}), "")
      << "an unmapped vertex's barycentric coordinates are not used";
}

TEST_F(HardeningMap, MetricsThatAreNotNumbersAreRefused) {
  const auto [folder, map_file] = copy_folder("markup_metrics");
  nlohmann::json metrics = read_json(folder / "metrics.json");
  std::string why;
  EXPECT_TRUE(metrics_are_numeric(metrics, &why)) << why;
  metrics["a_to_b"]["metrics"]["flipped_triangles"] = "<img src=x onerror=alert(3)>";
  EXPECT_FALSE(metrics_are_numeric(metrics, &why));
  EXPECT_NE(why.find("'a_to_b.metrics.flipped_triangles' is not a number"), std::string::npos)
      << why;
  write_text(folder / "metrics.json", metrics.dump(1));
  expect_refusal(run_cli("view " + folder.string()), "flipped_triangles", 1);
  EXPECT_FALSE(fs::exists(folder / "view.html"));
  const auto v = run_cli("validate " + folder.string());
  EXPECT_EQ(v.exit_code, 1) << v.output;
  EXPECT_NE(v.output.find("invalid: " + (folder / "metrics.json").string() +
                          ": 'a_to_b.metrics.flipped_triangles' is not a number"),
            std::string::npos)
      << v.output;
  nlohmann::json other = read_json(dir_ / "m" / "metrics.json");
  other["b_to_a"]["round_trip_mean"] = {{"x", "y"}};
  EXPECT_FALSE(metrics_are_numeric(other, &why));
  EXPECT_NE(why.find("b_to_a.round_trip_mean.x"), std::string::npos) << why;
  other = read_json(dir_ / "m" / "metrics.json");
  other.erase("b_to_a");
  EXPECT_FALSE(metrics_are_numeric(other, &why));
}

// Records with a key missing or of the wrong type (morph used to abort on a
// missing name, view and morph to exit 3 on "files": 5).
TEST_F(HardeningMap, MalformedMetricsAreOneLine) {
  const std::vector<std::pair<std::string, std::function<void(nlohmann::json&)>>> edits = {
      {"the name is missing", [](auto& m) { m["surfaces"]["a"].erase("name"); }},
      {"malformed", [](auto& m) { m["files"] = 5; }},
      {"input_vertices must be an integer",
       [](auto& m) { m["surfaces"]["a"]["input_vertices"] = 5.7; }}};
  int k = 0;
  for (const auto& [fragment, edit] : edits) {
    SCOPED_TRACE(fragment);
    const auto [folder, map_file] = copy_folder(fmt::format("malformed_{}", k++));
    nlohmann::json metrics = read_json(folder / "metrics.json");
    edit(metrics);
    write_text(folder / "metrics.json", metrics.dump(1));
    const auto r = run_cli(
        fmt::format("morph {} --frames 2 --out {}", folder.string(), (folder / "frames").string()));
    expect_refusal(r, fragment);
    if (fragment == "malformed") expect_refusal(run_cli("view " + folder.string()), fragment, 1);
  }
}

bool browser_available() {
  const fs::path viewer = fs::path(TAILOR_BUILD_DIR) / "viewer";
  return fs::exists("/usr/bin/chromium") && fs::exists(viewer / "check.mjs") &&
         run_shell("node --version").exit_code == 0;
}

TEST(HardeningCli, TextFromFilesCannotChangeTheViewerPage) {
  const fs::path dir = scratch_dir("hardening_page");
  const fs::path plain = generated_surface_file(dir, 2, 1500);
  const std::string name = "x<img src=x onerror=window.pwned=1>y<!--<script>z";
  const fs::path model = dir / (name + ".off");
  fs::copy_file(plain, model);
  ASSERT_EQ(run_cli("decompose -q " + quoted(model) + " --out " + (dir / "d").string()).exit_code,
            0);
  // A consistent-style surface name cannot hold '/', a decomposition's
  // recorded input can: "</script>" there must not end the data either.
  ASSERT_EQ(run_cli("view -q " + (dir / "d").string()).exit_code, 0);
  std::ifstream in(dir / "d" / "view.html");
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(page.find("<img src=x"), std::string::npos);
  EXPECT_EQ(page.find("<!--<script>"), std::string::npos);
  EXPECT_NE(page.find("x\\u003cimg src=x onerror=window.pwned=1\\u003ey\\u003c!--\\u003cscript"),
            std::string::npos);
  if (!browser_available()) GTEST_SKIP() << "chromium or the built viewer is missing";
  const auto r = run_shell(
      fmt::format("node {} {}", (fs::path(TAILOR_BUILD_DIR) / "viewer" / "check.mjs").string(),
                  (dir / "d" / "view.html").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json c = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_TRUE(c["errors"].empty()) << c["errors"].dump();
  EXPECT_EQ(c["pants"], 2) << "the page initialised";
  EXPECT_NE(c["title"].get<std::string>().find(name), std::string::npos) << "shown as text";
  EXPECT_EQ(c["foreign_elements"], 0) << "no markup from the name";
}

TEST(HardeningCli, DeeplyNestedJsonIsOneLineEverywhere) {
  const fs::path dir = scratch_dir("hardening_deep");
  const fs::path m = generated_surface_file(dir, 2, 1500);
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  std::string deep_object;
  for (int i = 0; i < 100000; ++i) deep_object += "{\"a\":";
  deep_object += "1" + std::string(100000, '}');
  write_text(dir / "deep.json", deep);
  write_text(dir / "deep_object.json", deep_object);
  ASSERT_EQ(run_cli("decompose -q " + m.string() + " --out " + (dir / "d").string()).exit_code, 0);
  // A decomposition.json that deep (view and validate read it).
  fs::copy(dir / "d", dir / "deep_d", fs::copy_options::recursive);
  fs::remove(dir / "deep_d" / "trajectory.h5");
  write_text(dir / "deep_d" / "decomposition.json", deep_object);
  for (const std::string file : {"deep.json", "deep_object.json"}) {
    SCOPED_TRACE(file);
    const std::string f = (dir / file).string();
    expect_refusal(run_cli("decompose -q " + m.string() + " --out " + (dir / "o").string() +
                           " --criterion-config " + f),
                   "nested deeper than 256 levels", 1);
    expect_refusal(run_cli("decompose -q " + m.string() + " --out " + (dir / "o").string() +
                           " --surgery " + f),
                   "nested deeper than 256 levels", 1);
    expect_refusal(run_cli("experiment -q " + f + " --out " + (dir / "e").string() + " --dry-run"),
                   "nested deeper than 256 levels", 1);
    expect_refusal(run_cli("consistent -q " + m.string() + " " + m.string() + " --out " +
                           (dir / "c").string() + " --correspondence " + f),
                   "nested deeper than 256 levels", 1);
  }
  expect_refusal(run_cli("view " + (dir / "deep_d").string()), "nested deeper", 1);
  const auto v = run_cli("validate " + (dir / "deep_d").string());
  EXPECT_EQ(v.exit_code, 1) << v.output;
  EXPECT_NE(v.output.find("nested deeper"), std::string::npos) << v.output;
}

TEST(HardeningCli, JsonNumbersAreNeverTruncated) {
  const fs::path dir = scratch_dir("hardening_numbers");
  const fs::path m = generated_surface_file(dir, 2, 1500);
  const fs::path b = bent_surface_file(dir, 2, 1500, 20, 0);
  struct Case {
    std::string file, text, command, fragment;
  };
  const std::string decompose =
      "decompose -q " + m.string() + " --out " + (dir / "o").string() + " --surgery ";
  const std::string consistent = "consistent -q " + m.string() + " " + b.string() + " --out " +
                                 (dir / "c").string() + " --correspondence ";
  const std::string experiment = "experiment -q --dry-run --out " + (dir / "e").string() + " ";
  const std::vector<Case> cases = {
      {"s1.json", R"({"points": [4294967296, 10], "pairs": [[0, 1]]})", decompose,
       "surgery point 0: a vertex id must be an integer in 0..2147483647, got 4294967296"},
      {"s2.json", R"({"points": [{"vertex": 5.7}, 10], "pairs": [[0, 1]]})", decompose,
       "\"vertex\" must be an integer in 0..2147483647, got 5.7"},
      {"s3.json", R"({"points": [3, 10], "pairs": [[0, 4294967297]]})", decompose,
       "surgery: pair 0 must be an integer"},
      {"c1.json", R"({"landmarks": [[1, 2, 5.7], [1, 2, 3]]})", consistent,
       "landmark 2 of surface 0: a vertex id must be an integer"},
      {"c2.json", R"({"pairing": [[0, 1.5]], "surfaces": [{"cut_loops": []}, {"cut_loops": []}]})",
       consistent, "pairing step 0 must be an integer"},
      {"c3.json", R"({"surfaces": [{"cut_loops": [[1, 2, 4294967296]]}, {"cut_loops": []}]})",
       consistent, "surface 0 cut_loops[0][2] must be an integer in 0..2147483647, got 4294967296"},
      {"c4.json", R"({"surfaces": [{"cut_loops": [[1, 2, 3]], "boundary_loops": [[0.5]]}]})",
       consistent, "surface 0 boundary_loops[0][0]"},
      {"e1.json", R"({"models": [{"generate": {"genus": 4294967299, "vertices": 1000}}]})",
       experiment, "'genus' must be an integer in 0..2147483647, got 4294967299"},
      {"e2.json", R"({"models": ["m.off"], "threads": 4294967297})", experiment,
       "'threads' must be an integer in 0..2147483647, got 4294967297"},
      {"e3.json", R"({"models": ["m.off"], "repeats": 2.5})", experiment,
       "'repeats' must be an integer in 1..1000, got 2.5"},
      {"e4.json", R"({"models": ["m.off"], "grid": {"max_steps": [4294967297]}})", experiment,
       "'max_steps' values must be an integer in 0..2147483647, got 4294967297"},
      {"e5.json", R"({"models": ["m.off"], "jobs": [{"max_steps": 5.5}]})", experiment,
       "'max_steps' values must be an integer"},
      {"e6.json", R"({"models": ["m.off"], "name": 5})", experiment, "'name' is a string, got 5"},
  };
  fs::copy_file(m, dir / "m.off");
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    write_text(dir / c.file, c.text);
    expect_refusal(run_cli(c.command + (dir / c.file).string()), c.fragment, 2);
  }
  EXPECT_FALSE(fs::exists(dir / "o" / "decomposition.json"));
  EXPECT_FALSE(fs::exists(dir / "c" / "consistent.json"));
  // decomposition.json: validate and view refuse a cycle vertex 5.7 or 2^32.
  ASSERT_EQ(run_cli("decompose -q " + m.string() + " --out " + (dir / "d").string()).exit_code, 0);
  for (const std::string value : {"4294967296", "5.7"}) {
    SCOPED_TRACE(value);
    const fs::path copy = dir / ("d_" + value);
    fs::copy(dir / "d", copy, fs::copy_options::recursive);
    fs::remove(copy / "trajectory.h5");
    nlohmann::json j = read_json(copy / "decomposition.json");
    j.erase("trajectory");
    j["cycles"][0][0] = nlohmann::json::parse(value);
    write_text(copy / "decomposition.json", j.dump());
    const auto v = run_cli("validate " + copy.string());
    EXPECT_EQ(v.exit_code, 1) << v.output;
    EXPECT_NE(v.output.find("cycles[0][0] must be an integer"), std::string::npos) << v.output;
    expect_refusal(run_cli("view " + copy.string()), "cycles[0][0] must be an integer", 1);
  }
}

TEST(HardeningCli, SummaryEscapesModelNames) {
  EXPECT_EQ(tsv_unescape(tsv_escape("a\tb\nc\\t\rd")), "a\tb\nc\\t\rd");
  EXPECT_EQ(tsv_escape("a\tb\nc\\"), "a\\tb\\nc\\\\");
  EXPECT_EQ(markdown_cell("a|b<i>&\tc\nd"), "a\\|b&lt;i&gt;&amp; c d");
  const fs::path dir = scratch_dir("hardening_summary");
  const fs::path plain = generated_surface_file(dir, 2, 1500);
  const std::string name = "a|b<i>c\td\ne";
  fs::create_directories(dir / "models");
  fs::copy_file(plain, dir / "models" / (name + ".off"));
  write_text(dir / "suite.json",
             R"({"models": ["models"], "grid": {"search": ["none"]}, "threads": 1})");
  const fs::path out = dir / "out";
  const auto r = run_cli("experiment -q " + (dir / "suite.json").string() + " --out " +
                         out.string() + " --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream tsv(out / "summary.tsv");
  std::vector<std::string> lines;
  for (std::string line; std::getline(tsv, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 2u) << "a header and one row";
  EXPECT_EQ(count(lines[0], "\t"), count(lines[1], "\t"));
  const auto rows = read_tsv(out / "summary.tsv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(tsv_unescape(rows[0].at("model")), name + ".off");
  std::ifstream md_in(out / "summary.md");
  const std::string md((std::istreambuf_iterator<char>(md_in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(md.find("<i>"), std::string::npos) << md;
  EXPECT_NE(md.find("a\\|b&lt;i&gt;c d e.off"), std::string::npos) << md;
  // Every table line has as many unescaped '|' as the header.
  std::istringstream md_lines(md);
  int header_bars = -1;
  for (std::string line; std::getline(md_lines, line);) {
    if (line.empty() || line[0] != '|') continue;
    const int bars = count(line, "|") - count(line, "\\|");
    if (header_bars < 0) header_bars = bars;
    EXPECT_EQ(bars, header_bars) << line;
  }
}

}  // namespace
}  // namespace tailor::testing
