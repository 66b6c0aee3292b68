// OFF reader: "[ST][C][N]OFF" header, vertex/face counts (possibly on the
// header line), one vertex per line (extra values ignored), faces
// "n i1 .. in [color]".
#include <algorithm>

#include <fmt/format.h>

#include "framework/io/read_mesh.h"
#include "framework/io/reader_support.h"

namespace tailor::io {
namespace detail {
namespace {

struct OffHeader {
  bool ok = false;
  bool unsupported = false;  // 4OFF / nOFF (not 3D)
};

/// Recognizes "[ST][C][N][4][n]OFF". The extra per-vertex values of the ST,
/// C and N variants need no count: each vertex line is read up to its end.
OffHeader parse_off_keyword(std::string_view t) {
  OffHeader h;
  std::size_t i = 0;
  if (t.substr(i, 2) == "ST") i += 2;
  if (i < t.size() && t[i] == 'C') ++i;
  if (i < t.size() && t[i] == 'N') ++i;
  if (i < t.size() && (t[i] == '4' || t[i] == 'n')) {
    ++i;
    h.unsupported = true;
  }
  if (t.substr(i) != "OFF") return h;
  h.ok = true;
  return h;
}

}  // namespace

bool is_off_keyword(std::string_view token) { return parse_off_keyword(token).ok; }

mesh::PolygonSoup parse_off(const std::string& path, std::string_view data) {
  data.remove_prefix(bom_length(data));
  TextCursor c(data, /*hash_comments=*/true);
  c.skip_space();
  if (c.at_end()) fail(path, "empty file");

  const std::string_view keyword = c.token();
  const OffHeader header = parse_off_keyword(keyword);
  if (!header.ok)
    fail(path, fmt::format("bad header: expected 'OFF' (or COFF, NOFF, STOFF, ...), got {}",
                           quote(keyword)));
  if (header.unsupported)
    fail(path,
         fmt::format("unsupported OFF variant {}: only 3D vertices are supported", quote(keyword)));

  auto read_count = [&](const char* what) {
    const std::string_view t = c.token();
    if (t.empty()) fail(path, fmt::format("truncated: file ends before the {} count", what));
    if (t == "BINARY") fail(path, "unsupported OFF variant: binary OFF");
    std::int64_t n = 0;
    if (!parse_int(t, n))
      fail(path, fmt::format("bad header: line {}: expected the {} count, got {}", c.line(), what,
                             quote(t)));
    if (n < 0) fail(path, fmt::format("bad header: negative {} count {}", what, n));
    return n;
  };
  const std::int64_t nv = read_count("vertex");
  const std::int64_t nf = read_count("face");
  // The edge count is optional and unused; it is on the same line if present.
  if (!c.line_is_empty()) {
    const std::string_view t = c.token();
    std::int64_t ne = 0;
    if (!parse_int(t, ne))
      fail(path,
           fmt::format("bad header: line {}: expected the edge count, got {}", c.line(), quote(t)));
  }
  c.skip_line();

  mesh::PolygonSoup soup;
  soup.source = path;
  // Never trust the counts for allocation: a vertex line takes at least 6
  // bytes ("0 0 0\n") and a face at least 8 ("3 0 1 2\n"), so the file size
  // bounds what can really be there. Parsing then reports the truncation.
  const std::size_t left = c.remaining() + 1;
  reserve_large(soup.points, static_cast<std::size_t>(std::min<std::uint64_t>(nv, left / 6)));
  reserve_large(soup.face_offsets,
                static_cast<std::size_t>(std::min<std::uint64_t>(nf, left / 8)) + 1);
  reserve_large(soup.face_vertices,
                3 * static_cast<std::size_t>(std::min<std::uint64_t>(nf, left / 8)));

  for (std::int64_t v = 0; v < nv; ++v) {
    std::array<double, 3> p;
    for (int k = 0; k < 3; ++k) {
      const std::string_view t = c.token();
      if (t.empty())
        fail(path, fmt::format("truncated: header says {} vertices, file ends after {}", nv, v));
      if (!parse_double(t, p[k]))
        fail(path,
             fmt::format("line {}: vertex {}: expected a number, got {}", c.line(), v, quote(t)));
    }
    soup.points.push_back(p);
    c.skip_line();  // extra values (colors, normals, texture coordinates)
  }

  for (std::int64_t f = 0; f < nf; ++f) {
    const std::string_view t = c.token();
    if (t.empty())
      fail(path, fmt::format("truncated: header says {} faces, file ends after {}", nf, f));
    std::int64_t n = 0;
    if (!parse_int(t, n))
      fail(path, fmt::format("line {}: face {}: expected the number of vertices, got {}", c.line(),
                             f, quote(t)));
    if (n < 3)
      fail(path,
           fmt::format("line {}: face {} has {} vertices (at least 3 needed)", c.line(), f, n));
    for (std::int64_t j = 0; j < n; ++j) {
      const std::string_view s = c.token();
      if (s.empty())
        fail(path, fmt::format("truncated: header says {} faces, file ends inside face {}", nf, f));
      std::int64_t index = 0;
      if (!parse_int(s, index))
        fail(path, fmt::format("line {}: face {}: expected a vertex index, got {}", c.line(), f,
                               quote(s)));
      if (index < 0)
        fail(path,
             fmt::format("line {}: face {}: vertex index {} is negative", c.line(), f, index));
      if (index >= nv)
        fail(path, fmt::format("line {}: face {}: vertex index {} is out of range (there are {} "
                               "vertices)",
                               c.line(), f, index, nv));
      soup.face_vertices.push_back(index);
    }
    soup.face_offsets.push_back(static_cast<std::int64_t>(soup.face_vertices.size()));
    c.skip_line();  // optional face color
  }
  return soup;
}

}  // namespace detail

mesh::PolygonSoup read_off(const std::string& path) {
  const detail::FileBuffer file = detail::load_file(path);
  return detail::parse_off(path, file.view());
}

}  // namespace tailor::io
