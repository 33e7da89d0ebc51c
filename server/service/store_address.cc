#include "server/service/store_address.h"

#include <optional>
#include <stdexcept>

#include "core/common/parse_number.h"

namespace quadgrasp::server {
namespace {

[[noreturn]] void bad(const std::string& url, const std::string& why) {
  throw std::invalid_argument("--store: '" + url + "' " + why +
                              " (want redis://HOST:PORT[/DB] or unix:///PATH[?db=DB])");
}

int number_in(const std::string& url, const std::string& text, long lo, long hi, const char* what) {
  const std::optional<long> v = parse_integer<long>(text, Blanks::refused);
  if (!v || *v < lo || *v > hi) bad(url, std::string("has a bad ") + what + " '" + text + "'");
  return int(*v);
}

}  // namespace

StoreAddress parse_store_address(const std::string& url) {
  StoreAddress a;
  const std::string tcp = "redis://", unix_scheme = "unix://";
  if (url.rfind(unix_scheme, 0) == 0) {
    std::string rest = url.substr(unix_scheme.size());
    const size_t query = rest.find('?');
    if (query != std::string::npos) {
      const std::string q = rest.substr(query + 1);
      if (q.rfind("db=", 0) != 0) bad(url, "has an unknown query '" + q + "'");
      a.db = number_in(url, q.substr(3), 0, 65535, "database number");
      rest.resize(query);
    }
    if (rest.empty() || rest.front() != '/') bad(url, "needs an absolute socket path");
    a.socket_path = rest;
    return a;
  }
  if (url.rfind(tcp, 0) != 0) bad(url, "is not a store URL");
  std::string rest = url.substr(tcp.size());
  if (rest.find('@') != std::string::npos)
    bad(url, "carries credentials: put the password in --store-password-file");
  const size_t slash = rest.find('/');
  if (slash != std::string::npos) {
    const std::string db = rest.substr(slash + 1);
    if (!db.empty()) a.db = number_in(url, db, 0, 65535, "database number");
    rest.resize(slash);
  }
  std::string port;
  if (!rest.empty() && rest.front() == '[') {  // [v6]:port
    const size_t close = rest.find(']');
    if (close == std::string::npos) bad(url, "has an unclosed '['");
    a.host = rest.substr(1, close - 1);
    if (close + 1 < rest.size()) {
      if (rest[close + 1] != ':') bad(url, "has text after the address");
      port = rest.substr(close + 2);
    }
  } else {
    const size_t colon = rest.rfind(':');
    a.host = rest.substr(0, colon);
    if (colon != std::string::npos) port = rest.substr(colon + 1);
  }
  if (a.host.empty()) bad(url, "has no host");
  if (!port.empty()) a.port = number_in(url, port, 1, 65535, "port");
  return a;
}

std::string StoreAddress::describe() const {
  if (unix_socket()) return "unix://" + socket_path + "?db=" + std::to_string(db);
  const bool v6 = host.find(':') != std::string::npos;
  return "redis://" + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port) + "/" +
         std::to_string(db);
}

}  // namespace quadgrasp::server
