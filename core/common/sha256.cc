#include "core/common/sha256.h"

#include <openssl/evp.h>

#include <cstring>
#include <stdexcept>

namespace quadgrasp {
namespace {

void check(int ok, const char* step) {
  if (ok != 1)
    throw std::runtime_error(std::string("OpenSSL cannot ") + step + " a SHA-256 digest");
}

}  // namespace

void Sha256::FreeContext::operator()(evp_md_ctx_st* ctx) const {
  EVP_MD_CTX_free(ctx);
}

Sha256::Sha256() : ctx_(EVP_MD_CTX_new()) {
  if (!ctx_) throw std::runtime_error("OpenSSL cannot allocate a SHA-256 digest");
  check(EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr), "start");
}

Sha256::~Sha256() = default;

void Sha256::update(const void* data, size_t size) {
  if (finished_) throw std::logic_error("Sha256::update after the digest was taken");
  if (size == 0) return;  // data may be null then (an empty string_view's), memcpy's UB
  const auto* bytes = static_cast<const unsigned char*>(data);
  if (size >= buffer_.size()) {  // large pieces go straight through
    flush();
    check(EVP_DigestUpdate(ctx_.get(), bytes, size), "update");
    return;
  }
  if (used_ + size > buffer_.size()) flush();
  std::memcpy(buffer_.data() + used_, bytes, size);
  used_ += size;
}

void Sha256::flush() {
  if (used_ == 0) return;
  check(EVP_DigestUpdate(ctx_.get(), buffer_.data(), used_), "update");
  used_ = 0;
}

Sha256::Digest Sha256::digest() {
  if (finished_) throw std::logic_error("Sha256::digest taken twice");
  flush();
  Digest d{};
  unsigned int n = 0;
  check(EVP_DigestFinal_ex(ctx_.get(), d.data(), &n), "finish");
  if (n != d.size())
    throw std::runtime_error("OpenSSL gave a SHA-256 digest of " + std::to_string(n) + " bytes");
  finished_ = true;
  return d;
}

std::string Sha256::hex() {
  const Digest d = digest();
  return to_hex(d.data(), d.size());
}

std::string to_hex(const unsigned char* data, size_t size) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * size);
  for (size_t i = 0; i < size; ++i) {
    out.push_back(kHex[data[i] >> 4]);
    out.push_back(kHex[data[i] & 15]);
  }
  return out;
}

std::string sha256_hex(std::string_view bytes) {
  Sha256 sha;
  sha.update(bytes);
  return sha.hex();
}

Sha256::Digest sha256(std::string_view bytes) {
  Sha256 sha;
  sha.update(bytes);
  return sha.digest();
}

}  // namespace quadgrasp
