#include "api/base64.h"

#include <array>
#include <cstdint>

namespace quadgrasp::api {
namespace {

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

constexpr std::array<int8_t, 256> decoding_table() {
  std::array<int8_t, 256> t{};
  for (auto& v : t) v = -1;
  for (int i = 0; i < 64; ++i) t[static_cast<unsigned char>(kAlphabet[i])] = static_cast<int8_t>(i);
  return t;
}
constexpr auto kDecode = decoding_table();

// 'c' followed by what is wrong with it (appended, not operator+ on a temporary, which
// trips GCC 12's -Warray-bounds false positive).
std::string quoted(unsigned char c, std::string_view what) {
  std::string s = {'\'', char(c), '\''};
  s.append(what);
  return s;
}

std::string describe(unsigned char c) {
  if (c == '\n' || c == '\r' || c == ' ' || c == '\t') return "whitespace is not allowed in base64";
  if (c == '-' || c == '_')
    return quoted(c, " is URL-safe base64: use the standard alphabet (+ /)");
  if (c >= 0x20 && c < 0x7f) return quoted(c, " is not a base64 character");
  return "byte " + std::to_string(c) + " is not a base64 character";
}

}  // namespace

std::optional<std::string> decode_base64(std::string_view text, Base64Error* error) {
  auto fail = [&](size_t offset, std::string reason) -> std::optional<std::string> {
    if (error) *error = {offset, std::move(reason)};
    return std::nullopt;
  };
  if (text.size() % 4 != 0) {
    // Point at the first bad character if there is one: a stray newline is the usual cause.
    for (size_t i = 0; i < text.size(); ++i)
      if (text[i] != '=' && kDecode[static_cast<unsigned char>(text[i])] < 0)
        return fail(i, describe(static_cast<unsigned char>(text[i])));
    return fail(text.size(), "length " + std::to_string(text.size()) +
                                 " is not a multiple of 4 (padding missing?)");
  }
  std::string out;
  out.reserve(text.size() / 4 * 3);
  for (size_t i = 0; i < text.size(); i += 4) {
    const bool last = i + 4 == text.size();
    uint32_t bits = 0;
    int pad = 0;
    for (size_t k = 0; k < 4; ++k) {
      const unsigned char c = static_cast<unsigned char>(text[i + k]);
      if (c == '=' && last && k >= 2) {
        // Padding only at the end, and only '=' after the first '='.
        ++pad;
        bits <<= 6;
        continue;
      }
      if (pad > 0 || c == '=') return fail(i + k, "'=' padding only at the end");
      const int v = kDecode[c];
      if (v < 0) return fail(i + k, describe(c));
      bits = (bits << 6) | uint32_t(v);
    }
    if ((pad == 1 && (bits & 0xff) != 0) || (pad == 2 && (bits & 0xffff) != 0))
      return fail(i + 3 - size_t(pad), "non-zero bits in the padding (not a canonical encoding)");
    out.push_back(static_cast<char>(bits >> 16));
    if (pad < 2) out.push_back(static_cast<char>((bits >> 8) & 0xff));
    if (pad < 1) out.push_back(static_cast<char>(bits & 0xff));
  }
  return out;
}

std::string encode_base64(std::string_view bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const uint32_t b = uint32_t(uint8_t(bytes[i])) << 16 | uint32_t(uint8_t(bytes[i + 1])) << 8 |
                       uint8_t(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out.push_back(kAlphabet[(b >> s) & 63]);
  }
  if (const size_t rest = bytes.size() - i; rest > 0) {
    uint32_t b = uint32_t(uint8_t(bytes[i])) << 16;
    if (rest == 2) b |= uint32_t(uint8_t(bytes[i + 1])) << 8;
    out.push_back(kAlphabet[(b >> 18) & 63]);
    out.push_back(kAlphabet[(b >> 12) & 63]);
    out.push_back(rest == 2 ? kAlphabet[(b >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

}  // namespace quadgrasp::api
