// SHA-256 (FIPS 180-4) of byte strings and files, as lowercase hex. The
// trajectory log records the input file's digest so a log can be matched to
// the exact mesh it was computed from.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace tailor::search {

/// Incremental SHA-256: feed bytes with update(), then take the digest once.
class Sha256 {
 public:
  Sha256();
  void update(const void* data, std::size_t size);
  void update(std::string_view bytes) { update(bytes.data(), bytes.size()); }
  /// The 32-byte digest. Finishes the hash: call update() no more afterwards.
  std::array<std::uint8_t, 32> digest();
  /// digest() as 64 lowercase hex characters.
  std::string hex_digest();

 private:
  void compress(const std::uint8_t* block);
  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
  bool finished_ = false;
};

/// SHA-256 of a byte string, as lowercase hex.
std::string sha256_hex(std::string_view bytes);

/// SHA-256 of a file's bytes, as lowercase hex. Throws tailor::ReadError
/// ("<path>: <problem>") when the file cannot be opened or read.
std::string sha256_of_file(const std::string& path);

}  // namespace tailor::search
