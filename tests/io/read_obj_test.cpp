// Tests of the OBJ reader: slash forms, negative indices, polygons, ignored
// statements, CRLF, line continuation, and the malformed-input errors.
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
  const fs::path p = tailor::testing::scratch_dir("obj") / name;
  tailor::testing::write_text(p, text);
  return p;
}

void expect_obj_error(const std::string& text, const std::vector<std::string>& keywords) {
  const fs::path p = write_file("bad.obj", text);
  try {
    tailor::io::read_obj(p.string());
    ADD_FAILURE() << "no ReadError for:\n" << text;
  } catch (const tailor::ReadError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p.string() + ": "), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    for (const std::string& k : keywords)
      EXPECT_NE(msg.find(k), std::string::npos) << "'" << k << "' not in: " << msg;
  }
}

const std::string kAllForms =
    "# every face form\n"
    "mtllib scene.mtl\n"
    "o thing\n"
    "v 0 0 0\n"
    "v 1 0 0 1.0\n"          // with w
    "v 1 1 0 0.5 0.5 0.5\n"  // with vertex color
    "v 0 1 0\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
    "vn 0 0 1\n"
    "g group\n"
    "usemtl red\n"
    "s 1\n"
    "f 1/1/1 2/2/1 3/3/1 4/4/1\n"   // quad, v/vt/vn
    "f 1//1 2//1 3//1\n"            // v//vn
    "f 1/1 3/3 4/4\n"               // v/vt
    "f -4 -3 -1\n"                  // relative
    "f -4/-4/-1 -2/-2/-1 -1//-1\n"  // relative with slashes
    "l 1 2 3\n"
    "p 1\n"
    "f 2 3 4 # comment\n";

