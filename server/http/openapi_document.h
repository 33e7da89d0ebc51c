// The OpenAPI 3 document of the HTTP API (api/openapi.json), embedded at build time and
// served at GET /openapi.json. The file is the source; the tests check every field the
// server emits against it.
#pragma once

#include <string_view>

namespace quadgrasp::server {

std::string_view openapi_document();

}  // namespace quadgrasp::server
