// Tests of the OFF reader: header variants, comments, polygons, colors, NaN
// coordinates, and one test per malformed-input error.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framework/core/error.h"
#include "framework/io/read_mesh.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using tailor::mesh::PolygonSoup;

std::vector<std::int64_t> face(const PolygonSoup& s, std::size_t f) {
  return {s.face_vertices.begin() + s.face_offsets[f],
          s.face_vertices.begin() + s.face_offsets[f + 1]};
}

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = tailor::testing::scratch_dir("off") / name;
  tailor::testing::write_text(p, text);
  return p;
}

/// Reading `text` as OFF must throw a one-line ReadError naming the file and
/// containing every keyword.
void expect_off_error(const std::string& text, const std::vector<std::string>& keywords) {
  const fs::path p = write_file("bad.off", text);
  try {
    tailor::io::read_off(p.string());
    ADD_FAILURE() << "no ReadError for:\n" << text;
  } catch (const tailor::ReadError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p.string() + ": "), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    for (const std::string& k : keywords)
      EXPECT_NE(msg.find(k), std::string::npos) << "'" << k << "' not in: " << msg;
  }
}

const char* kTetra =
    "OFF\n"
    "# a tetrahedron\n"
    "4 4 6\n"
    "0 0 0\n"
    "1 0 0   # trailing comment\n"
    "0 1 0\n"
    "0 0 1\n"
    "3 0 2 1\n"
    "3 0 1 3\n"
    "3 0 3 2\n"
    "3 1 2 3\n";

