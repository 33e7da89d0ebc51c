// Where the shared store (a Redis server) is: the value of `--store`.
//
//   redis://HOST:PORT[/DB]     TCP; PORT defaults to 6379, DB to 0; HOST may be [v6]
//   unix:///PATH[?db=DB]       a Unix socket
//
// No password in the URL (it would show in `ps` and in logs): --store-password-file.
// Throws std::invalid_argument with a message that names the flag.
#pragma once

#include <string>

namespace quadgrasp::server {

struct StoreAddress {
  std::string host;  // empty for a Unix socket
  int port = 6379;
  std::string socket_path;  // empty for TCP
  int db = 0;

  bool unix_socket() const { return !socket_path.empty(); }
  std::string describe() const;  // for logs: redis://host:port/db or unix://path?db=N
};

StoreAddress parse_store_address(const std::string& url);

}  // namespace quadgrasp::server
