// The request line's and headers' small parsers (server/http/request_headers.h) on what a
// client could send: a path, a Cookie, an X-Request-Id, a Content-Length, a Content-Type
// (the input's lines, in that order). None may crash or throw; each answer is checked.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "server/http/request_headers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadgrasp::server;
  std::vector<std::string> field(5);
  size_t k = 0;
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == '\n' && k < 4)
      ++k;
    else
      field[k].push_back(char(data[i]));
  }
  route_matches("/v1/meshes/{id}", field[0]);
  route_matches(field[0], "/v1/meshes/0123");
  const std::string credential = viewer_cookie_credential(field[0], field[1]);
  if (!credential.empty() && credential.rfind("Bearer ", 0) != 0) std::abort();
  if (sane_request_id(field[2])) {
    if (field[2].empty() || field[2].size() > 128) std::abort();
    for (char c : field[2])
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.' &&
          c != ':')
        std::abort();
  }
  if (const auto n = parse_content_length(field[3]))
    if (std::to_string(*n).size() > field[3].size()) std::abort();
  body_type(field[4]);
  lower_trimmed(field[4]);
  return 0;
}
