// Tests of the writers: exact round trips through every format, PLY labels
// and colors, polylines, atomic replacement, failures, and distinct_color.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framework/io/atomic_file.h"
#include "framework/io/colors.h"
#include "framework/io/read_mesh.h"
#include "framework/io/write_mesh.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using tailor::mesh::Index;
using tailor::mesh::PolygonSoup;
using Triangles = std::vector<std::array<Index, 3>>;

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Files in dir whose name contains ".tmp." (left-over temporaries).
int temp_files(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) ++n;
  return n;
}

/// An octahedron with coordinates that need all 17 significant digits.
struct Mesh {
  std::vector<Eigen::Vector3d> positions;
  Triangles triangles;
};
Mesh awkward_octahedron() {
  Mesh m;
  const double a = 1.0 / 3.0, b = 0.1 + 0.2, c = 12345.678901234567, tiny = 4.9e-324;
  m.positions = {{a, 0, 0},     {-a, -0.0, 0}, {0, b, 1e-300},
                 {0, -b, tiny}, {0, 0, c},     {1e300, 0, -c}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                 {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

void expect_same(const Mesh& m, const PolygonSoup& s) {
  ASSERT_EQ(s.points.size(), m.positions.size());
  for (std::size_t v = 0; v < m.positions.size(); ++v)
    for (int k = 0; k < 3; ++k) {
      // Bitwise: -0.0 must stay -0.0, denormals exact.
      const double want = m.positions[v][k], got = s.points[v][k];
      EXPECT_EQ(std::memcmp(&want, &got, sizeof(double)), 0)
          << "vertex " << v << " axis " << k << ": " << want << " vs " << got;
    }
  ASSERT_EQ(s.n_faces(), m.triangles.size());
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    ASSERT_EQ(s.face_offsets[f + 1] - s.face_offsets[f], 3);
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(s.face_vertices[s.face_offsets[f] + k], m.triangles[f][k]) << "face " << f;
  }
}

TEST(IoWriteMesh, OffRoundTripIsExact) {
  const Mesh m = awkward_octahedron();
  const fs::path dir = tailor::testing::scratch_dir("w");
  tailor::io::write_off((dir / "m.off").string(), m.positions, m.triangles);
  expect_same(m, tailor::io::read_off((dir / "m.off").string()));
  EXPECT_EQ(temp_files(dir), 0);
}

TEST(IoWriteMesh, ObjRoundTripIsExact) {
  const Mesh m = awkward_octahedron();
  const fs::path dir = tailor::testing::scratch_dir("w");
  tailor::io::write_obj((dir / "m.obj").string(), m.positions, m.triangles);
  expect_same(m, tailor::io::read_obj((dir / "m.obj").string()));
}

TEST(IoWriteMesh, PlyBinaryAndAsciiRoundTripsAreExact) {
  const Mesh m = awkward_octahedron();
  const fs::path dir = tailor::testing::scratch_dir("w");
  tailor::io::write_ply((dir / "b.ply").string(), m.positions, m.triangles);
  expect_same(m, tailor::io::read_ply((dir / "b.ply").string()));
  tailor::io::write_ply((dir / "a.ply").string(), m.positions, m.triangles, nullptr, nullptr,
                        /*binary=*/false);
  expect_same(m, tailor::io::read_ply((dir / "a.ply").string()));
  EXPECT_NE(read_all(dir / "a.ply").find("format ascii 1.0\n"), std::string::npos);
  // Binary: header + 6 vertices * 24 bytes + 8 faces * 13 bytes.
  const std::string bin = read_all(dir / "b.ply");
  const std::size_t data = bin.find("end_header\n") + 11;
  EXPECT_EQ(bin.size() - data, 6u * 24 + 8u * 13);
}

TEST(IoWriteMesh, NanCoordinatesSurviveRoundTrips) {
  Mesh m = awkward_octahedron();
  m.positions[0].x() = std::numeric_limits<double>::quiet_NaN();
  m.positions[1].y() = std::numeric_limits<double>::infinity();
  const fs::path dir = tailor::testing::scratch_dir("w");
  tailor::io::write_off((dir / "n.off").string(), m.positions, m.triangles);
  tailor::io::write_ply((dir / "n.ply").string(), m.positions, m.triangles, nullptr, nullptr,
                        false);
  for (const char* name : {"n.off", "n.ply"}) {
    const PolygonSoup s = tailor::io::read_mesh((dir / name).string());
    EXPECT_TRUE(std::isnan(s.points[0][0])) << name;
    EXPECT_TRUE(std::isinf(s.points[1][1])) << name;
  }
}

TEST(IoWriteMesh, PlyLabelsAndColorsBinary) {
  const Mesh m = awkward_octahedron();
  std::vector<int> labels;
  std::vector<std::array<std::uint8_t, 3>> colors;
  for (int f = 0; f < 8; ++f) {
    labels.push_back(f % 3 - 1);
    colors.push_back(tailor::io::distinct_color(f));
  }
  const fs::path p = tailor::testing::scratch_dir("w") / "labels.ply";
  tailor::io::write_ply(p.string(), m.positions, m.triangles, &labels, &colors);
  const std::string bytes = read_all(p);
  EXPECT_NE(bytes.find("property int label\nproperty uchar red\nproperty uchar green\n"
                       "property uchar blue\nend_header\n"),
            std::string::npos);
  // Face records are 1 + 12 + 4 + 3 bytes after the 6 * 24 vertex bytes.
  const std::size_t faces = bytes.find("end_header\n") + 11 + 6 * 24;
  ASSERT_EQ(bytes.size(), faces + 8 * 20);
  for (int f = 0; f < 8; ++f) {
    const char* rec = bytes.data() + faces + 20 * f;
    EXPECT_EQ(rec[0], 3);
    std::int32_t idx[3], label;
    std::memcpy(idx, rec + 1, 12);
    std::memcpy(&label, rec + 13, 4);
    EXPECT_EQ(idx[2], m.triangles[f][2]);
    EXPECT_EQ(label, labels[f]);
    EXPECT_EQ(static_cast<std::uint8_t>(rec[17]), colors[f][0]);
    EXPECT_EQ(static_cast<std::uint8_t>(rec[19]), colors[f][2]);
  }
  // The reader skips the extra face properties.
  expect_same(m, tailor::io::read_ply(p.string()));
}

TEST(IoWriteMesh, PlyLabelsAndColorsAscii) {
  const Mesh m = awkward_octahedron();
  const std::vector<int> labels = {7, 7, 7, 7, -1, 2, 2, 2};
  const std::vector<std::array<std::uint8_t, 3>> colors(8, {10, 20, 30});
  const fs::path p = tailor::testing::scratch_dir("w") / "labels.ply";
  tailor::io::write_ply(p.string(), m.positions, m.triangles, &labels, &colors, false);
  const std::string text = read_all(p);
  EXPECT_NE(text.find("\n3 0 2 4 7 10 20 30\n"), std::string::npos);
  EXPECT_NE(text.find("\n3 2 0 5 -1 10 20 30\n"), std::string::npos);
  expect_same(m, tailor::io::read_ply(p.string()));
}

TEST(IoWriteMesh, PlyRejectsLabelCountMismatch) {
  const Mesh m = awkward_octahedron();
  const std::vector<int> labels(3, 0);
  const fs::path dir = tailor::testing::scratch_dir("w");
  EXPECT_THROW(tailor::io::write_ply((dir / "x.ply").string(), m.positions, m.triangles, &labels),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "x.ply"));
  EXPECT_EQ(temp_files(dir), 0);
}

TEST(IoWriteMesh, RejectsIndexOutOfRange) {
  const Mesh m = awkward_octahedron();
  const Triangles bad = {{0, 1, 6}};
  const fs::path dir = tailor::testing::scratch_dir("w");
  try {
    tailor::io::write_off((dir / "bad.off").string(), m.positions, bad);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write " + (dir / "bad.off").string()),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "bad.off"));
}

TEST(IoWriteMesh, PolylinesObjWritesUsedVerticesAndClosedLoops) {
  std::vector<Eigen::Vector3d> positions;
  for (int i = 0; i < 10; ++i) positions.emplace_back(i, 0.5 * i, -i);
  const std::vector<std::vector<Index>> loops = {{2, 5, 7}, {7, 8, 9, 3}};
  const fs::path p = tailor::testing::scratch_dir("w") / "loops.obj";
  tailor::io::write_polylines_obj(p.string(), positions, loops);
  const std::string text = read_all(p);
  std::istringstream in(text);
  std::vector<std::string> vertex_lines, line_lines;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v ", 0) == 0) vertex_lines.push_back(line);
    if (line.rfind("l ", 0) == 0) line_lines.push_back(line);
  }
  EXPECT_EQ(vertex_lines, (std::vector<std::string>{"v 2 1 -2", "v 5 2.5 -5", "v 7 3.5 -7",
                                                    "v 8 4 -8", "v 9 4.5 -9", "v 3 1.5 -3"}));
  EXPECT_EQ(line_lines, (std::vector<std::string>{"l 1 2 3 1", "l 3 4 5 6 3"}));
  // The vertices read back through the OBJ reader (which ignores `l`).
  const PolygonSoup s = tailor::io::read_obj(p.string());
  EXPECT_EQ(s.points.size(), 6u);
  EXPECT_EQ(s.n_faces(), 0u);
}

TEST(IoWriteMesh, PolylinesRejectBadLoops) {
  const std::vector<Eigen::Vector3d> positions(3, Eigen::Vector3d::Zero());
  const fs::path dir = tailor::testing::scratch_dir("w");
  EXPECT_THROW(tailor::io::write_polylines_obj((dir / "a.obj").string(), positions, {{0, 1, 3}}),
               std::runtime_error);
  EXPECT_THROW(tailor::io::write_polylines_obj((dir / "b.obj").string(), positions, {{}}),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "a.obj"));
  EXPECT_FALSE(fs::exists(dir / "b.obj"));
}

