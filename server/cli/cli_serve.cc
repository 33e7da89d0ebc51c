// quadgrasp serve [--listen HOST:PORT] [--workers N] [--queue N] ... (server/config.h)
#include "server/cli/cli_serve.h"

#include <malloc.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "server/cli/cli_common.h"
#include "server/http/api_key.h"
#include "server/http/http_server.h"
#include "server/http/shutdown_signal.h"
#include "server/service/json_log.h"
#include "server/service/metrics.h"
#include "server/service/service.h"

namespace quadgrasp::cli {

void add_serve_command(CLI::App& root, server::ServeConfig& config) {
  CLI::App* app = root.add_subcommand(
      "serve",
      "Serve the HTTP/JSON API (POST /v1/segment, /v1/plan, /v1/score, ...; GET /openapi.json)");
  server::add_serve_options(*app, config);
}

int run_serve(server::ServeConfig& config, const std::function<void(int port)>& on_listening) {
  using namespace quadgrasp::server;
  try {
    validate(config);
  } catch (const std::invalid_argument& e) {
    log_json({{"event", "error"}, {"message", e.what()}});
    return kExitBadInput;
  }
  // The cache's bound is only worth its name if the memory of what it evicts goes back to
  // the system. glibc raises its mmap threshold each time a large mmapped block is freed
  // (up to 32 MiB), after which the arrays of the next meshes (BVHs, moments, FCL's,
  // segmentations: all over 256 KiB) come from the heap, and freed, stay resident as
  // fragments: 40 bottles through a 128 MiB cache grew the RSS by 236 MiB against 121
  // counted. A fixed threshold keeps every such array mmapped and returned on free: 136
  // MiB against 121, for about 5 ms more on a cold 10k-face plan (fresh pages).
  mallopt(M_MMAP_THRESHOLD, 256 * 1024);
  std::optional<ApiKey> key;
  Metrics metrics;
  std::optional<Service> service;
  std::optional<HttpServer> http_storage;
  int port = 0;
  try {
    if (!config.api_key_file.empty()) key = ApiKey::from_file(config.api_key_file);
    service.emplace(config, metrics, [](const std::string& status, const std::string& message) {
      log_json({{"event", "store"}, {"status", status}, {"message", message}});
    });
    http_storage.emplace(config, *service, metrics, std::move(key));
    port = http_storage->bind();
  } catch (const std::runtime_error& e) {
    log_json({{"event", "error"}, {"message", e.what()}});
    return kExitFailure;
  }
  HttpServer& http = *http_storage;

  // Drain on the first signal; a second one, or a drain that outlasts the grace
  // period, ends the process at once.
  std::mutex mutex;
  std::condition_variable drained;
  bool done = false;
  std::thread watchdog;
  auto force_exit = [](const char* why) {
    log_json({{"event", "exit"}, {"reason", why}, {"status", kExitFailure}});
    std::_Exit(kExitFailure);
  };
  ShutdownSignal signals(
      [&](int signo) {
        log_json({{"event", "draining"},
                  {"signal", signo == SIGTERM ? "SIGTERM" : "SIGINT"},
                  {"grace_seconds", config.grace_seconds}});
        std::lock_guard lock(mutex);  // serve() may return as soon as drain() starts
        http.drain();
        watchdog = std::thread([&] {
          std::unique_lock lock(mutex);
          if (!drained.wait_for(lock, std::chrono::duration<double>(config.grace_seconds),
                                [&] { return done; }))
            force_exit("the grace period ended before the requests in flight did");
        });
      },
      [&](int) { force_exit("a second signal"); });

  log_json({{"event", "listening"},
            {"host", config.host},
            {"port", port},
            {"workers", config.workers},
            {"queue", config.queue},
            {"http_threads", config.http_threads},
            {"cache_bytes", config.cache_bytes},
            {"cache_shelf_percent", config.cache_shelf_percent},
            {"import_pool", config.import_pool},
            {"max_body_bytes", config.max_body_bytes},
            {"api_key", !config.api_key_file.empty()},
            {"store", config.store_address ? config.store_address->describe() : ""},
            {"replica", config.replica_name},
            {"version", QUADGRASP_VERSION}});
  std::thread hook;
  if (on_listening) hook = std::thread([&on_listening, port] { on_listening(port); });
  http.serve();
  if (hook.joinable()) hook.join();
  std::thread watching;
  {
    std::lock_guard lock(mutex);
    done = true;
    watching = std::move(watchdog);
  }
  drained.notify_all();
  if (watching.joinable()) watching.join();
  log_json({{"event", "exit"}, {"status", kExitOk}});
  return kExitOk;
}

}  // namespace quadgrasp::cli
