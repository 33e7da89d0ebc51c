// The 32-bit little-endian words of a base64 text (the segment answer's geometry,
// api/mesh_geometry_json.h), decoded as a client would, independently of the encoder.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "api/base64.h"

namespace quadgrasp::testing {

inline std::vector<uint32_t> base64_words(const std::string& text) {
  const auto bytes = api::decode_base64(text);
  std::vector<uint32_t> out;
  if (!bytes) return out;
  out.resize(bytes->size() / 4);
  for (size_t i = 0; i < out.size(); ++i)
    for (int k = 0; k < 4; ++k) out[i] |= uint32_t(uint8_t((*bytes)[4 * i + k])) << (8 * k);
  return out;
}

}  // namespace quadgrasp::testing