TEST(IoAtomicFile, WritesTextAndLeavesNoTemporary) {
  const fs::path dir = tailor::testing::scratch_dir("atomic");
  const std::string text = std::string("{\"a\": 1}\n") + '\0' + "binary tail";
  tailor::io::write_text_atomically((dir / "out.json").string(), text);
  EXPECT_EQ(read_all(dir / "out.json"), text);
  EXPECT_EQ(temp_files(dir), 0);
}

TEST(IoAtomicFile, ReplacesExistingFile) {
  const fs::path dir = tailor::testing::scratch_dir("atomic");
  tailor::testing::write_text(dir / "out.txt", "old content that is longer");
  tailor::io::write_text_atomically((dir / "out.txt").string(), "new");
  EXPECT_EQ(read_all(dir / "out.txt"), "new");
}

TEST(IoAtomicFile, FailingWriterKeepsOldFileAndRemovesTemporary) {
  const fs::path dir = tailor::testing::scratch_dir("atomic");
  tailor::testing::write_text(dir / "out.txt", "old");
  try {
    tailor::io::write_file_atomically((dir / "out.txt").string(), [](std::ostream& out) {
      out << "partial";
      throw std::runtime_error("disk on fire");
    });
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot write " + (dir / "out.txt").string() + ": disk on fire");
  }
  EXPECT_EQ(read_all(dir / "out.txt"), "old");
  EXPECT_EQ(temp_files(dir), 0);
}

