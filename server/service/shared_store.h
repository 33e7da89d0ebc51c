// The shared store (DESIGN §2, issue 14): what one replica received, every replica can
// read. Off unless `--store` names a Redis server; the in-memory cache stays in front
// of it (the L1).
//
// Keys, all under "quadgrasp:" and each naming the mesh id, so that an operator can
// find, count and drop them (SCAN MATCH quadgrasp:*):
//   quadgrasp:mesh:<mesh_id>   the canonical mesh (stored_mesh.h), ~24 B a face
//   quadgrasp:seg:<mesh_id>:<levels>   its segmentation at those levels
//                                      (stored_segmentation.h), ~20 B a face for 4 levels
//   quadgrasp:lock:seg:<mesh_id>:<levels>   held (SET NX PX) by the one replica that is
//                                      segmenting it, so that the others wait for its
//                                      value instead of segmenting too
// Every value expires after `ttl_seconds` from its last write; Redis bounds the
// store's memory itself (maxmemory with allkeys-lru, README).
//
// Faults never reach a request: a failed call is counted, logged once when the store
// goes down and once when it is back, and answered as "not stored"; the request then
// works from local memory (a mesh it carries) or is a 404 (an id nobody holds). After a
// failure the store is not tried again for `retry_seconds`, so an unreachable Redis
// costs a request at most one timeout. /readyz asks reachable(), which pings (unless
// within that interval): the store comes back by itself, without a restart. Thread-safe.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/import/mesh_import.h"
#include "core/segmentation/segmentation.h"
#include "server/service/metrics.h"
#include "server/service/redis_client.h"

namespace quadgrasp::server {

struct StoreSettings {
  RedisOptions redis;
  double ttl_seconds = 86400;
  double retry_seconds = 1;
  ImportLimits limits;  // a stored mesh larger than these is refused like a sent one
};

class SharedStore {
 public:
  // log(status, message): the store became "unreachable" or "reachable" again, or a
  // value was "rejected" by its checks. The caller writes it to its log.
  using Log = std::function<void(const std::string& status, const std::string& message)>;
  SharedStore(StoreSettings settings, Metrics& metrics, Log log = {});

  // Writes the mesh under its id (refreshing its TTL). Never throws.
  void put_mesh(const ImportedMesh& mesh);
  // The stored mesh, checked (stored_mesh.h), or null: missing, failed checks, or the
  // store is down. Never throws.
  std::shared_ptr<const ImportedMesh> get_mesh(const std::string& mesh_id);
  // Removes the mesh's values; true if the mesh was stored. Never throws.
  bool erase_mesh(const std::string& mesh_id);

  // The segmentation of `mesh` at these levels (levels_key: api::levels_key), checked
  // against the mesh, or nullopt. Never throws.
  std::optional<Segmentation> get_segmentation(const ImportedMesh& mesh,
                                               const std::string& levels_key,
                                               const std::vector<double>& levels);
  void put_segmentation(const Segmentation& segmentation, const ImportedMesh& mesh,
                        const std::string& levels_key);

  // The segmentation lock. held: this caller (token) has it for ttl_ms; busy: another
  // replica has it; unavailable: the store is down (compute without it).
  enum class Lock { held, busy, unavailable };
  Lock lock_segmentation(const std::string& mesh_id, const std::string& levels_key,
                         const std::string& token, int64_t ttl_ms);
  // Releases it if `token` still holds it (an expired lock may be someone else's now).
  void unlock_segmentation(const std::string& mesh_id, const std::string& levels_key,
                           const std::string& token);

  // For /readyz: a PING (sub-millisecond), or false without one within retry_seconds
  // of a failure.
  bool reachable();
  bool up() const { return up_.load(); }  // the last call's outcome, without a call
  std::string describe() const { return settings_.redis.address.describe(); }

  static std::string mesh_key(const std::string& mesh_id) { return "quadgrasp:mesh:" + mesh_id; }
  static std::string segmentation_key(const std::string& mesh_id, const std::string& levels_key) {
    return "quadgrasp:seg:" + mesh_id + ":" + levels_key;
  }
  static std::string lock_key(const std::string& mesh_id, const std::string& levels_key) {
    return "quadgrasp:lock:seg:" + mesh_id + ":" + levels_key;
  }

 private:
  // Runs one call, timed and counted; nullopt if it failed or was skipped.
  template <class F>
  auto attempt(const char* op, F&& call) -> std::optional<decltype(call())>;
  void mark(bool up, const std::string& message);

  const StoreSettings settings_;
  Metrics& metrics_;
  RedisClient redis_;
  Log log_;
  std::atomic<bool> up_{true};
  std::atomic<int64_t> retry_at_ns_{0};  // steady clock; no call before it after a failure
};

}  // namespace quadgrasp::server