TEST(ReadOff, ReadsTetrahedronWithComments) {
  const fs::path p = write_file("tetra.off", kTetra);
  const PolygonSoup s = tailor::io::read_off(p.string());
  ASSERT_EQ(s.points.size(), 4u);
  ASSERT_EQ(s.n_faces(), 4u);
  EXPECT_EQ(s.points[1], (std::array<double, 3>{1, 0, 0}));
  EXPECT_EQ(s.points[3], (std::array<double, 3>{0, 0, 1}));
  EXPECT_EQ(face(s, 0), (std::vector<std::int64_t>{0, 2, 1}));
  EXPECT_EQ(face(s, 3), (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(s.source, p.string());
}

TEST(ReadOff, CountsOnHeaderLineAndCommentBeforeHeader) {
  const fs::path p = write_file("inline.off",
                                "# leading comment\n\nOFF 3 1 0\n0.5 -1.25 1e3\n2 3 4\n5 6 7\n"
                                "3 2 1 0\n");
  const PolygonSoup s = tailor::io::read_off(p.string());
  ASSERT_EQ(s.points.size(), 3u);
  EXPECT_EQ(s.points[0], (std::array<double, 3>{0.5, -1.25, 1000}));
  EXPECT_EQ(face(s, 0), (std::vector<std::int64_t>{2, 1, 0}));
}

TEST(ReadOff, EdgeCountIsOptional) {
  const fs::path p = write_file("noedges.off", "OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const PolygonSoup s = tailor::io::read_off(p.string());
  EXPECT_EQ(s.points.size(), 3u);
  EXPECT_EQ(s.n_faces(), 1u);
}

TEST(ReadOff, PrefixedHeadersIgnoreExtraVertexValues) {
  // COFF: RGBA after xyz; NOFF: normal; STOFF: texture coordinates;
  // STCNOFF: all of them.
  const std::vector<std::pair<std::string, std::string>> variants = {
      {"COFF", " 255 0 0 255"},
      {"NOFF", " 0 0 1"},
      {"STOFF", " 0.5 0.5"},
      {"CNOFF", " 0 0 1 0.1 0.2 0.3 1"},
      {"STCNOFF", " 0 0 1 1 1 1 1 0.5 0.5"}};
  for (const auto& [keyword, extra] : variants) {
    const std::string text =
        keyword + "\n3 1 0\n0 0 0" + extra + "\n1 2 3" + extra + "\n4 5 6" + extra + "\n3 0 1 2\n";
    const fs::path p = write_file(keyword + ".off", text);
    const PolygonSoup s = tailor::io::read_off(p.string());
    ASSERT_EQ(s.points.size(), 3u) << keyword;
    EXPECT_EQ(s.points[1], (std::array<double, 3>{1, 2, 3})) << keyword;
    EXPECT_EQ(s.points[2], (std::array<double, 3>{4, 5, 6})) << keyword;
    EXPECT_EQ(face(s, 0), (std::vector<std::int64_t>{0, 1, 2})) << keyword;
  }
}

TEST(ReadOff, KeepsPolygonSizesAndIgnoresFaceColors) {
  const fs::path p = write_file("poly.off",
                                "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 2 2\n"
                                "4 0 1 2 3 255 0 0\n"
                                "3 1 4 2 0.1 0.2 0.3 1.0\n");
  const PolygonSoup s = tailor::io::read_off(p.string());
  ASSERT_EQ(s.n_faces(), 2u);
  EXPECT_EQ(face(s, 0), (std::vector<std::int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(face(s, 1), (std::vector<std::int64_t>{1, 4, 2}));
}

TEST(ReadOff, FaceSplitOverLines) {
  const fs::path p = write_file("split.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3\n0 1\n2\n");
  const PolygonSoup s = tailor::io::read_off(p.string());
  EXPECT_EQ(face(s, 0), (std::vector<std::int64_t>{0, 1, 2}));
}

TEST(ReadOff, CrlfLineEndings) {
  const fs::path p =
      write_file("crlf.off", "OFF\r\n3 1 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n");
  const PolygonSoup s = tailor::io::read_off(p.string());
  EXPECT_EQ(s.points.size(), 3u);
  EXPECT_EQ(face(s, 0), (std::vector<std::int64_t>{0, 1, 2}));
}

TEST(ReadOff, NanAndInfinityAreReadAsValues) {
  const fs::path p =
      write_file("nan.off", "OFF\n3 1 0\nnan 0 0\n1 inf -inf\n+2 -NaN 1e400\n3 0 1 2\n");
  const PolygonSoup s = tailor::io::read_off(p.string());
  ASSERT_EQ(s.points.size(), 3u);
  EXPECT_TRUE(std::isnan(s.points[0][0]));
  EXPECT_TRUE(std::isinf(s.points[1][1]) && s.points[1][1] > 0);
  EXPECT_TRUE(std::isinf(s.points[1][2]) && s.points[1][2] < 0);
  EXPECT_EQ(s.points[2][0], 2.0);
  EXPECT_TRUE(std::isnan(s.points[2][1]));
  EXPECT_TRUE(std::isinf(s.points[2][2]));
}

TEST(ReadOff, EmptyHeaderCountsGiveEmptySoup) {
  const fs::path p = write_file("zero.off", "OFF\n0 0 0\n");
  const PolygonSoup s = tailor::io::read_off(p.string());
  EXPECT_TRUE(s.points.empty());
  EXPECT_EQ(s.n_faces(), 0u);
}

// ---- errors ----------------------------------------------------------------

TEST(ReadOff, MissingFile) {
  const fs::path p = tailor::testing::scratch_dir("off") / "does_not_exist.off";
  try {
    tailor::io::read_off(p.string());
    ADD_FAILURE() << "no error";
  } catch (const tailor::ReadError& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.off: cannot open"), std::string::npos)
        << e.what();
  }
}

TEST(ReadOff, EmptyFile) { expect_off_error("", {"empty"}); }
TEST(ReadOff, WhitespaceOnlyFile) { expect_off_error("  \n\n\t\n", {"empty"}); }
TEST(ReadOff, BadHeader) { expect_off_error("PLY\n3 1 0\n", {"header", "'PLY'"}); }
TEST(ReadOff, FourDimensionalVariantRejected) {
  expect_off_error("4OFF\n1 0 0\n0 0 0 1\n", {"unsupported"});
}
TEST(ReadOff, BinaryOffRejected) { expect_off_error("OFF BINARY\n", {"binary"}); }
TEST(ReadOff, MissingCounts) { expect_off_error("OFF\n", {"truncated", "vertex count"}); }
TEST(ReadOff, NonNumericCount) { expect_off_error("OFF\nabc 1 0\n", {"header", "'abc'"}); }
TEST(ReadOff, NegativeCount) { expect_off_error("OFF\n-3 1 0\n", {"negative"}); }

TEST(ReadOff, TruncatedVertices) {
  std::string text = "OFF\n100 1 0\n";
  for (int i = 0; i < 37; ++i) text += "0.25 0.5 0.75\n";
  expect_off_error(text, {"truncated", "header says 100 vertices, file ends after 37"});
}

TEST(ReadOff, TruncatedFaces) {
  expect_off_error("OFF\n3 4 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n",
                   {"truncated", "4 faces", "after 2"});
}

TEST(ReadOff, TruncatedInsideFace) {
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", {"truncated", "inside face 0"});
}

TEST(ReadOff, AbsurdVertexCountFailsFastWithoutAllocating) {
  // 2^40 vertices would need 24 TiB; the file is tiny.
  const auto start = std::chrono::steady_clock::now();
  expect_off_error("OFF\n1099511627776 1099511627776 0\n0 0 0\n", {"truncated", "1099511627776"});
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

TEST(ReadOff, NonNumericCoordinate) {
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 abc 0\n0 1 0\n3 0 1 2\n", {"line 4", "vertex 1", "'abc'"});
}

TEST(ReadOff, NonNumericIndex) {
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 x 2\n", {"face 0", "index", "'x'"});
}

TEST(ReadOff, IndexOutOfRange) {
  expect_off_error("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 3\n",
                   {"face 1", "index 3", "out of range"});
}

TEST(ReadOff, NegativeIndex) {
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n",
                   {"face 0", "index -1", "negative"});
}

TEST(ReadOff, FaceWithTwoVertices) {
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
                   {"face 0", "2 vertices", "at least 3"});
}

}  // namespace