TEST(IoAtomicFile, MissingDirectoryFails) {
  const fs::path p = tailor::testing::scratch_dir("atomic") / "no" / "such" / "dir" / "x.off";
  try {
    tailor::io::write_text_atomically(p.string(), "x");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("cannot write " + p.string() + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find("No such file or directory"), std::string::npos) << msg;
  }
}

TEST(IoColors, DeterministicDistinctAndGrayForUnlabeled) {
  EXPECT_EQ(tailor::io::distinct_color(5), tailor::io::distinct_color(5));
  EXPECT_EQ(tailor::io::distinct_color(-1), (std::array<std::uint8_t, 3>{128, 128, 128}));
  // The first 24 labels are pairwise clearly different.
  double closest = 1e9;
  std::set<std::array<std::uint8_t, 3>> seen;
  for (int a = 0; a < 24; ++a) {
    const auto ca = tailor::io::distinct_color(a);
    seen.insert(ca);
    for (int b = 0; b < a; ++b) {
      const auto cb = tailor::io::distinct_color(b);
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += std::pow(double(ca[k]) - double(cb[k]), 2);
      closest = std::min(closest, std::sqrt(d2));
    }
  }
  EXPECT_EQ(seen.size(), 24u);
  EXPECT_GT(closest, 30.0);
  // Consecutive labels differ a lot.
  for (int a = 0; a < 100; ++a) {
    const auto c0 = tailor::io::distinct_color(a), c1 = tailor::io::distinct_color(a + 1);
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += std::pow(double(c0[k]) - double(c1[k]), 2);
    EXPECT_GT(std::sqrt(d2), 80.0) << a;
  }
  // Large labels work too.
  EXPECT_NO_THROW(tailor::io::distinct_color(std::numeric_limits<int>::max()));
}

}  // namespace
