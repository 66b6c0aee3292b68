// SHA-256 through OpenSSL's EVP interface (see sha256.h). The digest of a
// repeated digest() call is cached, so it may be asked for more than once.
#include "search/sha256.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <openssl/evp.h>

#include "framework/core/error.h"

namespace tailor::search {

struct Sha256::Context {
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  std::array<std::uint8_t, 32> digest{};
  ~Context() { EVP_MD_CTX_free(ctx); }
};

Sha256::Sha256() : ctx_(std::make_unique<Context>()) {
  if (!ctx_->ctx || EVP_DigestInit_ex(ctx_->ctx, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256: OpenSSL could not start a digest");
}

Sha256::~Sha256() = default;

void Sha256::update(const void* data, std::size_t size) {
  if (finished_) throw std::logic_error("SHA-256: update() after digest()");
  if (size > 0 && EVP_DigestUpdate(ctx_->ctx, data, size) != 1)
    throw std::runtime_error("SHA-256: OpenSSL digest update failed");
}

std::array<std::uint8_t, 32> Sha256::digest() {
  if (!finished_) {
    unsigned int n = 0;
    if (EVP_DigestFinal_ex(ctx_->ctx, ctx_->digest.data(), &n) != 1 || n != 32)
      throw std::runtime_error("SHA-256: OpenSSL digest failed");
    finished_ = true;
  }
  return ctx_->digest;
}

std::string Sha256::hex_digest() {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s;
  s.reserve(64);
  for (std::uint8_t byte : digest()) {
    s.push_back(kHex[byte >> 4]);
    s.push_back(kHex[byte & 15]);
  }
  return s;
}

std::string sha256_hex(std::string_view bytes) {
  Sha256 h;
  h.update(bytes);
  return h.hex_digest();
}

std::string sha256_of_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ReadError(fmt::format("{}: is a directory, not a file", path));
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ReadError(fmt::format("{}: cannot open for hashing ({})", path, std::strerror(errno)));
  Sha256 h;
  std::vector<char> chunk(1 << 16);
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    h.update(chunk.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw ReadError(fmt::format("{}: read error while hashing", path));
  return h.hex_digest();
}

}  // namespace tailor::search
