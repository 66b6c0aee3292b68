// read_mesh: picks the reader by file extension, or by sniffing the content
// when the extension is not one of .off .obj .ply .stl.
#include "framework/io/read_mesh.h"

#include <algorithm>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

#include "framework/io/reader_support.h"

namespace tailor::io {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return ext;
}

/// True if some line in the first 64 KiB starts with "v " (an OBJ vertex).
bool has_obj_vertex_line(std::string_view data) {
  data = data.substr(0, 1 << 16);
  std::size_t pos = 0;
  while (pos < data.size()) {
    while (pos < data.size() && detail::is_blank(data[pos])) ++pos;
    if (pos + 1 < data.size() && data[pos] == 'v' && detail::is_blank(data[pos + 1])) return true;
    pos = data.find('\n', pos);
    if (pos == std::string_view::npos) break;
    ++pos;
  }
  return false;
}

}  // namespace

mesh::PolygonSoup read_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".off") return read_off(path);
  if (ext == ".obj") return read_obj(path);
  if (ext == ".ply") return read_ply(path);
  if (ext == ".stl") return read_stl(path);

  const detail::FileBuffer file = detail::load_file(path);
  const std::string_view data = file.view();
  std::string_view text = data;
  if (std::all_of(text.begin(), text.end(), detail::is_space)) detail::fail(path, "empty file");
  text.remove_prefix(detail::bom_length(text));
  const bool binary = detail::looks_binary(text, 4096);
  const std::size_t start = std::min(text.find_first_not_of(" \t\r\n\v\f"), text.size());
  const std::string_view head = text.substr(start, std::min<std::size_t>(text.size() - start, 64));
  const std::string_view first_token =
      head.substr(0, std::min(head.find_first_of(" \t\r\n\v\f#"), head.size()));

  if (text.substr(0, 4) == "ply\n" || text.substr(0, 5) == "ply\r\n")
    return detail::parse_ply(path, data);
  // OFF files may start with '#' comments.
  detail::TextCursor off_cursor(text.substr(0, 1 << 16), /*hash_comments=*/true);
  if (detail::is_off_keyword(off_cursor.token())) return detail::parse_off(path, data);
  if (detail::is_binary_stl_size(data)) return detail::parse_stl(path, data);
  if (!binary && detail::iequals(first_token, "solid")) return detail::parse_stl(path, data);
  if (!binary && has_obj_vertex_line(text)) return detail::parse_obj(path, data);
  detail::fail(path, fmt::format("unknown mesh format: extension {} is not .off, .obj, .ply or "
                                 ".stl and the content is not recognized",
                                 ext.empty() ? std::string("(none)") : detail::quote(ext)));
}

}  // namespace tailor::io