void check_all_forms(const PolygonSoup& s) {
  ASSERT_EQ(s.points.size(), 4u);
  EXPECT_EQ(s.points[1], (std::array<double, 3>{1, 0, 0}));
  EXPECT_EQ(s.points[2], (std::array<double, 3>{1, 1, 0}));
  ASSERT_EQ(s.n_faces(), 6u);
  EXPECT_EQ(face(s, 0), (std::vector<std::int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(face(s, 1), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(face(s, 2), (std::vector<std::int64_t>{0, 2, 3}));
  EXPECT_EQ(face(s, 3), (std::vector<std::int64_t>{0, 1, 3}));
  EXPECT_EQ(face(s, 4), (std::vector<std::int64_t>{0, 2, 3}));
  EXPECT_EQ(face(s, 5), (std::vector<std::int64_t>{1, 2, 3}));
}

TEST(ReadObj, AllFaceFormsQuadsAndIgnoredStatements) {
  const fs::path p = write_file("forms.obj", kAllForms);
  check_all_forms(tailor::io::read_obj(p.string()));
}

TEST(ReadObj, CrlfLineEndings) {
  std::string text;
  for (const char c : kAllForms) {
    if (c == '\n') text += '\r';
    text += c;
  }
  const fs::path p = write_file("crlf.obj", text);
  check_all_forms(tailor::io::read_obj(p.string()));
}

TEST(ReadObj, RelativeIndicesReferToVerticesDefinedSoFar) {
  const fs::path p = write_file("rel.obj",
                                "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"
                                "v 5 5 5\nv 6 6 6\nf -1 -2 -5\n");
  const PolygonSoup s = tailor::io::read_obj(p.string());
  ASSERT_EQ(s.n_faces(), 2u);
  EXPECT_EQ(face(s, 0), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(face(s, 1), (std::vector<std::int64_t>{4, 3, 0}));
}

TEST(ReadObj, ForwardReferencesAreAllowed) {
  const fs::path p = write_file("fwd.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  const PolygonSoup s = tailor::io::read_obj(p.string());
  EXPECT_EQ(s.points.size(), 3u);
  EXPECT_EQ(face(s, 0), (std::vector<std::int64_t>{0, 1, 2}));
}

TEST(ReadObj, LineContinuation) {
  const fs::path p =
      write_file("cont.obj", "v 0 0 0\nv 1 \\\n 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 \\\r\n 4 \\\n 3\n");
  const PolygonSoup s = tailor::io::read_obj(p.string());
  ASSERT_EQ(s.points.size(), 4u);
  EXPECT_EQ(s.points[1], (std::array<double, 3>{1, 0, 0}));
  EXPECT_EQ(face(s, 0), (std::vector<std::int64_t>{0, 1, 3, 2}));
}

TEST(ReadObj, TabsAndIndentationAndNoTrailingNewline) {
  const fs::path p = write_file("tabs.obj", "  v\t0 0 0\n\tv 1 0 0\nv 0 1 0\n  f\t1 2\t3");
  const PolygonSoup s = tailor::io::read_obj(p.string());
  EXPECT_EQ(s.points.size(), 3u);
  EXPECT_EQ(face(s, 0), (std::vector<std::int64_t>{0, 1, 2}));
}

TEST(ReadObj, NanCoordinatesAreReadAsValues) {
  const fs::path p = write_file("nan.obj", "v nan 0 0\nv 1 -inf 0\nv 0 1 0\nf 1 2 3\n");
  const PolygonSoup s = tailor::io::read_obj(p.string());
  EXPECT_TRUE(std::isnan(s.points[0][0]));
  EXPECT_TRUE(std::isinf(s.points[1][1]));
}

TEST(ReadObj, PointCloudWithoutFaces) {
  const fs::path p = write_file("cloud.obj", "v 0 0 0\nv 1 0 0\n");
  const PolygonSoup s = tailor::io::read_obj(p.string());
  EXPECT_EQ(s.points.size(), 2u);
  EXPECT_EQ(s.n_faces(), 0u);
}

// ---- errors ----------------------------------------------------------------

TEST(ReadObj, MissingFile) {
  const fs::path p = tailor::testing::scratch_dir("obj") / "nope.obj";
  try {
    tailor::io::read_obj(p.string());
    ADD_FAILURE() << "no error";
  } catch (const tailor::ReadError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.obj: cannot open"), std::string::npos) << e.what();
  }
}

TEST(ReadObj, EmptyFile) { expect_obj_error("", {"empty"}); }
TEST(ReadObj, NoVertices) { expect_obj_error("# only a comment\ng group\n", {"no vertices"}); }

TEST(ReadObj, IndexZero) {
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 0 1 2\n",
                   {"line 5", "face 1 uses vertex index 0 (OBJ indices start at 1)"});
}

TEST(ReadObj, PositiveIndexOutOfRange) {
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n",
                   {"face 1", "index 4", "out of range"});
}

TEST(ReadObj, RelativeIndexOutOfRange) {
  expect_obj_error("v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n",
                   {"line 3", "face 0", "-3", "out of range"});
}

TEST(ReadObj, MostNegativeRelativeIndexIsOutOfRangeNotUndefined) {
  // -INT64_MIN would overflow; found by fuzzing (issue 11).
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -9223372036854775808\n",
                   {"line 4", "out of range"});
}

TEST(ReadObj, BadVertexReference) {
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2/x 3\n",
                   {"face 0", "vertex reference", "'2/x'"});
}

TEST(ReadObj, NonNumericIndex) {
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 two 3\n", {"face 0", "'two'"});
}

TEST(ReadObj, NonNumericCoordinate) {
  expect_obj_error("v 0 0 0\nv 1 zero 0\n", {"line 2", "vertex 1", "'zero'"});
}

TEST(ReadObj, VertexWithTwoCoordinates) {
  expect_obj_error("v 0 0 0\nv 1 0\n", {"line 2", "vertex 1", "3 needed"});
}

TEST(ReadObj, FaceWithTwoVertices) {
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", {"face 0", "2 vertices", "at least 3"});
}

}  // namespace
