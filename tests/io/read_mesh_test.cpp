// Tests of read_mesh: dispatch by (case-insensitive) extension, content
// sniffing for other extensions, and the unknown-format / missing-file errors.
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framework/core/error.h"
#include "framework/io/read_mesh.h"
#include "framework/io/write_mesh.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using tailor::mesh::PolygonSoup;

const std::string kOff = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
const std::string kObj = "# tri\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
const std::string kPly =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
const std::string kStl =
    "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
    "endloop\nendfacet\nendsolid t\n";

std::string binary_stl_triangle() {
  std::string out = "solid looks like ascii but is binary";
  out.resize(80, ' ');
  const std::uint32_t n = 1;
  out.append(reinterpret_cast<const char*>(&n), 4);
  const float data[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  out.append(reinterpret_cast<const char*>(data), sizeof data);
  out.append(2, '\0');
  return out;
}

void check_triangle(const PolygonSoup& s) {
  ASSERT_EQ(s.points.size(), 3u);
  ASSERT_EQ(s.n_faces(), 1u);
  EXPECT_EQ(s.points[1], (std::array<double, 3>{1, 0, 0}));
  EXPECT_EQ(s.points[2], (std::array<double, 3>{0, 1, 0}));
  EXPECT_EQ(s.face_vertices, (std::vector<std::int64_t>{0, 1, 2}));
}

TEST(IoReadMesh, DispatchesByExtensionCaseInsensitively) {
  const fs::path dir = tailor::testing::scratch_dir("dispatch");
  const std::vector<std::pair<std::string, std::string>> files = {
      {"a.off", kOff}, {"b.OFF", kOff}, {"c.obj", kObj}, {"d.Obj", kObj},
      {"e.ply", kPly}, {"f.PLY", kPly}, {"g.stl", kStl}, {"h.StL", binary_stl_triangle()}};
  for (const auto& [name, text] : files) {
    SCOPED_TRACE(name);
    tailor::testing::write_text(dir / name, text);
    const PolygonSoup s = tailor::io::read_mesh((dir / name).string());
    check_triangle(s);
    EXPECT_EQ(s.source, (dir / name).string());
  }
}

TEST(IoReadMesh, SniffsContentForOtherExtensions) {
  const fs::path dir = tailor::testing::scratch_dir("sniff");
  const std::vector<std::pair<std::string, std::string>> files = {
      {"off.mesh", "# comment first\n" + kOff},
      {"coff.txt", "COFF 3 1 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n"},
      {"obj.dat", kObj},
      {"ply", kPly},
      {"ascii_stl.model", kStl},
      {"binary_stl.bin", binary_stl_triangle()}};
  for (const auto& [name, text] : files) {
    SCOPED_TRACE(name);
    tailor::testing::write_text(dir / name, text);
    check_triangle(tailor::io::read_mesh((dir / name).string()));
  }
}

TEST(IoReadMesh, ExtensionWinsOverContent) {
  // An OFF file named .ply is read as PLY and reported as a bad PLY header.
  const fs::path p = tailor::testing::scratch_dir("wrong") / "really_off.ply";
  tailor::testing::write_text(p, kOff);
  try {
    tailor::io::read_mesh(p.string());
    ADD_FAILURE() << "no error";
  } catch (const tailor::ReadError& e) {
    EXPECT_NE(std::string(e.what()).find("really_off.ply: bad header"), std::string::npos)
        << e.what();
  }
}

void expect_mesh_error(const fs::path& p, const std::vector<std::string>& keywords) {
  try {
    tailor::io::read_mesh(p.string());
    ADD_FAILURE() << "no ReadError for " << p;
  } catch (const tailor::ReadError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p.string() + ": "), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    for (const std::string& k : keywords)
      EXPECT_NE(msg.find(k), std::string::npos) << "'" << k << "' not in: " << msg;
  }
}

TEST(IoReadMesh, UnknownFormat) {
  const fs::path p = tailor::testing::scratch_dir("unknown") / "notes.xyz";
  tailor::testing::write_text(p, "hello world\nthis is not a mesh\n");
  expect_mesh_error(p, {"unknown mesh format", "'.xyz'"});
}

