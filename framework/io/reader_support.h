// Internal helpers shared by the mesh readers: loading a file into memory,
// one-line ReadError messages, a fast whitespace tokenizer over a buffer, and
// std::from_chars based number parsing. Not part of the public io API.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "framework/mesh/polygon_soup.h"

namespace tailor::io::detail {

/// Throws tailor::ReadError("<path>: <problem>").
[[noreturn]] void fail(const std::string& path, const std::string& problem);

/// A whole file in memory (move-only). Large files live in an anonymous
/// mapping that asks for transparent huge pages: on small VMs, faulting in
/// 4 KiB pages one by one costs more than parsing.
class FileBuffer {
 public:
  FileBuffer() = default;
  FileBuffer(FileBuffer&& other) noexcept;
  FileBuffer& operator=(FileBuffer&& other) noexcept;
  FileBuffer(const FileBuffer&) = delete;
  FileBuffer& operator=(const FileBuffer&) = delete;
  ~FileBuffer();

  std::string_view view() const {
    return mapped_ ? std::string_view(mapped_, size_) : std::string_view(small_);
  }

 private:
  friend FileBuffer load_file(const std::string& path);
  std::string small_;            // small files and pipes
  char* mapped_ = nullptr;       // or a private anonymous mapping
  std::size_t mapped_size_ = 0;  // bytes mapped (>= size_)
  std::size_t size_ = 0;         // bytes of file data in the mapping
};

/// The largest mesh file read (a regular file; checked from its size before
/// reading), and the most read from a device or pipe.
inline constexpr std::size_t kMaxMeshFileBytes = std::size_t{16} << 30;
inline constexpr std::size_t kMaxStreamBytes = std::size_t{1} << 30;

/// The whole file. Throws ReadError when it is missing, a directory,
/// unreadable, larger than kMaxMeshFileBytes (a device or pipe: giving more
/// than kMaxStreamBytes), or starts with 4096 zero bytes (/dev/zero, a wiped
/// or sparse file: refused before the rest is read). An empty file gives an
/// empty view.
FileBuffer load_file(const std::string& path);

/// Advises the kernel to back [data, data + bytes) with transparent huge
/// pages where it is 2 MiB aligned; call it on freshly reserved, untouched
/// vector storage before filling it. A no-op for small ranges.
void advise_huge_pages(const void* data, std::size_t bytes);

/// v.reserve(n) followed by advise_huge_pages on the new storage.
template <class T>
void reserve_large(std::vector<T>& v, std::size_t n) {
  if (n <= v.capacity()) return;
  v.reserve(n);
  advise_huge_pages(v.data(), n * sizeof(T));
}

/// A token quoted for an error message: at most 24 characters, control and
/// non-ASCII bytes shown as \xNN.
std::string quote(std::string_view token);

/// Parses a whole token as a double ("nan", "inf", a leading '+' and
/// out-of-range exponents are accepted). False if it is not a number.
bool parse_double(std::string_view token, double& out);
/// Parses a whole token as a decimal integer (a leading '+' is accepted).
bool parse_int(std::string_view token, std::int64_t& out);

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}
inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/// A cursor over a text buffer that yields whitespace-separated tokens and
/// counts lines. With hash_comments, '#' starts a comment to the end of line.
class TextCursor {
 public:
  TextCursor(std::string_view text, bool hash_comments, std::int64_t first_line = 1)
      : p_(text.data()),
        end_(text.data() + text.size()),
        line_(first_line),
        hash_comments_(hash_comments) {}

  /// Skips whitespace, newlines and comments.
  void skip_space() {
    while (p_ != end_) {
      const char c = *p_;
      if (c == '\n') {
        ++line_;
        ++p_;
      } else if (is_blank(c)) {
        ++p_;
      } else if (hash_comments_ && c == '#') {
        skip_to_eol();
      } else {
        break;
      }
    }
  }
  /// The next token (empty at the end of the buffer).
  std::string_view token() {
    skip_space();
    const char* start = p_;
    while (p_ != end_ && !is_space(*p_) && !(hash_comments_ && *p_ == '#')) ++p_;
    return {start, static_cast<std::size_t>(p_ - start)};
  }
  /// True if only blanks (or a comment) remain on the current line.
  bool line_is_empty() {
    while (p_ != end_ && is_blank(*p_)) ++p_;
    return p_ == end_ || *p_ == '\n' || (hash_comments_ && *p_ == '#');
  }
  /// Moves to the start of the next line.
  void skip_line() {
    skip_to_eol();
    if (p_ != end_) {
      ++p_;
      ++line_;
    }
  }
  bool at_end() const { return p_ == end_; }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  std::int64_t line() const { return line_; }
  const char* position() const { return p_; }

 private:
  void skip_to_eol() {
    while (p_ != end_ && *p_ != '\n') ++p_;
  }
  const char* p_;
  const char* end_;
  std::int64_t line_;
  bool hash_comments_;
};

/// Number of bytes of a UTF-8 byte order mark at the start of text (0 or 3).
inline std::size_t bom_length(std::string_view text) {
  return text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
}

/// True if text holds bytes that never occur in a text mesh file (NUL and
/// other control characters) within its first `probe` bytes.
bool looks_binary(std::string_view text, std::size_t probe = 512);

/// Case-insensitive ASCII comparison.
bool iequals(std::string_view a, std::string_view b);

/// True if token is an OFF header keyword ("OFF", "COFF", "STNOFF", ...).
bool is_off_keyword(std::string_view token);

/// True if data has the size of a binary STL: 84 + 50 * (uint32 at byte 80).
bool is_binary_stl_size(std::string_view data);
/// True if the first token is "solid" (any case).
bool starts_with_solid(std::string_view data);

// Format parsers over an in-memory file; `path` is used for messages and as
// PolygonSoup::source. They are what read_off & co. call after load_file.
mesh::PolygonSoup parse_off(const std::string& path, std::string_view data);
mesh::PolygonSoup parse_obj(const std::string& path, std::string_view data);
mesh::PolygonSoup parse_ply(const std::string& path, std::string_view data);
mesh::PolygonSoup parse_stl(const std::string& path, std::string_view data);

}  // namespace tailor::io::detail
