#include "server/import_worker/gltf_bounds.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>

#include "core/common/errors.h"

namespace quadgrasp {
namespace {

using Json = nlohmann::json;

[[noreturn]] void out_of_bounds(const std::string& why) {
  throw InputError(InputErrorKind::malformed, "the GLB's " + why);
}

uint32_t le32_at(std::string_view b, size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

// A non-negative integer field (absent: `fallback`), within 2^53 so that sums stay exact.
uint64_t count_of(const Json& object, const char* key, uint64_t fallback, const std::string& what) {
  if (!object.contains(key)) return fallback;
  const Json& v = object[key];
  if (!v.is_number_integer() || v.get<int64_t>() < 0 || v.get<int64_t>() > (int64_t{1} << 53))
    out_of_bounds(what + "." + key + " is not a non-negative integer");
  return v.get<uint64_t>();
}

uint64_t component_bytes(uint64_t component_type) {
  switch (component_type) {
    case 5120:
    case 5121:
      return 1;  // byte, unsigned byte
    case 5122:
    case 5123:
      return 2;  // short, unsigned short
    case 5125:
    case 5126:
      return 4;  // unsigned int, float
    default:
      return 0;
  }
}

uint64_t components(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4" || type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

const Json& array_of(const Json& gltf, const char* key) {
  static const Json empty = Json::array();
  if (!gltf.contains(key)) return empty;
  if (!gltf[key].is_array()) out_of_bounds(std::string(key) + " is not a list");
  return gltf[key];
}

}  // namespace

void check_glb_bounds(std::string_view glb) {
  // Chunks as the precheck checks them (JSON first, then optionally BIN), checked again:
  // the worker may be handed bytes that no precheck saw (scripts/sanitize.sh found this
  // reading past an empty input).
  if (glb.size() < 20 || le32_at(glb, 16) != 0x4E4F534A)  // "JSON"
    out_of_bounds("first chunk is not its JSON, or the file is too short for one");
  const uint64_t json_bytes = le32_at(glb, 12);
  if (json_bytes > glb.size() - 20) out_of_bounds("JSON chunk is longer than the file");
  const std::string_view json_text = glb.substr(20, json_bytes);
  uint64_t bin_bytes = 0;
  const size_t bin_at = 20 + json_bytes;
  if (glb.size() >= bin_at + 8 && le32_at(glb, bin_at + 4) == 0x004E4942)  // "BIN\0"
    bin_bytes = std::min<uint64_t>(le32_at(glb, bin_at), glb.size() - bin_at - 8);
  const Json gltf = Json::parse(json_text, nullptr, false);
  if (gltf.is_discarded() || !gltf.is_object()) out_of_bounds("JSON chunk is not a JSON object");

  const Json& buffers = array_of(gltf, "buffers");
  std::vector<uint64_t> buffer_bytes;
  for (size_t i = 0; i < buffers.size(); ++i) {
    const std::string what = "buffers[" + std::to_string(i) + "]";
    if (!buffers[i].is_object()) out_of_bounds(what + " is not an object");
    if (buffers[i].contains("uri"))
      out_of_bounds(what + " has a uri: only the GLB's own BIN chunk is read");
    if (i > 0) out_of_bounds(what + ": a GLB has one buffer, its BIN chunk");
    const uint64_t n = count_of(buffers[i], "byteLength", 0, what);
    if (n > bin_bytes)
      out_of_bounds(what + ".byteLength " + std::to_string(n) + " is longer than its BIN chunk (" +
                    std::to_string(bin_bytes) + " bytes)");
    buffer_bytes.push_back(n);
  }
  const Json& views = array_of(gltf, "bufferViews");
  std::vector<uint64_t> view_bytes, view_stride;
  for (size_t i = 0; i < views.size(); ++i) {
    const std::string what = "bufferViews[" + std::to_string(i) + "]";
    if (!views[i].is_object()) out_of_bounds(what + " is not an object");
    const uint64_t buffer = count_of(views[i], "buffer", UINT64_MAX, what);
    if (buffer >= buffer_bytes.size()) out_of_bounds(what + ".buffer names no buffer");
    const uint64_t offset = count_of(views[i], "byteOffset", 0, what);
    const uint64_t length = count_of(views[i], "byteLength", UINT64_MAX, what);
    if (length == UINT64_MAX) out_of_bounds(what + " has no byteLength");
    if (offset + length > buffer_bytes[buffer])
      out_of_bounds(what + " ends at byte " + std::to_string(offset + length) +
                    ", past its buffer's " + std::to_string(buffer_bytes[buffer]));
    const uint64_t stride = count_of(views[i], "byteStride", 0, what);
    if (stride != 0 && (stride < 4 || stride > 252))
      out_of_bounds(what + ".byteStride is not in [4, 252]");
    view_bytes.push_back(length);
    view_stride.push_back(stride);
  }
  const Json& accessors = array_of(gltf, "accessors");
  for (size_t i = 0; i < accessors.size(); ++i) {
    const std::string what = "accessors[" + std::to_string(i) + "]";
    const Json& a = accessors[i];
    if (!a.is_object()) out_of_bounds(what + " is not an object");
    if (a.contains("sparse")) out_of_bounds(what + " is sparse, which is not read");
    const uint64_t element = component_bytes(count_of(a, "componentType", 0, what)) *
                             components(a.value("type", std::string()));
    if (element == 0) out_of_bounds(what + " has an unknown componentType or type");
    const uint64_t count = count_of(a, "count", 0, what);
    if (!a.contains("bufferView")) continue;  // all zeros: nothing is read
    const uint64_t view = count_of(a, "bufferView", 0, what);
    if (view >= view_bytes.size()) out_of_bounds(what + ".bufferView names no buffer view");
    const uint64_t offset = count_of(a, "byteOffset", 0, what);
    const uint64_t stride = view_stride[view] ? view_stride[view] : element;
    const uint64_t end = count == 0 ? offset : offset + stride * (count - 1) + element;
    if (count > (uint64_t{1} << 32) || end > view_bytes[view])
      out_of_bounds(what + " reads to byte " + std::to_string(end) +
                    " of its buffer view, which has " + std::to_string(view_bytes[view]));
  }
}

}  // namespace quadgrasp
