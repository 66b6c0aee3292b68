// Implementation of the shared reader helpers (file loading, messages, number
// parsing).
#include "framework/io/reader_support.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "framework/core/error.h"

namespace tailor::io::detail {

void fail(const std::string& path, const std::string& problem) {
  throw ReadError(path + ": " + problem);
}

std::string load_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(path, fmt::format("cannot open file: {}", std::strerror(errno)));
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail(path, fmt::format("cannot open file: {}", std::strerror(errno)));
  if (S_ISDIR(st.st_mode)) fail(path, "cannot open file: it is a directory");
  std::string data;
  if (S_ISREG(st.st_mode)) {
    // Regular file: one allocation of the exact size, then read it all.
    data.resize(static_cast<std::size_t>(st.st_size));
    std::size_t done = 0;
    while (done < data.size()) {
      const ssize_t n = ::read(fd, data.data() + done, data.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        fail(path, fmt::format("cannot read file: {}", std::strerror(errno)));
      }
      if (n == 0) break;  // the file shrank while we read it
      done += static_cast<std::size_t>(n);
    }
    data.resize(done);
  } else {
    // A pipe or device: read in chunks until the end.
    char buffer[1 << 16];
    for (;;) {
      const ssize_t n = ::read(fd, buffer, sizeof buffer);
      if (n < 0) {
        if (errno == EINTR) continue;
        fail(path, fmt::format("cannot read file: {}", std::strerror(errno)));
      }
      if (n == 0) break;
      data.append(buffer, static_cast<std::size_t>(n));
    }
  }
  return data;
}

std::string quote(std::string_view token) {
  constexpr std::size_t kMax = 24;
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    if (c < 32 || c >= 127 || c == '\'')
      out += fmt::format("\\x{:02X}", c);
    else
      out += static_cast<char>(c);
  }
  if (token.size() > kMax) out += "...";
  out += "'";
  return out;
}

bool parse_double(std::string_view token, double& out) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+') ++first;
  if (first == last) return false;
  const auto [ptr, ec] = std::from_chars(first, last, out);
  if (ptr != last) return false;
  if (ec == std::errc::result_out_of_range) {
    // from_chars leaves `out` untouched on overflow/underflow; strtod gives
    // +-HUGE_VAL (inf) or a denormal/zero, which is what the file says.
    const std::string copy(first, last);
    out = std::strtod(copy.c_str(), nullptr);
    return true;
  }
  return ec == std::errc();
}

bool parse_int(std::string_view token, std::int64_t& out) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+') ++first;
  if (first == last) return false;
  const auto [ptr, ec] = std::from_chars(first, last, out);
  return ec == std::errc() && ptr == last;
}

bool looks_binary(std::string_view text, std::size_t probe) {
  const std::size_t n = std::min(probe, text.size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 32 && !is_space(static_cast<char>(c))) return true;
  }
  return false;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

}  // namespace tailor::io::detail
