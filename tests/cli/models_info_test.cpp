// Tests that every model in ../shared/models has the genus and boundaries of MANIFEST.tsv.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "framework/core/error.h"
#include "framework/io/read_mesh.h"
#include "framework/mesh/mesh_check.h"
#include "framework/topology/topology.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

struct ManifestEntry {
  std::string file;
  std::int64_t vertices = 0, faces = 0;
  int genus = 0, boundaries = 0;
};

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, '\t')) out.push_back(cell);
  return out;
}

/// Parses MANIFEST.tsv by its header's column names.
std::vector<ManifestEntry> read_manifest(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<ManifestEntry> out;
  if (!std::getline(in, line)) {
    ADD_FAILURE() << "empty manifest " << path;
    return out;
  }
  std::map<std::string, std::size_t> col;
  const auto header = split_tabs(line);
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* name : {"file", "vertices", "faces", "genus", "boundaries"})
    if (!col.count(name)) {
      ADD_FAILURE() << "manifest has no column " << name;
      return out;
    }
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto cells = split_tabs(line);
    if (cells.size() < header.size() - 1) {
      ADD_FAILURE() << "short manifest line: " << line;
      continue;
    }
    ManifestEntry e;
    e.file = cells[col["file"]];
    e.vertices = std::stoll(cells[col["vertices"]]);
    e.faces = std::stoll(cells[col["faces"]]);
    e.genus = std::stoi(cells[col["genus"]]);
    e.boundaries = std::stoi(cells[col["boundaries"]]);
    out.push_back(e);
  }
  return out;
}

TEST(ModelsInfo, EveryModelMatchesTheManifest) {
  const auto dir = tailor::testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  const auto manifest = read_manifest(*dir / "MANIFEST.tsv");
  ASSERT_GE(manifest.size(), 10u);
  std::size_t checked = 0;
  for (const ManifestEntry& e : manifest) {
    SCOPED_TRACE(e.file);
    const fs::path path = *dir / e.file;
    if (!fs::exists(path)) {
      ADD_FAILURE() << "missing " << path;
      continue;
    }
    tailor::mesh::PolygonSoup soup;
    try {
      soup = tailor::io::read_mesh(path.string());
    } catch (const tailor::ReadError& ex) {
      ADD_FAILURE() << ex.what();
      continue;
    }
    EXPECT_EQ(static_cast<std::int64_t>(soup.points.size()), e.vertices);
    const auto check = tailor::mesh::check_mesh(soup);
    if (!check.ok()) {
      ADD_FAILURE() << check.first_error();
      continue;
    }
    EXPECT_EQ(check.components, 1);
    for (const auto& w : check.warnings) {
      // Only known harmless warnings: coincident-but-distinct vertices.
      EXPECT_EQ(w.kind, "duplicate_positions") << w.message;
    }
    const auto& mesh = *check.mesh;
    EXPECT_EQ(mesh.n_faces(), e.faces);
    const auto topo = tailor::topology::compute_topology(mesh);
    ++checked;
    EXPECT_EQ(topo.type.genus, e.genus);
    EXPECT_EQ(topo.type.boundaries, e.boundaries);
    EXPECT_EQ(topo.euler_characteristic, 2 - 2 * e.genus - e.boundaries);
    if (e.file == "elephant_holes.off") {
      bool dup = false;
      for (const auto& w : check.warnings) dup |= w.kind == "duplicate_positions";
      EXPECT_TRUE(dup) << "elephant_holes.off has coincident vertices";
    }
  }
  EXPECT_EQ(checked, manifest.size());
}

TEST(ModelsInfo, CliJsonAgreesWithManifest) {
  const auto dir = tailor::testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  std::map<std::string, ManifestEntry> by_file;
  for (const auto& e : read_manifest(*dir / "MANIFEST.tsv")) by_file[e.file] = e;
  for (const std::string file : {"elephant_holes.off", "double_torus_3holes.off", "3torus.off"}) {
    SCOPED_TRACE(file);
    ASSERT_TRUE(by_file.count(file));
    const ManifestEntry& e = by_file[file];
    const auto r = tailor::testing::run_cli("info --json '" + (*dir / file).string() + "'");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(r.output);
    } catch (const nlohmann::json::parse_error& ex) {
      ADD_FAILURE() << ex.what() << "\n" << r.output;
      continue;
    }
    EXPECT_EQ(j["genus"], e.genus);
    EXPECT_EQ(j["boundaries"], e.boundaries);
    EXPECT_EQ(j["vertices"], e.vertices);
    EXPECT_EQ(j["faces"], e.faces);
    EXPECT_EQ(j["components"], 1);
    EXPECT_EQ(j["euler_characteristic"], 2 - 2 * e.genus - e.boundaries);
    EXPECT_EQ(j["boundary_sizes"].size(), static_cast<std::size_t>(e.boundaries));
    EXPECT_EQ(j["admits_pants_decomposition"], true);
    EXPECT_EQ(j["cycles"], 3 * e.genus + e.boundaries - 3);
    EXPECT_EQ(j["pants"], 2 * e.genus + e.boundaries - 2);
    EXPECT_TRUE(j["problems"].empty()) << j["problems"].dump();
  }
}

}  // namespace
