// PLY reader (ascii, binary_little_endian, binary_big_endian). Reads vertex
// x, y, z of any numeric type and the face list `vertex_indices` (or
// `vertex_index`) with any integer count and index type; every other element
// and property is skipped. Binary data is decoded from memory with memcpy.
#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "framework/io/read_mesh.h"
#include "framework/io/reader_support.h"

namespace tailor::io {
namespace detail {
namespace {

enum class PlyType : std::uint8_t {
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Int64,
  UInt64,
  Float32,
  Float64
};

std::optional<PlyType> parse_type(std::string_view s) {
  if (s == "char" || s == "int8") return PlyType::Int8;
  if (s == "uchar" || s == "uint8") return PlyType::UInt8;
  if (s == "short" || s == "int16") return PlyType::Int16;
  if (s == "ushort" || s == "uint16") return PlyType::UInt16;
  if (s == "int" || s == "int32") return PlyType::Int32;
  if (s == "uint" || s == "uint32") return PlyType::UInt32;
  if (s == "long" || s == "int64") return PlyType::Int64;
  if (s == "ulong" || s == "uint64") return PlyType::UInt64;
  if (s == "float" || s == "float32") return PlyType::Float32;
  if (s == "double" || s == "float64") return PlyType::Float64;
  return std::nullopt;
}

std::size_t size_of(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8:
      return 1;
    case PlyType::Int16:
    case PlyType::UInt16:
      return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32:
      return 4;
    case PlyType::Int64:
    case PlyType::UInt64:
    case PlyType::Float64:
      return 8;
  }
  return 0;
}

bool is_integer(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

struct Property {
  std::string name;
  PlyType type = PlyType::Float32;  // value type (item type for lists)
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
  std::int64_t line = 0;  // header line, for messages

  bool has_list() const {
    return std::any_of(props.begin(), props.end(), [](const Property& p) { return p.is_list; });
  }
  /// Bytes of one element in binary, counting lists as empty.
  std::size_t min_binary_size() const {
    std::size_t n = 0;
    for (const Property& p : props) n += size_of(p.is_list ? p.count_type : p.type);
    return n;
  }
  int find(std::string_view prop_name) const {
    for (std::size_t i = 0; i < props.size(); ++i)
      if (props[i].name == prop_name) return static_cast<int>(i);
    return -1;
  }
};

enum class Format { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct Header {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;  // first byte after the end_header line
  std::int64_t data_line = 1;   // line number of the first data line (ascii)
};

std::vector<std::string_view> split_blanks(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

Header parse_header(const std::string& path, std::string_view data) {
  Header h;
  std::size_t pos = 0;
  std::int64_t line_no = 0;
  bool have_format = false;
  bool ended = false;
  while (pos < data.size()) {
    const std::size_t nl = data.find('\n', pos);
    const std::size_t line_end = nl == std::string_view::npos ? data.size() : nl;
    std::string_view line = data.substr(pos, line_end - pos);
    pos = nl == std::string_view::npos ? data.size() : nl + 1;
    ++line_no;
    while (!line.empty() && is_blank(line.back())) line.remove_suffix(1);

    if (line_no == 1) {
      if (line != "ply") fail(path, "bad header: missing 'ply' magic on the first line");
      continue;
    }
    const auto words = split_blanks(line);
    if (words.empty()) continue;
    const std::string_view key = words[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      ended = true;
      break;
    }
    if (key == "format") {
      if (words.size() < 2) fail(path, fmt::format("bad header: line {}: format missing", line_no));
      if (words[1] == "ascii")
        h.format = Format::Ascii;
      else if (words[1] == "binary_little_endian")
        h.format = Format::BinaryLittleEndian;
      else if (words[1] == "binary_big_endian")
        h.format = Format::BinaryBigEndian;
      else
        fail(path, fmt::format("bad header: line {}: unknown format {}", line_no, quote(words[1])));
      have_format = true;
    } else if (key == "element") {
      if (words.size() != 3)
        fail(path, fmt::format("bad header: line {}: expected 'element <name> <count>'", line_no));
      Element e;
      e.name = std::string(words[1]);
      e.line = line_no;
      std::int64_t count = 0;
      if (!parse_int(words[2], count) || count < 0)
        fail(path,
             fmt::format("bad header: line {}: bad element count {}", line_no, quote(words[2])));
      e.count = static_cast<std::uint64_t>(count);
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty())
        fail(path, fmt::format("bad header: line {}: property before any element", line_no));
      Property p;
      if (words.size() >= 2 && words[1] == "list") {
        if (words.size() != 5)
          fail(path, fmt::format("bad header: line {}: expected 'property list <count type> "
                                 "<item type> <name>'",
                                 line_no));
        const auto ct = parse_type(words[2]);
        const auto it = parse_type(words[3]);
        if (!ct || !it)
          fail(path, fmt::format("bad header: line {}: unknown property type {}", line_no,
                                 quote(ct ? words[3] : words[2])));
        if (!is_integer(*ct))
          fail(path, fmt::format("bad header: line {}: list count type {} is not an integer type",
                                 line_no, quote(words[2])));
        p.is_list = true;
        p.count_type = *ct;
        p.type = *it;
        p.name = std::string(words[4]);
      } else {
        if (words.size() != 3)
          fail(path,
               fmt::format("bad header: line {}: expected 'property <type> <name>'", line_no));
        const auto t = parse_type(words[1]);
        if (!t)
          fail(path, fmt::format("bad header: line {}: unknown property type {}", line_no,
                                 quote(words[1])));
        p.type = *t;
        p.name = std::string(words[2]);
      }
      h.elements.back().props.push_back(std::move(p));
    } else {
      fail(path, fmt::format("bad header: line {}: unknown keyword {}", line_no, quote(key)));
    }
  }
  if (!ended) fail(path, "bad header: no 'end_header' line (truncated header?)");
  if (!have_format) fail(path, "bad header: no 'format' line");
  h.data_offset = pos;
  h.data_line = line_no + 1;
  return h;
}

std::string plural(const Element& e) {
  if (e.name == "vertex") return "vertices";
  if (e.name == "face") return "faces";
  return fmt::format("'{}' elements", e.name);
}
std::string singular(const Element& e) {
  if (e.name == "vertex" || e.name == "face") return e.name;
  return fmt::format("'{}' element", e.name);
}

// ---- binary decoding ------------------------------------------------------

template <std::size_t N>
struct UIntOfSize;
template <>
struct UIntOfSize<1> {
  using type = std::uint8_t;
};
template <>
struct UIntOfSize<2> {
  using type = std::uint16_t;
};
template <>
struct UIntOfSize<4> {
  using type = std::uint32_t;
};
template <>
struct UIntOfSize<8> {
  using type = std::uint64_t;
};

inline std::uint8_t bswap(std::uint8_t v) { return v; }
inline std::uint16_t bswap(std::uint16_t v) { return __builtin_bswap16(v); }
inline std::uint32_t bswap(std::uint32_t v) { return __builtin_bswap32(v); }
inline std::uint64_t bswap(std::uint64_t v) { return __builtin_bswap64(v); }

template <class T, bool Swap>
inline T load(const char* p) {
  using U = typename UIntOfSize<sizeof(T)>::type;
  U u;
  std::memcpy(&u, p, sizeof u);
  if constexpr (Swap) u = bswap(u);
  T v;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

template <bool Swap>
inline double load_double(const char* p, PlyType t) {
  switch (t) {
    case PlyType::Int8:
      return load<std::int8_t, Swap>(p);
    case PlyType::UInt8:
      return load<std::uint8_t, Swap>(p);
    case PlyType::Int16:
      return load<std::int16_t, Swap>(p);
    case PlyType::UInt16:
      return load<std::uint16_t, Swap>(p);
    case PlyType::Int32:
      return load<std::int32_t, Swap>(p);
    case PlyType::UInt32:
      return load<std::uint32_t, Swap>(p);
    case PlyType::Int64:
      return static_cast<double>(load<std::int64_t, Swap>(p));
    case PlyType::UInt64:
      return static_cast<double>(load<std::uint64_t, Swap>(p));
    case PlyType::Float32:
      return load<float, Swap>(p);
    case PlyType::Float64:
      return load<double, Swap>(p);
  }
  return 0;
}

/// Loads an integer; uint64 values above INT64_MAX become INT64_MAX (they are
/// out of range as indices or counts anyway). \pre is_integer(t).
template <bool Swap>
inline std::int64_t load_int(const char* p, PlyType t) {
  switch (t) {
    case PlyType::Int8:
      return load<std::int8_t, Swap>(p);
    case PlyType::UInt8:
      return load<std::uint8_t, Swap>(p);
    case PlyType::Int16:
      return load<std::int16_t, Swap>(p);
    case PlyType::UInt16:
      return load<std::uint16_t, Swap>(p);
    case PlyType::Int32:
      return load<std::int32_t, Swap>(p);
    case PlyType::UInt32:
      return load<std::uint32_t, Swap>(p);
    case PlyType::Int64:
      return load<std::int64_t, Swap>(p);
    case PlyType::UInt64: {
      const std::uint64_t v = load<std::uint64_t, Swap>(p);
      return v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())
                 ? std::numeric_limits<std::int64_t>::max()
                 : static_cast<std::int64_t>(v);
    }
    case PlyType::Float32:
    case PlyType::Float64:
      break;
  }
  return 0;
}

/// Where the reader finds what it needs in the header.
struct Layout {
  int vertex_element = -1;
  int x = -1, y = -1, z = -1;  // property indices in the vertex element
  int face_element = -1;
  int face_list = -1;  // property index of vertex_indices in the face element
  std::int64_t n_vertices = 0;
  std::vector<int> extra;  // vertex attributes kept (PolygonSoup::vertex_properties)
};

// The per-vertex attributes the reader keeps besides x, y, z.
constexpr std::string_view kVertexAttributes[] = {"red", "green", "blue", "alpha",     "u",
                                                  "v",   "s",     "t",    "texture_u", "texture_v"};

int extra_slot(const Layout& l, int property) {
  for (std::size_t j = 0; j < l.extra.size(); ++j)
    if (l.extra[j] == property) return static_cast<int>(j);
  return -1;
}

Layout find_layout(const std::string& path, const Header& h) {
  Layout l;
  for (std::size_t i = 0; i < h.elements.size(); ++i) {
    if (h.elements[i].name == "vertex" && l.vertex_element < 0)
      l.vertex_element = static_cast<int>(i);
    if (h.elements[i].name == "face" && l.face_element < 0) l.face_element = static_cast<int>(i);
  }
  if (l.vertex_element < 0) fail(path, "bad header: no 'vertex' element");
  const Element& v = h.elements[static_cast<std::size_t>(l.vertex_element)];
  int* axes[3] = {&l.x, &l.y, &l.z};
  const char* names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    *axes[k] = v.find(names[k]);
    if (*axes[k] < 0)
      fail(path, fmt::format("bad header: the vertex element has no '{}' property", names[k]));
    if (v.props[static_cast<std::size_t>(*axes[k])].is_list)
      fail(path, fmt::format("bad header: vertex property '{}' is a list", names[k]));
  }
  if (v.count > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    fail(path, fmt::format("bad header: absurd vertex count {}", v.count));
  l.n_vertices = static_cast<std::int64_t>(v.count);
  for (std::string_view name : kVertexAttributes) {
    const int k = v.find(name);
    if (k >= 0 && !v.props[static_cast<std::size_t>(k)].is_list) l.extra.push_back(k);
  }
  if (l.face_element >= 0) {
    const Element& f = h.elements[static_cast<std::size_t>(l.face_element)];
    l.face_list = f.find("vertex_indices");
    if (l.face_list < 0) l.face_list = f.find("vertex_index");
    if (l.face_list < 0 && f.count > 0)
      fail(path, "bad header: the face element has no 'vertex_indices' list property");
    if (l.face_list >= 0) {
      const Property& p = f.props[static_cast<std::size_t>(l.face_list)];
      if (!p.is_list)
        fail(path, fmt::format("bad header: face property '{}' is not a list", p.name));
      if (!is_integer(p.type))
        fail(path, fmt::format("bad header: face property '{}' has non-integer indices", p.name));
    }
  }
  return l;
}

[[noreturn]] void index_error(const std::string& path, std::uint64_t f, std::int64_t index,
                              std::int64_t nv) {
  if (index < 0) fail(path, fmt::format("face {}: vertex index {} is negative", f, index));
  fail(path, fmt::format("face {}: vertex index {} is out of range (there are {} vertices)", f,
                         index, nv));
}

[[noreturn]] void binary_truncated(const std::string& path, const Element& e, std::uint64_t done) {
  fail(path,
       fmt::format("truncated: header says {} {}, file ends after {}", e.count, plural(e), done));
}

template <class T, bool Swap>
void decode_fixed_vertices(const char* p, std::uint64_t count, std::size_t stride,
                           const std::size_t off[3], std::vector<std::array<double, 3>>& out) {
  reserve_large(out, count);
  out.resize(count);
  for (std::uint64_t i = 0; i < count; ++i, p += stride)
    out[i] = {static_cast<double>(load<T, Swap>(p + off[0])),
              static_cast<double>(load<T, Swap>(p + off[1])),
              static_cast<double>(load<T, Swap>(p + off[2]))};
}

template <bool Swap>
void parse_binary(const std::string& path, std::string_view data, const Header& h, const Layout& l,
                  mesh::PolygonSoup& soup) {
  const char* p = data.data() + h.data_offset;
  const char* const end = data.data() + data.size();

  // Check the counts against the file size before allocating anything.
  std::uint64_t left = static_cast<std::uint64_t>(end - p);
  for (const Element& e : h.elements) {
    const std::uint64_t size = e.min_binary_size();
    if (size == 0) continue;
    if (e.count > left / size)
      fail(path, fmt::format("truncated: header says {} {} ({}{} bytes each), but only {} bytes "
                             "of data follow the header",
                             e.count, plural(e), e.has_list() ? "at least " : "", size,
                             static_cast<std::uint64_t>(end - p)));
    left -= e.count * size;
  }

  for (std::size_t ei = 0; ei < h.elements.size(); ++ei) {
    const Element& e = h.elements[ei];
    const bool is_vertex = static_cast<int>(ei) == l.vertex_element;
    const bool is_face = static_cast<int>(ei) == l.face_element && l.face_list >= 0;

    if (!e.has_list()) {
      // Fixed-size records: one bounds check for the whole block. The check of
      // all counts above took every list at its shortest, so after a list
      // element that was longer the block may no longer fit (the PLY fuzzer
      // read past the end here).
      const std::size_t stride = e.min_binary_size();
      if (stride > 0 && e.count > static_cast<std::uint64_t>(end - p) / stride)
        fail(path, fmt::format("truncated: header says {} {} ({} bytes each), but only {} bytes "
                               "are left for them",
                               e.count, plural(e), stride, static_cast<std::uint64_t>(end - p)));
      if (is_vertex) {
        std::size_t off[3];
        const int axes[3] = {l.x, l.y, l.z};
        for (int k = 0; k < 3; ++k) {
          off[k] = 0;
          for (int j = 0; j < axes[k]; ++j)
            off[k] += size_of(e.props[static_cast<std::size_t>(j)].type);
        }
        const PlyType tx = e.props[static_cast<std::size_t>(l.x)].type;
        const PlyType ty = e.props[static_cast<std::size_t>(l.y)].type;
        const PlyType tz = e.props[static_cast<std::size_t>(l.z)].type;
        if (tx == ty && tx == tz && tx == PlyType::Float32) {
          decode_fixed_vertices<float, Swap>(p, e.count, stride, off, soup.points);
        } else if (tx == ty && tx == tz && tx == PlyType::Float64) {
          decode_fixed_vertices<double, Swap>(p, e.count, stride, off, soup.points);
        } else {
          reserve_large(soup.points, e.count);
          soup.points.resize(e.count);
          const char* q = p;
          for (std::uint64_t i = 0; i < e.count; ++i, q += stride)
            soup.points[i] = {load_double<Swap>(q + off[0], tx), load_double<Swap>(q + off[1], ty),
                              load_double<Swap>(q + off[2], tz)};
        }
        for (std::size_t j = 0; j < l.extra.size(); ++j) {
          std::size_t offset = 0;
          for (int k = 0; k < l.extra[j]; ++k)
            offset += size_of(e.props[static_cast<std::size_t>(k)].type);
          const PlyType type = e.props[static_cast<std::size_t>(l.extra[j])].type;
          std::vector<double>& out = soup.vertex_properties[j];
          out.resize(e.count);
          const char* q = p + offset;
          for (std::uint64_t i = 0; i < e.count; ++i, q += stride)
            out[i] = load_double<Swap>(q, type);
        }
      }
      p += e.count * stride;
      continue;
    }

    // Records with lists: walk property by property.
    if (is_vertex) reserve_large(soup.points, e.count);
    if (is_face) {
      // Reserve only what the remaining bytes could really hold.
      const Property& list = e.props[static_cast<std::size_t>(l.face_list)];
      const std::uint64_t min_face = e.min_binary_size() + 3 * size_of(list.type);
      const std::uint64_t n =
          std::min<std::uint64_t>(e.count, static_cast<std::uint64_t>(end - p) / min_face);
      reserve_large(soup.face_offsets, n + 1);
      reserve_large(soup.face_vertices, 3 * n);
    }
    for (std::uint64_t i = 0; i < e.count; ++i) {
      std::array<double, 3> xyz{0, 0, 0};
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& prop = e.props[k];
        if (!prop.is_list) {
          const std::size_t s = size_of(prop.type);
          if (static_cast<std::size_t>(end - p) < s) binary_truncated(path, e, i);
          if (is_vertex) {
            const int ik = static_cast<int>(k);
            if (ik == l.x) xyz[0] = load_double<Swap>(p, prop.type);
            if (ik == l.y) xyz[1] = load_double<Swap>(p, prop.type);
            if (ik == l.z) xyz[2] = load_double<Swap>(p, prop.type);
            if (const int j = extra_slot(l, ik); j >= 0)
              soup.vertex_properties[static_cast<std::size_t>(j)].push_back(
                  load_double<Swap>(p, prop.type));
          }
          p += s;
          continue;
        }
        const std::size_t cs = size_of(prop.count_type);
        if (static_cast<std::size_t>(end - p) < cs) binary_truncated(path, e, i);
        const std::int64_t n = load_int<Swap>(p, prop.count_type);
        p += cs;
        if (n < 0)
          fail(path, fmt::format("{} {}: negative list length {} for '{}'", singular(e), i, n,
                                 prop.name));
        const std::size_t is = size_of(prop.type);
        if (static_cast<std::uint64_t>(n) > static_cast<std::uint64_t>(end - p) / is)
          binary_truncated(path, e, i);
        if (is_face && static_cast<int>(k) == l.face_list) {
          if (n < 3) fail(path, fmt::format("face {} has {} vertices (at least 3 needed)", i, n));
          for (std::int64_t j = 0; j < n; ++j) {
            const std::int64_t v = load_int<Swap>(p + j * is, prop.type);
            if (v < 0 || v >= l.n_vertices) index_error(path, i, v, l.n_vertices);
            soup.face_vertices.push_back(v);
          }
          soup.face_offsets.push_back(static_cast<std::int64_t>(soup.face_vertices.size()));
        }
        p += static_cast<std::size_t>(n) * is;
      }
      if (is_vertex) soup.points.push_back(xyz);
    }
  }
}

// ---- ascii ----------------------------------------------------------------

void parse_ascii(const std::string& path, std::string_view data, const Header& h, const Layout& l,
                 mesh::PolygonSoup& soup) {
  TextCursor c(data.substr(h.data_offset), /*hash_comments=*/false, h.data_line);
  for (std::size_t ei = 0; ei < h.elements.size(); ++ei) {
    const Element& e = h.elements[ei];
    const bool is_vertex = static_cast<int>(ei) == l.vertex_element;
    const bool is_face = static_cast<int>(ei) == l.face_element && l.face_list >= 0;
    if (e.props.empty()) continue;  // holds no data, whatever its count
    // Every value takes at least two bytes (digit and separator): cap the
    // reservation by what the rest of the file could hold.
    const std::uint64_t cap = (c.remaining() + 1) / (2 * std::max<std::size_t>(e.props.size(), 1));
    const std::uint64_t expect = std::min<std::uint64_t>(e.count, cap);
    if (is_vertex) reserve_large(soup.points, expect);
    if (is_face) {
      reserve_large(soup.face_offsets, expect + 1);
      reserve_large(soup.face_vertices, 3 * expect);
    }
    auto next = [&](std::uint64_t i) {
      const std::string_view t = c.token();
      if (t.empty())
        fail(path, fmt::format("truncated: header says {} {}, file ends after {}", e.count,
                               plural(e), i));
      return t;
    };
    for (std::uint64_t i = 0; i < e.count; ++i) {
      std::array<double, 3> xyz{0, 0, 0};
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& prop = e.props[k];
        const int ik = static_cast<int>(k);
        if (!prop.is_list) {
          const std::string_view t = next(i);
          const int j = is_vertex ? extra_slot(l, ik) : -1;
          if (is_vertex && (ik == l.x || ik == l.y || ik == l.z || j >= 0)) {
            double value = 0;
            if (!parse_double(t, value))
              fail(path, fmt::format("line {}: vertex {}: expected a number for '{}', got {}",
                                     c.line(), i, prop.name, quote(t)));
            if (j >= 0)
              soup.vertex_properties[static_cast<std::size_t>(j)].push_back(value);
            else
              xyz[ik == l.x ? 0 : ik == l.y ? 1 : 2] = value;
          }
          continue;
        }
        const std::string_view t = next(i);
        std::int64_t n = 0;
        if (!parse_int(t, n))
          fail(path, fmt::format("line {}: {} {}: expected the length of list '{}', got {}",
                                 c.line(), singular(e), i, prop.name, quote(t)));
        if (n < 0)
          fail(path, fmt::format("line {}: {} {}: negative list length {} for '{}'", c.line(),
                                 singular(e), i, n, prop.name));
        const bool indices = is_face && ik == l.face_list;
        if (indices && n < 3)
          fail(path,
               fmt::format("line {}: face {} has {} vertices (at least 3 needed)", c.line(), i, n));
        for (std::int64_t j = 0; j < n; ++j) {
          const std::string_view s = next(i);
          if (!indices) continue;
          std::int64_t v = 0;
          if (!parse_int(s, v))
            fail(path, fmt::format("line {}: face {}: expected a vertex index, got {}", c.line(), i,
                                   quote(s)));
          if (v < 0 || v >= l.n_vertices) index_error(path, i, v, l.n_vertices);
          soup.face_vertices.push_back(v);
        }
        if (indices)
          soup.face_offsets.push_back(static_cast<std::int64_t>(soup.face_vertices.size()));
      }
      if (is_vertex) soup.points.push_back(xyz);
    }
  }
}

}  // namespace

mesh::PolygonSoup parse_ply(const std::string& path, std::string_view data) {
  data.remove_prefix(bom_length(data));
  if (data.empty()) fail(path, "empty file");
  const Header header = parse_header(path, data);
  const Layout layout = find_layout(path, header);
  mesh::PolygonSoup soup;
  soup.source = path;
  const Element& vertex = header.elements[static_cast<std::size_t>(layout.vertex_element)];
  for (int k : layout.extra)
    soup.vertex_property_names.push_back(vertex.props[static_cast<std::size_t>(k)].name);
  soup.vertex_properties.resize(layout.extra.size());
  constexpr bool kLittle = std::endian::native == std::endian::little;
  switch (header.format) {
    case Format::Ascii:
      parse_ascii(path, data, header, layout, soup);
      break;
    case Format::BinaryLittleEndian:
      parse_binary<!kLittle>(path, data, header, layout, soup);
      break;
    case Format::BinaryBigEndian:
      parse_binary<kLittle>(path, data, header, layout, soup);
      break;
  }
  return soup;
}

}  // namespace detail

mesh::PolygonSoup read_ply(const std::string& path) {
  const detail::FileBuffer file = detail::load_file(path);
  return detail::parse_ply(path, file.view());
}

}  // namespace tailor::io
