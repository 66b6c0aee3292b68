// Tests of the STL reader: ASCII and binary (also binary files whose header
// starts with "solid"), welding of equal corners, and the errors.
#include <bit>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framework/core/error.h"
#include "framework/io/read_mesh.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using tailor::mesh::PolygonSoup;

fs::path write_file(const std::string& name, const std::string& bytes) {
  const fs::path p = tailor::testing::scratch_dir("stl") / name;
  tailor::testing::write_text(p, bytes);
  return p;
}

void expect_stl_error(const std::string& bytes, const std::vector<std::string>& keywords) {
  const fs::path p = write_file("bad.stl", bytes);
  try {
    tailor::io::read_stl(p.string());
    ADD_FAILURE() << "no ReadError";
  } catch (const tailor::ReadError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p.string() + ": "), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    for (const std::string& k : keywords)
      EXPECT_NE(msg.find(k), std::string::npos) << "'" << k << "' not in: " << msg;
  }
}

using Tri = std::array<std::array<float, 3>, 3>;
const std::vector<Tri> kTetra = {
    Tri{{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}},
    Tri{{{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}},
    Tri{{{0, 0, 0}, {0, 0, 1}, {0, 1, 0}}},
    Tri{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
};

std::string binary_stl(const std::vector<Tri>& tris, const std::string& header_text) {
  std::string out(80, ' ');
  std::memcpy(out.data(), header_text.data(), std::min<std::size_t>(80, header_text.size()));
  auto put_u32 = [&](std::uint32_t v) {
    if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
    out.append(reinterpret_cast<const char*>(&v), 4);
  };
  auto put_f32 = [&](float f) { put_u32(std::bit_cast<std::uint32_t>(f)); };
  put_u32(static_cast<std::uint32_t>(tris.size()));
  for (const Tri& t : tris) {
    for (int k = 0; k < 3; ++k) put_f32(0.0f);  // normal
    for (const auto& c : t)
      for (const float x : c) put_f32(x);
    out.append(2, '\0');  // attribute byte count
  }
  return out;
}

std::string ascii_stl(const std::vector<Tri>& tris) {
  std::string out = "solid tetra made by hand\n";
  for (const Tri& t : tris) {
    out += "  facet normal 0 0 0\n    outer loop\n";
    for (const auto& c : t)
      out += "      vertex " + std::to_string(c[0]) + " " + std::to_string(c[1]) + " " +
             std::to_string(c[2]) + "\n";
    out += "    endloop\n  endfacet\n";
  }
  out += "endsolid tetra\n";
  return out;
}

/// The soup is a closed tetrahedron: 4 welded vertices, each used by 3 faces,
/// and every face's corners are at the original coordinates.
void check_welded_tetra(const PolygonSoup& s) {
  ASSERT_EQ(s.points.size(), 4u);
  ASSERT_EQ(s.n_faces(), 4u);
  std::vector<int> uses(4, 0);
  for (std::size_t f = 0; f < 4; ++f) {
    ASSERT_EQ(s.face_offsets[f + 1] - s.face_offsets[f], 3);
    for (int k = 0; k < 3; ++k) {
      const std::int64_t v = s.face_vertices[s.face_offsets[f] + k];
      ASSERT_GE(v, 0);
      ASSERT_LT(v, 4);
      ++uses[v];
      const auto& c = kTetra[f][k];
      EXPECT_EQ(s.points[v], (std::array<double, 3>{c[0], c[1], c[2]}));
    }
  }
  EXPECT_EQ(uses, (std::vector<int>{3, 3, 3, 3}));
}

TEST(ReadStl, AsciiWeldsSharedCorners) {
  check_welded_tetra(tailor::io::read_stl(write_file("a.stl", ascii_stl(kTetra)).string()));
}

TEST(ReadStl, BinaryWeldsSharedCorners) {
  check_welded_tetra(
      tailor::io::read_stl(write_file("b.stl", binary_stl(kTetra, "binary tetra")).string()));
}

TEST(ReadStl, BinaryWhoseHeaderStartsWithSolid) {
  check_welded_tetra(tailor::io::read_stl(
      write_file("c.stl", binary_stl(kTetra, "solid exported by some CAD tool")).string()));
}

TEST(ReadStl, AsciiUppercaseCrlfAndSeveralSolids) {
  std::string text =
      "SOLID one\r\nFACET NORMAL 0 0 1\r\nOUTER LOOP\r\nVERTEX 0 0 0\r\nVERTEX 1 0 0\r\n"
      "VERTEX 0 1 0\r\nENDLOOP\r\nENDFACET\r\nENDSOLID one\r\n"
      "solid two\nfacet normal nan nan nan\nouter loop\nvertex 1 0 0\nvertex 1 1 0\n"
      "vertex 0 1 0\nendloop\nendfacet\nendsolid two\n";
  const PolygonSoup s = tailor::io::read_stl(write_file("d.stl", text).string());
  EXPECT_EQ(s.points.size(), 4u);
  ASSERT_EQ(s.n_faces(), 2u);
  // Edge (1,0,0)-(0,1,0) is shared: both faces use the same two vertex ids.
  const std::set<std::int64_t> f0(s.face_vertices.begin(), s.face_vertices.begin() + 3);
  const std::set<std::int64_t> f1(s.face_vertices.begin() + 3, s.face_vertices.begin() + 6);
  std::vector<std::int64_t> common;
  std::set_intersection(f0.begin(), f0.end(), f1.begin(), f1.end(), std::back_inserter(common));
  EXPECT_EQ(common.size(), 2u);
}

TEST(ReadStl, NegativeZeroWeldsWithZero) {
  const std::string text =
      "solid z\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex -0 -0.0 0\nvertex 0 1 0\n"
      "vertex -1 0 0\nendloop\nendfacet\nendsolid\n";
  const PolygonSoup s = tailor::io::read_stl(write_file("z.stl", text).string());
  EXPECT_EQ(s.points.size(), 4u);
  EXPECT_EQ(s.face_vertices[3], s.face_vertices[0]);
}

TEST(ReadStl, EmptyBinaryFile) {
  const PolygonSoup s = tailor::io::read_stl(write_file("e.stl", binary_stl({}, "")).string());
  EXPECT_TRUE(s.points.empty());
  EXPECT_EQ(s.n_faces(), 0u);
}

// ---- errors ----------------------------------------------------------------

TEST(ReadStl, EmptyFile) { expect_stl_error("", {"empty"}); }

TEST(ReadStl, TruncatedBinary) {
  std::string bytes = binary_stl(kTetra, "");
  bytes.resize(bytes.size() - 30);
  expect_stl_error(bytes, {"truncated", "4 facets"});
}

TEST(ReadStl, TruncatedBinaryWithSolidHeader) {
  std::string bytes = binary_stl(kTetra, "solid but binary");
  bytes.resize(bytes.size() - 30);
  expect_stl_error(bytes, {"truncated", "4 facets"});
}

TEST(ReadStl, BinaryTooShort) {
  expect_stl_error(std::string(40, '\0'), {"truncated", "84 bytes"});
}

TEST(ReadStl, TextThatIsNotStl) {
  expect_stl_error("this is just a text file\n", {"header", "solid"});
}

TEST(ReadStl, AsciiTruncatedInsideFacet) {
  std::string text = ascii_stl(kTetra);
  text.resize(text.find("endloop", text.find("facet", 200)));
  expect_stl_error(text, {"truncated", "inside facet"});
}

TEST(ReadStl, AsciiUnexpectedKeyword) {
  expect_stl_error("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertx 1 0 0\n",
                   {"line 5", "facet 0", "'vertx'"});
}

TEST(ReadStl, AsciiNonNumericCoordinate) {
  expect_stl_error("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n",
                   {"line 4", "expected a number", "'zero'"});
}

TEST(ReadStl, AsciiFacetWithTwoVertices) {
  expect_stl_error(
      "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
      "endloop\nendfacet\nendsolid\n",
      {"facet 0", "2 vertices", "at least 3"});
}

TEST(ReadStl, AsciiGarbageAfterFacets) {
  expect_stl_error(
      "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
      "vertex 0 1 0\nendloop\nendfacet\nbanana\n",
      {"line 9", "'banana'"});
}

}  // namespace