TEST(IoReadMesh, UnknownBinaryFormat) {
  const fs::path p = tailor::testing::scratch_dir("unknown") / "blob";
  tailor::testing::write_text(p, std::string("\x01\x02\x03\x00\x05v 1 2 3\n", 13));
  expect_mesh_error(p, {"unknown mesh format", "(none)"});
}

TEST(IoReadMesh, EmptyFileWithUnknownExtension) {
  const fs::path p = tailor::testing::scratch_dir("unknown") / "empty.mesh";
  tailor::testing::write_text(p, "");
  expect_mesh_error(p, {"empty"});
}

TEST(IoReadMesh, MissingFile) {
  expect_mesh_error(tailor::testing::scratch_dir("missing") / "ghost.off", {"cannot open"});
  expect_mesh_error(tailor::testing::scratch_dir("missing") / "ghost.unknown", {"cannot open"});
}

TEST(IoReadMesh, DirectoryIsNotAFile) {
  const fs::path dir = tailor::testing::scratch_dir("dir") / "folder.obj";
  fs::create_directories(dir);
  expect_mesh_error(dir, {"directory"});
}

TEST(IoReadMesh, CorruptedFilesOnlyThrowReadError) {
  // Valid files in every encoding, then random byte edits, deletions,
  // truncations and insertions of nasty tokens: the readers must either
  // return a soup whose faces are valid, or throw a one-line ReadError.
  const fs::path dir = tailor::testing::scratch_dir("fuzz");
  const std::vector<Eigen::Vector3d> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<std::array<tailor::mesh::Index, 3>> triangles = {
      {0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const std::vector<int> labels = {0, 1, 2, 3};
  tailor::io::write_off((dir / "s.off").string(), positions, triangles);
  tailor::io::write_obj((dir / "s.obj").string(), positions, triangles);
  tailor::io::write_ply((dir / "b.ply").string(), positions, triangles, &labels);
  tailor::io::write_ply((dir / "a.ply").string(), positions, triangles, &labels, nullptr, false);
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const std::vector<std::pair<std::string, std::string>> seeds = {{".off", slurp(dir / "s.off")},
                                                                  {".obj", slurp(dir / "s.obj")},
                                                                  {".ply", slurp(dir / "b.ply")},
                                                                  {".ply", slurp(dir / "a.ply")},
                                                                  {".stl", kStl},
                                                                  {".stl", binary_stl_triangle()}};
  const std::vector<std::string> tokens = {
      "0", "-1", "7",    "99999999999",        "nan",  "#", "\n", " ",
      "/", "\\", "\xff", std::string(1, '\0'), "1e999"};
  std::mt19937 rng(12345);
  int parsed = 0, rejected = 0;
  for (int it = 0; it < 1200; ++it) {
    const auto& [ext, seed] = seeds[it % seeds.size()];
    std::string bytes = seed;
    for (int m = 1 + static_cast<int>(rng() % 3); m > 0 && !bytes.empty(); --m) {
      const std::size_t pos = rng() % bytes.size();
      switch (rng() % 4) {
        case 0:
          bytes[pos] = static_cast<char>(rng());
          break;
        case 1:
          bytes.erase(pos, 1 + rng() % 8);
          break;
        case 2:
          bytes.resize(pos);
          break;
        default:
          bytes.insert(pos, tokens[rng() % tokens.size()]);
      }
    }
    const fs::path p = dir / ((it % 5 == 0 ? std::string("f.bin") : "f" + ext));
    tailor::testing::write_text(p, bytes);
    try {
      const PolygonSoup s = tailor::io::read_mesh(p.string());
      ++parsed;
      for (std::size_t f = 0; f < s.n_faces(); ++f) {
        ASSERT_GE(s.face_offsets[f + 1] - s.face_offsets[f], 3) << "iteration " << it;
        for (auto i = s.face_offsets[f]; i < s.face_offsets[f + 1]; ++i) {
          ASSERT_GE(s.face_vertices[i], 0) << "iteration " << it;
          ASSERT_LT(s.face_vertices[i], static_cast<std::int64_t>(s.points.size()))
              << "iteration " << it;
        }
      }
    } catch (const tailor::ReadError& e) {
      ++rejected;
      const std::string msg = e.what();
      ASSERT_EQ(msg.rfind(p.string() + ": ", 0), 0u) << msg;
      ASSERT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }
  EXPECT_GT(parsed, 0);
  EXPECT_GT(rejected, 0);
}

}  // namespace
