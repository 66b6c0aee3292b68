// Implementation of the shared reader helpers (file loading, messages, number
// parsing).
#include "framework/io/reader_support.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "framework/core/error.h"

namespace tailor::io::detail {

void fail(const std::string& path, const std::string& problem) {
  throw ReadError(path + ": " + problem);
}

namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kMapThreshold = std::size_t{4} << 20;  // smaller files use a string
constexpr std::size_t kZeroHead = 4096;  // a file starting with this many zero bytes is refused
}  // namespace

void advise_huge_pages(const void* data, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  if (bytes < 2 * kHugePage) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (begin + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t last = (begin + bytes) & ~(kHugePage - 1);
  if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

FileBuffer::FileBuffer(FileBuffer&& other) noexcept
    : small_(std::move(other.small_)),
      mapped_(std::exchange(other.mapped_, nullptr)),
      mapped_size_(std::exchange(other.mapped_size_, 0)),
      size_(std::exchange(other.size_, 0)) {}

FileBuffer& FileBuffer::operator=(FileBuffer&& other) noexcept {
  if (this != &other) {
    if (mapped_) ::munmap(mapped_, mapped_size_);
    small_ = std::move(other.small_);
    mapped_ = std::exchange(other.mapped_, nullptr);
    mapped_size_ = std::exchange(other.mapped_size_, 0);
    size_ = std::exchange(other.size_, 0);
  }
  return *this;
}

FileBuffer::~FileBuffer() {
  if (mapped_) ::munmap(mapped_, mapped_size_);
}

FileBuffer load_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(path, fmt::format("cannot open file: {}", std::strerror(errno)));
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail(path, fmt::format("cannot open file: {}", std::strerror(errno)));
  if (S_ISDIR(st.st_mode)) fail(path, "cannot open file: it is a directory");

  auto read_into = [&](char* dst, std::size_t want) {
    std::size_t done = 0;
    while (done < want) {
      const ssize_t n = ::read(fd, dst + done, want - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        fail(path, fmt::format("cannot read file: {}", std::strerror(errno)));
      }
      if (n == 0) break;  // the file shrank while we read it
      done += static_cast<std::size_t>(n);
    }
    return done;
  };

  // The first read from the file: `want` bytes into dst, the first kZeroHead
  // of them checked before the rest, so a device like /dev/zero or a wiped
  // or sparse file is refused at once instead of after loading gigabytes.
  auto read_checked = [&](char* dst, std::size_t want) {
    const std::size_t head_want = std::min(want, kZeroHead);
    const std::size_t head = read_into(dst, head_want);
    if (head == kZeroHead && std::all_of(dst, dst + head, [](char c) { return c == '\0'; }))
      fail(path, fmt::format("starts with {} zero bytes: not a mesh file (a device such as "
                             "/dev/zero, or a wiped or sparse file?)",
                             head));
    if (head < head_want) return head;
    return head + read_into(dst + head, want - head);
  };

  FileBuffer buffer;
  const auto size = static_cast<std::size_t>(st.st_size);
  if (S_ISREG(st.st_mode) && size > kMaxMeshFileBytes)
    fail(path, fmt::format("is {:.1f} GiB, more than the limit of {} GiB for a mesh file",
                           static_cast<double>(size) / (1 << 30), kMaxMeshFileBytes >> 30));
  if (S_ISREG(st.st_mode) && size >= kMapThreshold) {
    const std::size_t mapped = (size + kHugePage - 1) & ~(kHugePage - 1);
    void* p = ::mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p != MAP_FAILED) {
      buffer.mapped_ = static_cast<char*>(p);
      buffer.mapped_size_ = mapped;
      advise_huge_pages(p, mapped);
      buffer.size_ = read_checked(buffer.mapped_, size);
      return buffer;
    }
  }
  if (S_ISREG(st.st_mode)) {
    // One allocation of the exact size, then read it all.
    buffer.small_.resize(size);
    buffer.small_.resize(read_checked(buffer.small_.data(), size));
  } else {
    // A pipe or device: read in chunks until the end, at most kMaxStreamBytes.
    std::vector<char> chunk(std::size_t{1} << 16);
    for (std::size_t n = read_checked(chunk.data(), chunk.size()); n > 0;
         n = read_into(chunk.data(), chunk.size())) {
      if (buffer.small_.size() + n > kMaxStreamBytes)
        fail(path, fmt::format("gives more than {} GiB (the limit for a mesh read from a device "
                               "or pipe; a regular file may have up to {} GiB)",
                               kMaxStreamBytes >> 30, kMaxMeshFileBytes >> 30));
      buffer.small_.append(chunk.data(), n);
    }
  }
  return buffer;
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
