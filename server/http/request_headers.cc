#include "server/http/request_headers.h"

#include <algorithm>
#include <cctype>
#include <utility>

#include "core/common/parse_number.h"

namespace quadgrasp::server {

bool route_matches(std::string_view pattern, std::string_view path) {
  for (;;) {
    const size_t p = pattern.find('/', 1), q = path.find('/', 1);
    const std::string_view want = pattern.substr(0, p), got = path.substr(0, q);
    if (want == "/{id}" ? got.size() < 2 : want != got) return false;
    if (p == std::string_view::npos || q == std::string_view::npos) return p == q;
    pattern.remove_prefix(p);
    path.remove_prefix(q);
  }
}

std::string viewer_cookie_credential(std::string_view path, const std::string& cookies) {
  if (path != "/viewer" && path.rfind("/viewer/", 0) != 0) return "";
  constexpr std::string_view kName = "quadgrasp_api_key=";
  for (size_t at = 0; at < cookies.size();) {
    const size_t end = std::min(cookies.find(';', at), cookies.size());
    std::string_view cookie = std::string_view(cookies).substr(at, end - at);
    while (!cookie.empty() && cookie.front() == ' ') cookie.remove_prefix(1);
    if (cookie.substr(0, kName.size()) == kName) {
      // encodeURIComponent's escapes undone: %XX, nothing else.
      std::string key;
      const std::string_view v = cookie.substr(kName.size());
      for (size_t i = 0; i < v.size(); ++i) {
        if (v[i] == '%' && i + 2 < v.size() && std::isxdigit(uint8_t(v[i + 1])) &&
            std::isxdigit(uint8_t(v[i + 2]))) {
          key.push_back(char(std::stoi(std::string(v.substr(i + 1, 2)), nullptr, 16)));
          i += 2;
        } else {
          key.push_back(v[i]);
        }
      }
      return "Bearer " + key;
    }
    at = end + 1;
  }
  return "";
}

bool sane_request_id(const std::string& id) {
  return !id.empty() && id.size() <= 128 && std::all_of(id.begin(), id.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' ||
           c == ':';
  });
}

std::string lower_trimmed(std::string_view s) {
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  s = s.substr(b, s.find_last_not_of(" \t") - b + 1);
  std::string out(s);
  for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::optional<size_t> parse_content_length(const std::string& v) {
  if (v.empty() || v.size() > 19 ||
      !std::all_of(v.begin(), v.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  return parse_integer<size_t>(v);
}

std::optional<BodyType> body_type(const std::string& content_type) {
  const std::string t =
      lower_trimmed(std::string_view(content_type).substr(0, content_type.find(';')));
  if (t == "application/json") return BodyType{true, std::nullopt};
  if (t == "application/octet-stream") return BodyType{false, std::nullopt};
  // The registered types first, then what tools send for them: STL's older registration
  // (application/sla), Windows' name for .stl files (which its browsers send with an
  // upload), the de-facto STL subtypes, and PLY's unregistered names (it has no type).
  static constexpr std::pair<std::string_view, MeshFormat> kMeshTypes[] = {
      {"model/stl", MeshFormat::stl},
      {"model/obj", MeshFormat::obj},
      {"model/gltf-binary", MeshFormat::glb},
      {"application/sla", MeshFormat::stl},
      {"application/vnd.ms-pki.stl", MeshFormat::stl},
      {"model/x.stl-binary", MeshFormat::stl},
      {"model/x.stl-ascii", MeshFormat::stl},
      {"application/ply", MeshFormat::ply},
      {"application/x-ply", MeshFormat::ply},
      {"model/ply", MeshFormat::ply},
      {"model/x-ply", MeshFormat::ply},
  };
  for (const auto& [name, format] : kMeshTypes)
    if (t == name) return BodyType{false, format};
  return std::nullopt;
}

}  // namespace quadgrasp::server
