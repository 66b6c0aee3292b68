// SHA-256 of byte strings and files, as lowercase hex, computed by OpenSSL's
// EVP digest API (libcrypto, a maintained implementation with CPU-specific
// code paths). The trajectory log records the input file's digest so a log
// can be matched to the exact mesh it was computed from.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace tailor::search {

/// Incremental SHA-256: feed bytes with update(), then take the digest once.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void update(const void* data, std::size_t size);
  void update(std::string_view bytes) { update(bytes.data(), bytes.size()); }
  /// The 32-byte digest. Finishes the hash: call update() no more afterwards.
  std::array<std::uint8_t, 32> digest();
  /// digest() as 64 lowercase hex characters.
  std::string hex_digest();

 private:
  struct Context;
  std::unique_ptr<Context> ctx_;
  bool finished_ = false;
};

/// SHA-256 of a byte string, as lowercase hex.
std::string sha256_hex(std::string_view bytes);

/// SHA-256 of a file's bytes, as lowercase hex. Throws tailor::ReadError
/// ("<path>: <problem>") when the file cannot be opened or read.
std::string sha256_of_file(const std::string& path);

}  // namespace tailor::search
