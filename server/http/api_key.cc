#include "server/http/api_key.h"

#include <openssl/crypto.h>

#include <cctype>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/common/sha256.h"

namespace quadgrasp::server {
namespace {

std::string_view trimmed(std::string_view s) {
  const char* ws = " \t\r\n";
  const size_t b = s.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

}  // namespace

ApiKey::ApiKey(std::string_view key) : digest_(sha256(key)) {}

ApiKey ApiKey::from_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("--api-key-file: cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string content = text.str();
  const std::string_view key = trimmed(content);
  if (key.empty()) throw std::runtime_error("--api-key-file: " + path + " holds no key");
  for (char c : key)
    if (static_cast<unsigned char>(c) < 0x21 || static_cast<unsigned char>(c) > 0x7e)
      throw std::runtime_error(
          "--api-key-file: the key must be one line of printable ASCII without spaces");
  return ApiKey(key);
}

bool ApiKey::accepts(std::string_view authorization) const {
  constexpr std::string_view scheme = "bearer ";
  if (authorization.size() <= scheme.size()) return false;
  for (size_t i = 0; i < scheme.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(authorization[i])) != scheme[i]) return false;
  const auto given = sha256(trimmed(authorization.substr(scheme.size())));
  return CRYPTO_memcmp(given.data(), digest_.data(), digest_.size()) == 0;
}

}  // namespace quadgrasp::server
