// Implementation of the atomic file writers (temporary file + rename).
#include "framework/io/atomic_file.h"

#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace tailor::io {

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& writer) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  auto failure = [&](const std::string& reason) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    return std::runtime_error("cannot write " + path + ": " + reason);
  };

  std::vector<char> buffer(1 << 20);
  std::ofstream out;
  out.rdbuf()->pubsetbuf(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  errno = 0;
  out.open(tmp, std::ios::binary | std::ios::trunc);
  if (!out) throw failure(std::string("cannot create ") + tmp + ": " + std::strerror(errno));
  try {
    writer(out);
  } catch (const std::exception& e) {
    out.close();
    throw failure(e.what());
  } catch (...) {
    out.close();
    throw failure("unknown error while writing");
  }
  errno = 0;
  out.flush();
  if (!out) {
    const int err = errno;
    out.close();
    throw failure(std::string("write failed: ") + (err ? std::strerror(err) : "stream error"));
  }
  out.close();
  if (!out) throw failure(std::string("write failed on close: ") + std::strerror(errno));

  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw failure("cannot rename " + tmp + ": " + ec.message());
}

void write_text_atomically(const std::string& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
  });
}

}  // namespace tailor::io
