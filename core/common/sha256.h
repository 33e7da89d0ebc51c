// SHA-256 (OpenSSL's EVP interface): the one digest of the code base: mesh ids, the
// sources of cached meshes, the API key's comparison.
//
// Sha256 owns its EVP_MD_CTX (freed on destruction, not copyable). update() buffers
// small pieces (a mesh is hashed a number at a time) and hands OpenSSL 4 KiB at once.
// Every OpenSSL call is checked: a failure throws std::runtime_error naming the step.
// One object hashes one message: after digest() or hex() only destruction is valid.
// Not thread-safe; separate objects are independent.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

struct evp_md_ctx_st;

namespace quadgrasp {

class Sha256 {
 public:
  using Digest = std::array<unsigned char, 32>;

  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void update(const void* data, size_t size);
  void update(std::string_view bytes) { update(bytes.data(), bytes.size()); }

  Digest digest();
  std::string hex();  // 64 lowercase hex digits

 private:
  void flush();
  struct FreeContext {
    void operator()(evp_md_ctx_st* ctx) const;
  };
  std::unique_ptr<evp_md_ctx_st, FreeContext> ctx_;
  std::array<unsigned char, 4096> buffer_;
  size_t used_ = 0;
  bool finished_ = false;
};

// The digest of `bytes` as 64 lowercase hex digits, and as bytes.
std::string sha256_hex(std::string_view bytes);
Sha256::Digest sha256(std::string_view bytes);

// Lowercase hex of any bytes.
std::string to_hex(const unsigned char* data, size_t size);

}  // namespace quadgrasp
