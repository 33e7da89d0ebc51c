// The request headers' and path's small parsers, apart from the server so that they can
// be tested and fuzzed alone (tests/fuzz/headers_fuzz.cc): every one takes what a client
// sent, byte for byte, and none throws.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "core/import/mesh_import.h"

namespace quadgrasp::server {

// A path against a route table pattern, segment by segment; "{id}" is one non-empty segment.
bool route_matches(std::string_view pattern, std::string_view path);

// The key in the viewer's cookie (`quadgrasp_api_key=`, encodeURIComponent's %XX undone),
// as "Bearer <key>", for /viewer and /viewer/... only; "" otherwise or without one.
std::string viewer_cookie_credential(std::string_view path, const std::string& cookies);

// 1-128 of A-Z a-z 0-9 - _ . : (what the server takes as the client's X-Request-Id).
bool sane_request_id(const std::string& id);

// Lowercase, without leading and trailing blanks and tabs.
std::string lower_trimmed(std::string_view s);

// A Content-Length: 1-19 decimal digits that fit size_t; nullopt otherwise.
std::optional<size_t> parse_content_length(const std::string& value);

struct BodyType {
  bool json = false;
  std::optional<MeshFormat> format;  // what a mesh content type says; none for octet-stream
};
// What a Content-Type announces (parameters after ';' ignored); nullopt: not accepted.
// Besides the registered mesh types, the names tools use for STL and PLY files
// (application/sla, application/vnd.ms-pki.stl, application/ply, model/x-ply, ...).
std::optional<BodyType> body_type(const std::string& content_type);

}  // namespace quadgrasp::server
