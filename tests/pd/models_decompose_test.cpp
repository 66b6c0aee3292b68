// Decomposes every model of ../shared/models that admits a pants
// decomposition and validates the result independently (skipped when the
// folder is absent).
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "criteria/builtin.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/initial_decomposition.h"
#include "framework/pd/validate.h"
#include "framework/topology/topology.h"
#include "test_support.h"

namespace tailor::pd {
namespace {

struct ManifestRow {
  std::string file;
  int genus = 0, boundaries = 0;
};

std::vector<ManifestRow> read_manifest(const std::filesystem::path& dir) {
  std::ifstream in(dir / "MANIFEST.tsv");
  std::string line;
  std::getline(in, line);  // header
  std::vector<ManifestRow> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, '\t')) cols.push_back(c);
    if (cols.size() < 7) continue;
    rows.push_back({cols[0], std::stoi(cols[5]), std::stoi(cols[6])});
  }
  return rows;
}

TEST(ModelsDecompose, EveryModelThatAdmitsADecomposition) {
  const auto dir = testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  int decomposed = 0;
  for (const ManifestRow& row : read_manifest(*dir)) {
    SCOPED_TRACE(row.file);
    const mesh::TriangleMesh m = mesh::load_mesh((*dir / row.file).string());
    const topology::Topology t = topology::compute_topology(m);
    ASSERT_EQ(t.type.genus, row.genus);
    ASSERT_EQ(t.type.boundaries, row.boundaries);
    if (!t.type.admits_pants_decomposition()) continue;
    criteria::LengthCriterion length;
    const Decomposition dec = initial_decomposition(m, length);
    const ValidationReport r = validate_decomposition(
        mesh::TriangleMesh(dec.positions.to_vector(), dec.triangles.to_vector()), dec.cycles,
        &dec.pants);
    EXPECT_TRUE(r.valid) << r.reason;
    EXPECT_EQ(r.n_patches, t.type.n_pants());
    ++decomposed;
  }
  EXPECT_GE(decomposed, 30);
}

}  // namespace
}  // namespace tailor::pd
