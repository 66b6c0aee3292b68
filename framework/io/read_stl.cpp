// STL reader, ASCII and binary. STL stores every facet's corners separately;
// corners with exactly equal coordinates are welded (open-addressing hash on
// the coordinate bits) so the soup has shared vertices and connectivity.
#include <bit>
#include <cstring>
#include <vector>

#include <fmt/format.h>

#include "framework/io/read_mesh.h"
#include "framework/io/reader_support.h"

namespace tailor::io {
namespace detail {
namespace {

/// Maps coordinates to vertex ids, adding a point for each new position.
/// -0.0 and 0.0 are the same position; NaNs with equal bits weld too.
class VertexWelder {
 public:
  VertexWelder(std::vector<std::array<double, 3>>& points, std::size_t expected) : points_(points) {
    std::size_t cap = 16;
    while (cap < 2 * expected) cap *= 2;
    table_.assign(cap, -1);
  }

  std::int64_t id(double x, double y, double z) {
    // Adding 0.0 turns -0.0 into +0.0 and leaves every other value alone.
    const std::array<double, 3> p{x + 0.0, y + 0.0, z + 0.0};
    if (2 * (points_.size() + 1) > table_.size()) grow();
    const std::size_t mask = table_.size() - 1;
    for (std::size_t slot = hash(p) & mask;; slot = (slot + 1) & mask) {
      const std::int64_t v = table_[slot];
      if (v < 0) {
        table_[slot] = static_cast<std::int64_t>(points_.size());
        points_.push_back(p);
        return table_[slot];
      }
      if (same(points_[static_cast<std::size_t>(v)], p)) return v;
    }
  }

