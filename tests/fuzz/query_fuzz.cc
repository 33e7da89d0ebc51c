// The query-string path of a raw mesh body (POST /v1/segment and /v1/plan with a mesh
// file as the body): httplib's own split of the query text, then our parse of every
// value (levels, numbers, booleans, enums). Refused with InputError, or parsed; nothing
// else escapes. The body is a fixed small STL: the query is what varies.
//   bytes: [route and content type] then the query text (after the '?')
#include <cstdint>
#include <string>

#include "api/service_request.h"
#include "core/common/errors.h"

// After Eigen (through the api headers): httplib's <resolv.h> defines a macro `_res`,
// which Eigen uses as a parameter name.
#include <httplib.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadgrasp;
  if (size < 1) return 0;
  httplib::Params params;
  httplib::detail::parse_query_text(std::string(reinterpret_cast<const char*>(data) + 1, size - 1),
                                    params);
  const api::QueryParams query(params.begin(), params.end());
  const std::optional<MeshFormat> format =
      data[0] & 2 ? std::optional<MeshFormat>() : std::optional<MeshFormat>(MeshFormat::stl);
  std::string stl(84, '\0');  // a header and no triangles: the query is parsed first
  try {
    if (data[0] & 1)
      api::plan_request_from_query(stl, format, query);
    else
      api::segment_request_from_query(stl, format, query);
  } catch (const InputError&) {
  }
  return 0;
}
