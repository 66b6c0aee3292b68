// Tests of the PLY reader: the same odd file (extra elements and properties,
// unusual order, list properties in other elements, mixed types) in ascii,
// binary little-endian and big-endian; count/index types; and the errors.
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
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

fs::path write_file(const std::string& name, const std::string& bytes) {
  const fs::path p = tailor::testing::scratch_dir("ply") / name;
  tailor::testing::write_text(p, bytes);
  return p;
}

enum class Encoding { Ascii, Little, Big };

/// Builds PLY element data: values are given with their PLY type and
/// encoded as text or as binary in either byte order.
class PlyData {
 public:
  explicit PlyData(Encoding enc) : enc_(enc) {}

  PlyData& put(const std::string& type, double value) {
    if (enc_ == Encoding::Ascii) {
      if (!text_.empty() && text_.back() != '\n') text_ += ' ';
      const bool is_float =
          type == "float" || type == "double" || type == "float32" || type == "float64";
      char buf[64];
      if (is_float)
        std::snprintf(buf, sizeof buf, "%.17g", value);
      else
        std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(value));
      text_ += buf;
      return *this;
    }
    if (type == "char" || type == "int8")
      raw(static_cast<std::int8_t>(value));
    else if (type == "uchar" || type == "uint8")
      raw(static_cast<std::uint8_t>(value));
    else if (type == "short" || type == "int16")
      raw(static_cast<std::int16_t>(value));
    else if (type == "ushort" || type == "uint16")
      raw(static_cast<std::uint16_t>(value));
    else if (type == "int" || type == "int32")
      raw(static_cast<std::int32_t>(value));
    else if (type == "uint" || type == "uint32")
      raw(static_cast<std::uint32_t>(value));
    else if (type == "float" || type == "float32")
      raw(static_cast<float>(value));
    else if (type == "double" || type == "float64")
      raw(value);
    else
      ADD_FAILURE() << "test bug: type " << type;
    return *this;
  }
  /// Ends an element (a line in ascii).
  PlyData& end() {
    if (enc_ == Encoding::Ascii) text_ += '\n';
    return *this;
  }
  const std::string& bytes() const { return text_; }

  static std::string format_line(Encoding enc) {
    switch (enc) {
      case Encoding::Ascii:
        return "format ascii 1.0\n";
      case Encoding::Little:
        return "format binary_little_endian 1.0\n";
      case Encoding::Big:
        return "format binary_big_endian 1.0\n";
    }
    return "";
  }

 private:
  template <class T>
  void raw(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    const bool big = enc_ == Encoding::Big;
    if (big != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
    text_.append(b, sizeof(T));
  }
  Encoding enc_;
  std::string text_;
};

void expect_ply_error(const std::string& bytes, const std::vector<std::string>& keywords) {
  const fs::path p = write_file("bad.ply", bytes);
  try {
    tailor::io::read_ply(p.string());
    ADD_FAILURE() << "no ReadError";
  } catch (const tailor::ReadError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p.string() + ": "), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    for (const std::string& k : keywords)
      EXPECT_NE(msg.find(k), std::string::npos) << "'" << k << "' not in: " << msg;
  }
}

