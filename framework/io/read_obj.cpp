// Wavefront OBJ reader: `v` and `f` statements (all slash forms, negative
// relative indices, polygons), '\' line continuation, CRLF line endings;
// every other statement is ignored.
#include <algorithm>
#include <cstring>

#include <fmt/format.h>

#include "framework/io/read_mesh.h"
#include "framework/io/reader_support.h"

namespace tailor::io {
namespace detail {
namespace {

/// Splits a line into blank-separated tokens, one at a time.
class LineTokens {
 public:
  explicit LineTokens(std::string_view line) : p_(line.data()), end_(line.data() + line.size()) {}
  std::string_view next() {
    while (p_ != end_ && is_blank(*p_)) ++p_;
    const char* start = p_;
    while (p_ != end_ && !is_blank(*p_)) ++p_;
    return {start, static_cast<std::size_t>(p_ - start)};
  }

 private:
  const char* p_;
  const char* end_;
};

/// The rest of a face vertex reference after the vertex index: "", "/vt",
/// "//vn" or "/vt/vn" (numbers may be negative).
bool valid_reference_tail(std::string_view tail) {
  if (tail.empty()) return true;
  if (tail[0] != '/') return false;
  int slashes = 0;
  for (const char ch : tail) {
    if (ch == '/') {
      if (++slashes > 2) return false;
    } else if (!((ch >= '0' && ch <= '9') || ch == '-' || ch == '+')) {
      return false;
    }
  }
  return true;
}

}  // namespace

mesh::PolygonSoup parse_obj(const std::string& path, std::string_view data) {
  data.remove_prefix(bom_length(data));
  if (std::all_of(data.begin(), data.end(), is_space)) fail(path, "empty file");

  mesh::PolygonSoup soup;
  soup.source = path;
  // A guess (typical files have ~60 bytes per vertex, faces included) that
  // needs no trust in the content; vectors grow past it as needed.
  reserve_large(soup.points, data.size() / 64);

  std::string joined;  // only used for lines continued with '\'
  std::vector<std::int64_t> face;
  std::int64_t line_no = 0;
  const char* p = data.data();
  const char* const end = p + data.size();
  while (p != end) {
    // Cut the next logical line, joining '\' continuations.
    ++line_no;
    const std::int64_t first_line = line_no;
    const char* nl =
        static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    const char* line_end = nl ? nl : end;
    std::string_view line(p, static_cast<std::size_t>(line_end - p));
    p = nl ? nl + 1 : end;
    while (!line.empty() && is_blank(line.back())) line.remove_suffix(1);
    if (!line.empty() && line.back() == '\\') {
      joined.assign(line.substr(0, line.size() - 1));
      while (p != end) {
        ++line_no;
        nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
        line_end = nl ? nl : end;
        std::string_view more(p, static_cast<std::size_t>(line_end - p));
        p = nl ? nl + 1 : end;
        while (!more.empty() && is_blank(more.back())) more.remove_suffix(1);
        const bool again = !more.empty() && more.back() == '\\';
        if (again) more.remove_suffix(1);
        joined += ' ';
        joined += more;
        if (!again) break;
      }
      line = joined;
    }

    LineTokens tokens(line);
    const std::string_view keyword = tokens.next();
    if (keyword == "v") {
      std::array<double, 3> xyz;
      for (int k = 0; k < 3; ++k) {
        const std::string_view t = tokens.next();
        if (t.empty())
          fail(path, fmt::format("line {}: vertex {} has {} coordinates (3 needed)", first_line,
                                 soup.points.size(), k));
        if (!parse_double(t, xyz[k]))
          fail(path, fmt::format("line {}: vertex {}: expected a number, got {}", first_line,
                                 soup.points.size(), quote(t)));
      }
      soup.points.push_back(xyz);  // w or vertex colors after x y z are ignored
    } else if (keyword == "f") {
      const std::size_t f = soup.n_faces();
      const auto nv = static_cast<std::int64_t>(soup.points.size());
      face.clear();
      for (std::string_view t = tokens.next(); !t.empty(); t = tokens.next()) {
        if (t[0] == '#') break;  // trailing comment
        const std::size_t slash = std::min(t.find('/'), t.size());
        std::int64_t index = 0;
        if (!parse_int(t.substr(0, slash), index) || !valid_reference_tail(t.substr(slash)))
          fail(path,
               fmt::format("line {}: face {}: bad vertex reference {}", first_line, f, quote(t)));
        if (index == 0)
          fail(path, fmt::format("line {}: face {} uses vertex index 0 (OBJ indices start at 1)",
                                 first_line, f));
        if (index < 0) {
          // Relative: -1 is the latest vertex defined so far.
          if (index < -nv)  // not -index > nv: negating INT64_MIN is undefined
            fail(path, fmt::format("line {}: face {} uses relative vertex index {} but only {} "
                                   "vertices precede it (out of range)",
                                   first_line, f, index, nv));
          face.push_back(nv + index);
        } else {
          face.push_back(index - 1);  // checked once all vertices are known
        }
      }
      if (face.size() < 3)
        fail(path, fmt::format("line {}: face {} has {} vertices (at least 3 needed)", first_line,
                               f, face.size()));
      soup.add_face(face.data(), face.size());
    }
    // Everything else (vt, vn, vp, g, o, s, usemtl, mtllib, l, p, comments) is ignored.
  }

  if (soup.points.empty() && soup.n_faces() == 0) fail(path, "no vertices found (empty OBJ file?)");
  // Positive indices may refer to vertices defined later; check them now.
  const auto nv = static_cast<std::int64_t>(soup.points.size());
  const auto bad = std::find_if(soup.face_vertices.begin(), soup.face_vertices.end(),
                                [nv](std::int64_t i) { return i >= nv; });
  if (bad != soup.face_vertices.end()) {
    const auto at = bad - soup.face_vertices.begin();
    const auto f = std::upper_bound(soup.face_offsets.begin(), soup.face_offsets.end(), at) -
                   soup.face_offsets.begin() - 1;
    fail(path, fmt::format("face {} uses vertex index {} but there are only {} vertices (out of "
                           "range)",
                           f, *bad + 1, nv));
  }
  return soup;
}

}  // namespace detail

mesh::PolygonSoup read_obj(const std::string& path) {
  const detail::FileBuffer file = detail::load_file(path);
  return detail::parse_obj(path, file.view());
}

}  // namespace tailor::io
