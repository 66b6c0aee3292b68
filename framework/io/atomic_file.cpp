// Implementation of the atomic file writers (a temporary file with a fresh
// unique name, opened O_CREAT|O_EXCL|O_NOFOLLOW, then rename).
#include "framework/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <streambuf>
#include <system_error>
#include <vector>

namespace tailor::io {

namespace {

std::string errno_text(int err) { return err ? std::strerror(err) : "unknown error"; }

// Six characters of a mkstemp-style suffix, different on every call.
std::string unique_suffix() {
  static constexpr char kChars[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
  static std::atomic<unsigned long long> counter{0};
  thread_local std::mt19937_64 random(std::random_device{}() ^
                                      (static_cast<unsigned long long>(::getpid()) << 32));
  unsigned long long x = random() ^ (counter.fetch_add(1) * 0x9E3779B97F4A7C15ull);
  std::string s(6, 'A');
  for (char& c : s) {
    c = kChars[x % (sizeof(kChars) - 1)];
    x /= sizeof(kChars) - 1;
  }
  return s;
}

// Creates "<path>.tmp.XXXXXX" for writing: a name nobody else has (O_EXCL
// fails on an existing file or symbolic link, O_NOFOLLOW on any link).
int create_unique(const std::string& path, std::string* tmp) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    *tmp = path + ".tmp." + unique_suffix();
    const int fd = ::open(tmp->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

// An output stream buffer over a file descriptor that remembers the first
// write error.
class FdBuffer : public std::streambuf {
 public:
  explicit FdBuffer(int fd) : fd_(fd), buffer_(1 << 20) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const char* p = pbase();
    while (p < pptr()) {
      const ssize_t n = ::write(fd_, p, static_cast<std::size_t>(pptr() - p));
      if (n < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      p += n;
    }
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return true;
  }

  int fd_;
  std::vector<char> buffer_;
  int error_ = 0;
};

}  // namespace

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& writer) {
  std::string tmp;
  const int fd = create_unique(path, &tmp);
  if (fd < 0)
    throw std::runtime_error("cannot write " + path + ": cannot create " + tmp + ": " +
                             errno_text(errno));
  bool open = true;
  auto failure = [&](const std::string& reason) {
    if (open) ::close(fd);
    open = false;
    ::unlink(tmp.c_str());
    return std::runtime_error("cannot write " + path + ": " + reason);
  };

  FdBuffer buffer(fd);
  std::ostream out(&buffer);
  try {
    writer(out);
  } catch (const std::exception& e) {
    throw failure(e.what());
  } catch (...) {
    throw failure("unknown error while writing");
  }
  out.flush();
  if (!out || buffer.error())
    throw failure("write failed: " +
                  (buffer.error() ? errno_text(buffer.error()) : std::string("stream error")));
  open = false;
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path +
                             ": write failed on close: " + errno_text(err));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": cannot rename " + tmp + ": " +
                             errno_text(err));
  }
}

void write_text_atomically(const std::string& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
  });
}

void copy_file_atomically(const std::string& from, const std::string& to) {
  std::ifstream in(from, std::ios::binary);
  if (!in) throw std::runtime_error("cannot write " + to + ": cannot open " + from);
  write_file_atomically(to, [&](std::ostream& out) {
    out << in.rdbuf();
    if (in.bad()) throw std::runtime_error("cannot read " + from);
  });
}

TempFolder::TempFolder(const std::string& path) : path_(path) {
  for (int attempt = 0; attempt < 100 && folder_.empty(); ++attempt) {
    std::string name = path + ".tmp." + unique_suffix();
    if (::mkdir(name.c_str(), 0700) == 0)
      folder_ = name;
    else if (errno != EEXIST)
      throw std::runtime_error("cannot write " + path + ": cannot create " + name + ": " +
                               errno_text(errno));
  }
  if (folder_.empty())
    throw std::runtime_error("cannot write " + path + ": cannot create a temporary folder");
  file_ = folder_ + "/" + std::filesystem::path(path).filename().string();
}

TempFolder::~TempFolder() {
  if (committed_) return;
  ::unlink(file_.c_str());
  std::error_code ignored;
  std::filesystem::remove_all(folder_, ignored);
}

void TempFolder::commit() {
  struct stat st {};
  if (::lstat(file_.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_uid != ::geteuid())
    throw std::runtime_error("cannot write " + path_ + ": " + file_ +
                             " is not the regular file this run created");
  if (::rename(file_.c_str(), path_.c_str()) != 0)
    throw std::runtime_error("cannot write " + path_ + ": cannot rename " + file_ + ": " +
                             errno_text(errno));
  committed_ = true;
  ::rmdir(folder_.c_str());
}

}  // namespace tailor::io