 private:
  static std::uint64_t bits(double d) { return std::bit_cast<std::uint64_t>(d); }
  static bool same(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return bits(a[0]) == bits(b[0]) && bits(a[1]) == bits(b[1]) && bits(a[2]) == bits(b[2]);
  }
  static std::size_t hash(const std::array<double, 3>& p) {
    std::uint64_t h = bits(p[0]) * 0x9E3779B97F4A7C15ull;
    h = (h ^ (h >> 29) ^ bits(p[1])) * 0xBF58476D1CE4E5B9ull;
    h = (h ^ (h >> 32) ^ bits(p[2])) * 0x94D049BB133111EBull;
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
  void grow() {
    std::vector<std::int64_t> old(table_.size() * 2, -1);
    old.swap(table_);
    const std::size_t mask = table_.size() - 1;
    for (const std::int64_t v : old) {
      if (v < 0) continue;
      std::size_t slot = hash(points_[static_cast<std::size_t>(v)]) & mask;
      while (table_[slot] >= 0) slot = (slot + 1) & mask;
      table_[slot] = v;
    }
  }

  std::vector<std::array<double, 3>>& points_;
  std::vector<std::int64_t> table_;
};

std::uint32_t load_u32_le(const char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
  return v;
}
float load_f32_le(const char* p) { return std::bit_cast<float>(load_u32_le(p)); }

mesh::PolygonSoup parse_binary_stl(const std::string& path, std::string_view data) {
  if (data.size() < 84)
    fail(path, fmt::format("truncated: a binary STL needs at least 84 bytes, the file has {}",
                           data.size()));
  const std::uint64_t n = load_u32_le(data.data() + 80);
  const std::uint64_t need = 84 + 50 * n;
  if (need > data.size())
    fail(path, fmt::format("truncated: header says {} facets ({} bytes), but the file has {} bytes",
                           n, need, data.size()));
  mesh::PolygonSoup soup;
  soup.source = path;
  reserve_large(soup.points, n / 2 + 3);
  reserve_large(soup.face_offsets, n + 1);
  reserve_large(soup.face_vertices, 3 * n);
  VertexWelder weld(soup.points, n / 2 + 3);
  const char* p = data.data() + 84;
  for (std::uint64_t f = 0; f < n; ++f, p += 50) {
    std::int64_t tri[3];
    for (int k = 0; k < 3; ++k) {
      const char* q = p + 12 + 12 * k;  // skip the normal
      tri[k] = weld.id(load_f32_le(q), load_f32_le(q + 4), load_f32_le(q + 8));
    }
    soup.add_face(tri, 3);
  }
  return soup;
}

mesh::PolygonSoup parse_ascii_stl(const std::string& path, std::string_view data) {
  TextCursor c(data, /*hash_comments=*/false);
  mesh::PolygonSoup soup;
  soup.source = path;
  VertexWelder weld(soup.points, data.size() / 200);
  std::vector<std::int64_t> face;

  const std::string_view first = c.token();
  if (!iequals(first, "solid"))
    fail(path, fmt::format("bad header: expected 'solid', got {}", quote(first)));
  c.skip_line();  // the solid's name

  std::size_t f = 0;
  auto need = [&](const char* what) {
    const std::string_view t = c.token();
    if (t.empty()) fail(path, fmt::format("truncated: file ends inside facet {}", f));
    if (what && !iequals(t, what))
      fail(path,
           fmt::format("line {}: facet {}: expected '{}', got {}", c.line(), f, what, quote(t)));
    return t;
  };
  auto number = [&]() {
    const std::string_view t = need(nullptr);
    double d = 0;
    if (!parse_double(t, d))
      fail(path,
           fmt::format("line {}: facet {}: expected a number, got {}", c.line(), f, quote(t)));
    return d;
  };

  for (;;) {
    const std::string_view t = c.token();
    if (t.empty()) break;  // a missing "endsolid" is tolerated
    if (iequals(t, "endsolid")) {
      c.skip_line();
      const std::string_view again = c.token();
      if (again.empty()) break;
      if (!iequals(again, "solid"))
        fail(path, fmt::format("line {}: expected 'solid' or the end of the file, got {}", c.line(),
                               quote(again)));
      c.skip_line();  // several solids in one file
      continue;
    }
    if (!iequals(t, "facet"))
      fail(path,
           fmt::format("line {}: expected 'facet' or 'endsolid', got {}", c.line(), quote(t)));
    need("normal");
    for (int k = 0; k < 3; ++k) number();
    need("outer");
    need("loop");
    face.clear();
    for (;;) {
      const std::string_view w = need(nullptr);
      if (iequals(w, "endloop")) break;
      if (!iequals(w, "vertex"))
        fail(path, fmt::format("line {}: facet {}: expected 'vertex' or 'endloop', got {}",
                               c.line(), f, quote(w)));
      const double x = number();
      const double y = number();
      const double z = number();
      face.push_back(weld.id(x, y, z));
    }
    if (face.size() < 3)
      fail(path, fmt::format("line {}: facet {} has {} vertices (at least 3 needed)", c.line(), f,
                             face.size()));
    need("endfacet");
    soup.add_face(face.data(), face.size());
    ++f;
  }
  return soup;
}

}  // namespace

bool is_binary_stl_size(std::string_view data) {
  if (data.size() < 84) return false;
  return 84 + 50 * static_cast<std::uint64_t>(load_u32_le(data.data() + 80)) == data.size();
}

bool starts_with_solid(std::string_view data) {
  TextCursor c(data, false);
  return iequals(c.token(), "solid");
}

mesh::PolygonSoup parse_stl(const std::string& path, std::string_view data) {
  if (data.empty()) fail(path, "empty file");
  if (is_binary_stl_size(data)) return parse_binary_stl(path, data);
  // Many binary files start with "solid" too; text never holds NUL bytes.
  const bool text = !looks_binary(data);
  if (starts_with_solid(data) && text) return parse_ascii_stl(path, data);
  if (text) fail(path, "bad header: neither an ASCII STL (starting with 'solid') nor a binary STL");
  return parse_binary_stl(path, data);
}

}  // namespace detail

mesh::PolygonSoup read_stl(const std::string& path) {
  const detail::FileBuffer file = detail::load_file(path);
  return detail::parse_stl(path, file.view());
}

}  // namespace tailor::io