/// A square pyramid (5 vertices, one quad and four triangles) with clutter:
/// elements before and after, extra properties around x/y/z in odd order,
/// lists in the vertex element and in unknown elements.
std::string odd_pyramid(Encoding enc) {
  std::string header = "ply\n" + PlyData::format_line(enc) +
                       "comment made by hand\n"
                       "obj_info clutter everywhere\n"
                       "element material 2\n"
                       "property list uchar int ids\n"
                       "property float shininess\n"
                       "element face 5\n"
                       "property uchar flags\n"
                       "property list uchar int vertex_indices\n"
                       "property float quality\n"
                       "property list int float texcoord\n"
                       "element vertex 5\n"
                       "property float nx\n"
                       "property double z\n"
                       "property uchar red\n"
                       "property float32 y\n"
                       "property list uchar float junk\n"
                       "property int16 x\n"
                       "element edge 1\n"
                       "property int vertex1\n"
                       "property int vertex2\n"
                       "end_header\n";
  PlyData d(enc);
  // material
  d.put("uchar", 3).put("int", 7).put("int", 8).put("int", 9).put("float", 0.5).end();
  d.put("uchar", 0).put("float", 1.5).end();
  // faces: flags, vertex_indices, quality, texcoord
  const std::vector<std::vector<int>> faces = {
      {0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  for (std::size_t f = 0; f < faces.size(); ++f) {
    d.put("uchar", 255);
    d.put("uchar", static_cast<double>(faces[f].size()));
    for (const int v : faces[f]) d.put("int", v);
    d.put("float", 0.25 * f);
    d.put("int", 2).put("float", 0.1).put("float", 0.2);
    d.end();
  }
  // vertices: nx z red y junk x
  const double xyz[5][3] = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {1, 1, 1.5}};
  for (int v = 0; v < 5; ++v) {
    d.put("float", -1).put("double", xyz[v][2]).put("uchar", 200).put("float32", xyz[v][1]);
    d.put("uchar", static_cast<double>(v % 3));
    for (int j = 0; j < v % 3; ++j) d.put("float", 9.5);
    d.put("int16", xyz[v][0]).end();
  }
  d.put("int", 0).put("int", 1).end();
  return header + d.bytes();
}

void check_pyramid(const PolygonSoup& s) {
  ASSERT_EQ(s.points.size(), 5u);
  EXPECT_EQ(s.points[1], (std::array<double, 3>{2, 0, 0}));
  EXPECT_EQ(s.points[2], (std::array<double, 3>{2, 2, 0}));
  EXPECT_EQ(s.points[4], (std::array<double, 3>{1, 1, 1.5}));
  ASSERT_EQ(s.n_faces(), 5u);
  EXPECT_EQ(face(s, 0), (std::vector<std::int64_t>{0, 3, 2, 1}));
  EXPECT_EQ(face(s, 4), (std::vector<std::int64_t>{3, 0, 4}));
}

TEST(ReadPly, OddLayoutAscii) {
  check_pyramid(
      tailor::io::read_ply(write_file("odd_ascii.ply", odd_pyramid(Encoding::Ascii)).string()));
}
TEST(ReadPly, OddLayoutBinaryLittleEndian) {
  check_pyramid(
      tailor::io::read_ply(write_file("odd_le.ply", odd_pyramid(Encoding::Little)).string()));
}
TEST(ReadPly, OddLayoutBinaryBigEndian) {
  check_pyramid(
      tailor::io::read_ply(write_file("odd_be.ply", odd_pyramid(Encoding::Big)).string()));
}

/// A triangle pair with the given vertex coordinate type, face list name,
/// count type and index type.
std::string simple_ply(Encoding enc, const std::string& coord_type, const std::string& list_name,
                       const std::string& count_type, const std::string& index_type) {
  std::string header = "ply\n" + PlyData::format_line(enc) + "element vertex 4\n" + "property " +
                       coord_type + " x\nproperty " + coord_type + " y\nproperty " + coord_type +
                       " z\nelement face 2\nproperty list " + count_type + " " + index_type + " " +
                       list_name + "\nend_header\n";
  PlyData d(enc);
  const int xyz[4][3] = {{0, 0, 0}, {3, 0, 0}, {3, 4, 0}, {0, 4, 5}};
  for (const auto& p : xyz)
    d.put(coord_type, p[0]).put(coord_type, p[1]).put(coord_type, p[2]).end();
  d.put(count_type, 3).put(index_type, 0).put(index_type, 1).put(index_type, 2).end();
  d.put(count_type, 3).put(index_type, 0).put(index_type, 2).put(index_type, 3).end();
  return header + d.bytes();
}

TEST(ReadPly, AllNumericTypesAndListNames) {
  const std::vector<std::string> coord_types = {
      "char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
      "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  const std::vector<std::string> count_types = {"uchar", "char", "ushort", "int", "uint32"};
  const std::vector<std::string> index_types = {"int", "uint", "int32", "uint16", "uchar", "short"};
  int n = 0;
  for (const Encoding enc : {Encoding::Ascii, Encoding::Little, Encoding::Big})
    for (std::size_t i = 0; i < coord_types.size(); ++i) {
      const std::string& ct = count_types[i % count_types.size()];
      const std::string& it = index_types[i % index_types.size()];
      const std::string name = i % 2 ? "vertex_index" : "vertex_indices";
      const std::string file = "types" + std::to_string(n++) + ".ply";
      SCOPED_TRACE(coord_types[i] + " " + ct + " " + it + " " + name);
      const PolygonSoup s = tailor::io::read_ply(
          write_file(file, simple_ply(enc, coord_types[i], name, ct, it)).string());
      ASSERT_EQ(s.points.size(), 4u);
      EXPECT_EQ(s.points[2], (std::array<double, 3>{3, 4, 0}));
      EXPECT_EQ(s.points[3], (std::array<double, 3>{0, 4, 5}));
      ASSERT_EQ(s.n_faces(), 2u);
      EXPECT_EQ(face(s, 1), (std::vector<std::int64_t>{0, 2, 3}));
    }
}

TEST(ReadPly, FaceElementBeforeVertexElement) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
      "3 2 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  const PolygonSoup s = tailor::io::read_ply(write_file("facefirst.ply", text).string());
  EXPECT_EQ(s.points.size(), 3u);
  EXPECT_EQ(face(s, 0), (std::vector<std::int64_t>{2, 1, 0}));
}

TEST(ReadPly, CrlfHeaderAndPointCloud) {
  const std::string text =
      "ply\r\nformat ascii 1.0\r\nelement vertex 2\r\nproperty float x\r\nproperty float y\r\n"
      "property float z\r\nend_header\r\n1 2 3\r\n4 5 nan\r\n";
  const PolygonSoup s = tailor::io::read_ply(write_file("crlf.ply", text).string());
  ASSERT_EQ(s.points.size(), 2u);
  EXPECT_EQ(s.points[0], (std::array<double, 3>{1, 2, 3}));
  EXPECT_TRUE(std::isnan(s.points[1][2]));
  EXPECT_EQ(s.n_faces(), 0u);
}

TEST(ReadPly, BinaryNanCoordinatesAreKept) {
  std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty double x\n"
      "property double y\nproperty double z\nend_header\n";
  PlyData d(Encoding::Little);
  d.put("double", std::nan("")).put("double", INFINITY).put("double", 1);
  const PolygonSoup s = tailor::io::read_ply(write_file("nan.ply", header + d.bytes()).string());
  EXPECT_TRUE(std::isnan(s.points[0][0]));
  EXPECT_TRUE(std::isinf(s.points[0][1]));
}

TEST(ReadPly, ElementsWithoutPropertiesHoldNoData) {
  // A huge count on an element without properties must not loop or allocate.
  for (const Encoding enc : {Encoding::Ascii, Encoding::Little}) {
    std::string header = "ply\n" + PlyData::format_line(enc) +
                         "element nothing 1099511627776\nelement vertex 1\nproperty float x\n"
                         "property float y\nproperty float z\nend_header\n";
    PlyData d(enc);
    d.put("float", 1).put("float", 2).put("float", 3).end();
    const auto start = std::chrono::steady_clock::now();
    const PolygonSoup s =
        tailor::io::read_ply(write_file("nothing.ply", header + d.bytes()).string());
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
    ASSERT_EQ(s.points.size(), 1u);
    EXPECT_EQ(s.points[0], (std::array<double, 3>{1, 2, 3}));
  }
}

// ---- errors ----------------------------------------------------------------

const std::string kTriHeader =
    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

TEST(ReadPly, EmptyFile) { expect_ply_error("", {"empty"}); }
TEST(ReadPly, MissingMagic) { expect_ply_error("plx\nformat ascii 1.0\n", {"header", "'ply'"}); }
TEST(ReadPly, UnknownFormat) {
  expect_ply_error("ply\nformat binary_middle_endian 1.0\n" + kTriHeader,
                   {"header", "unknown format", "binary_middle_endian"});
}
TEST(ReadPly, MissingFormat) { expect_ply_error("ply\n" + kTriHeader, {"header", "format"}); }
TEST(ReadPly, UnknownPropertyType) {
  expect_ply_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float16 x\nend_header\n",
                   {"line 4", "unknown property type", "float16"});
}
TEST(ReadPly, UnknownHeaderKeyword) {
  expect_ply_error("ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n",
                   {"line 3", "unknown keyword"});
}
TEST(ReadPly, NoEndHeader) {
  expect_ply_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n", {"end_header"});
}
TEST(ReadPly, MissingCoordinate) {
  expect_ply_error(
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "end_header\n0 0\n",
      {"no 'z' property"});
}
TEST(ReadPly, FaceWithoutIndexList) {
  expect_ply_error(
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int corners\n"
      "end_header\n0 0 0\n3 0 0 0\n",
      {"vertex_indices"});
}
TEST(ReadPly, FloatListCount) {
  expect_ply_error(
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list float int vertex_indices\n"
      "end_header\n",
      {"not an integer type"});
}
TEST(ReadPly, BadElementCount) {
  expect_ply_error("ply\nformat ascii 1.0\nelement vertex many\nend_header\n",
                   {"bad element count", "'many'"});
}

