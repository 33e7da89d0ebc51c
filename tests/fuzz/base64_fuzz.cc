// base64 on arbitrary text and bytes: decoding refuses or returns bytes that encode back
// to a text that decodes to them again; encoding any bytes decodes back to them.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "api/base64.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadgrasp::api;
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  if (const auto decoded = decode_base64(in)) {
    const auto again = decode_base64(encode_base64(*decoded));
    if (!again || *again != *decoded) std::abort();
  }
  const auto back = decode_base64(encode_base64(in));
  if (!back || *back != in) std::abort();
  return 0;
}