TEST(ReadPly, TruncatedAscii) {
  expect_ply_error("ply\nformat ascii 1.0\n" + kTriHeader + "0 0 0\n1 0 0\n",
                   {"truncated", "header says 3 vertices, file ends after 2"});
}

TEST(ReadPly, TruncatedAsciiFaces) {
  expect_ply_error("ply\nformat ascii 1.0\n" + kTriHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n",
                   {"truncated", "1 faces, file ends after 0"});
}

TEST(ReadPly, TruncatedBinaryVertices) {
  PlyData d(Encoding::Little);
  d.put("float", 0).put("float", 0).put("float", 0).put("float", 1);  // 1 1/3 vertices
  expect_ply_error("ply\nformat binary_little_endian 1.0\n" + kTriHeader + d.bytes(),
                   {"truncated", "3 vertices", "16 bytes"});
}

TEST(ReadPly, TruncatedBinaryFaces) {
  PlyData d(Encoding::Little);
  for (int i = 0; i < 9; ++i) d.put("float", i);
  d.put("uchar", 3).put("int", 0).put("int", 1);  // one index short
  expect_ply_error("ply\nformat binary_little_endian 1.0\n" + kTriHeader + d.bytes(),
                   {"truncated", "header says 1 faces, file ends after 0"});
}

// Faces first, with lists longer than their shortest: the vertices after them
// fit the header's size check but not the bytes that are left.
TEST(ReadPly, TruncatedBinaryVerticesAfterLongFaceLists) {
  PlyData d(Encoding::Little);
  d.put("uchar", 8);
  for (int i = 0; i < 8; ++i) d.put("int", i % 3);
  for (int i = 0; i < 6; ++i) d.put("float", i);  // 2 of 3 vertices
  expect_ply_error(
      "ply\nformat binary_little_endian 1.0\nelement face 1\n"
      "property list uchar int vertex_indices\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n" +
          d.bytes(),
      {"truncated", "3 vertices", "24 bytes are left"});
}

TEST(ReadPly, AbsurdBinaryCountFailsFastWithoutAllocating) {
  const auto start = std::chrono::steady_clock::now();
  expect_ply_error(
      "ply\nformat binary_little_endian 1.0\nelement vertex 1099511627776\n"
      "property double x\nproperty double y\nproperty double z\nend_header\n"
      "0123456789",
      {"truncated", "1099511627776 vertices", "10 bytes"});
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

TEST(ReadPly, AbsurdAsciiCountFailsFastWithoutAllocating) {
  const auto start = std::chrono::steady_clock::now();
  expect_ply_error(
      "ply\nformat ascii 1.0\nelement vertex 1099511627776\nproperty double x\n"
      "property double y\nproperty double z\nelement face 1099511627776\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0\n",
      {"truncated", "1099511627776 vertices", "after 1"});
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

TEST(ReadPly, IndexOutOfRangeAscii) {
  expect_ply_error("ply\nformat ascii 1.0\n" + kTriHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n",
                   {"face 0", "vertex index 9", "out of range", "3 vertices"});
}

TEST(ReadPly, IndexOutOfRangeBinary) {
  PlyData d(Encoding::Big);
  for (int i = 0; i < 9; ++i) d.put("float", i);
  d.put("uchar", 3).put("int", 0).put("int", 3).put("int", 1);
  expect_ply_error("ply\nformat binary_big_endian 1.0\n" + kTriHeader + d.bytes(),
                   {"face 0", "vertex index 3", "out of range"});
}

TEST(ReadPly, NegativeIndexBinary) {
  PlyData d(Encoding::Little);
  for (int i = 0; i < 9; ++i) d.put("float", i);
  d.put("uchar", 3).put("int", 0).put("int", -2).put("int", 1);
  expect_ply_error("ply\nformat binary_little_endian 1.0\n" + kTriHeader + d.bytes(),
                   {"face 0", "-2", "negative"});
}

TEST(ReadPly, FaceWithTwoVerticesBinary) {
  PlyData d(Encoding::Little);
  for (int i = 0; i < 9; ++i) d.put("float", i);
  d.put("uchar", 2).put("int", 0).put("int", 1);
  expect_ply_error("ply\nformat binary_little_endian 1.0\n" + kTriHeader + d.bytes(),
                   {"face 0", "2 vertices", "at least 3"});
}

TEST(ReadPly, NonNumericAsciiCoordinate) {
  expect_ply_error("ply\nformat ascii 1.0\n" + kTriHeader + "0 0 0\n1 oops 0\n0 1 0\n3 0 1 2\n",
                   {"line 11", "vertex 1", "'oops'"});
}

TEST(ReadPly, NonNumericAsciiIndex) {
  expect_ply_error("ply\nformat ascii 1.0\n" + kTriHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n",
                   {"face 0", "'2.5'"});
}

}  // namespace
