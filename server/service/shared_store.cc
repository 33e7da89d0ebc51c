#include "server/service/shared_store.h"

#include <chrono>

#include "server/service/stored_mesh.h"
#include "server/service/stored_segmentation.h"

namespace quadgrasp::server {
namespace {

int64_t store_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

SharedStore::SharedStore(StoreSettings settings, Metrics& metrics, Log log)
    : settings_(std::move(settings)),
      metrics_(metrics),
      redis_(settings_.redis),
      log_(std::move(log)) {}

void SharedStore::mark(bool up, const std::string& message) {
  if (!up) retry_at_ns_.store(store_clock_ns() + int64_t(settings_.retry_seconds * 1e9));
  if (up_.exchange(up) != up && log_) log_(up ? "reachable" : "unreachable", message);
}

template <class F>
auto SharedStore::attempt(const char* op, F&& call) -> std::optional<decltype(call())> {
  if (!up_.load() && store_clock_ns() < retry_at_ns_.load()) {
    metrics_.count_store(Metrics::StoreEvent::skipped);
    return std::nullopt;
  }
  const auto start = std::chrono::steady_clock::now();
  try {
    auto result = call();
    metrics_.observe_store(
        op, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    mark(true, "");
    return result;
  } catch (const StoreError& e) {
    metrics_.observe_store(
        op, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    metrics_.count_store(Metrics::StoreEvent::error);
    mark(false, std::string(op) + ": " + e.what());
    return std::nullopt;
  }
}

void SharedStore::put_mesh(const ImportedMesh& mesh) {
  const std::string value = encode_stored_mesh(mesh);
  const auto ttl_ms = int64_t(settings_.ttl_seconds * 1000);
  if (attempt("set_mesh", [&] {
        redis_.set(mesh_key(mesh.info.mesh_id), value, ttl_ms);
        return true;
      }))
    metrics_.count_store(Metrics::StoreEvent::write);
}

std::shared_ptr<const ImportedMesh> SharedStore::get_mesh(const std::string& mesh_id) {
  const auto value = attempt("get_mesh", [&] { return redis_.get(mesh_key(mesh_id)); });
  if (!value) return nullptr;  // failed: counted as an error or a skip
  if (!*value) {
    metrics_.count_store(Metrics::StoreEvent::miss);
    return nullptr;
  }
  std::string why;
  auto mesh = decode_stored_mesh(**value, mesh_id, settings_.limits, &why);
  if (!mesh) {
    metrics_.count_store(Metrics::StoreEvent::rejected);
    if (log_) log_("rejected", mesh_key(mesh_id) + ": " + why);
    return nullptr;
  }
  metrics_.count_store(Metrics::StoreEvent::hit);
  return mesh;
}

bool SharedStore::erase_mesh(const std::string& mesh_id) {
  // Its segmentations are left to expire: their keys are not known here without a
  // SCAN, and without the mesh nobody can use them (get_segmentation needs it).
  return attempt("del_mesh", [&] { return redis_.del(mesh_key(mesh_id)); }).value_or(false);
}

std::optional<Segmentation> SharedStore::get_segmentation(const ImportedMesh& mesh,
                                                          const std::string& levels_key,
                                                          const std::vector<double>& levels) {
  const std::string key = segmentation_key(mesh.info.mesh_id, levels_key);
  const auto value = attempt("get_segmentation", [&] { return redis_.get(key); });
  if (!value) return std::nullopt;
  if (!*value) {
    metrics_.count_store(Metrics::StoreEvent::miss);
    return std::nullopt;
  }
  std::string why;
  auto segmentation = decode_stored_segmentation(**value, mesh, levels_key, levels, &why);
  if (!segmentation) {
    metrics_.count_store(Metrics::StoreEvent::rejected);
    if (log_) log_("rejected", key + ": " + why);
    return std::nullopt;
  }
  metrics_.count_store(Metrics::StoreEvent::hit);
  return segmentation;
}

void SharedStore::put_segmentation(const Segmentation& segmentation, const ImportedMesh& mesh,
                                   const std::string& levels_key) {
  const std::string value = encode_stored_segmentation(segmentation, mesh, levels_key);
  const auto ttl_ms = int64_t(settings_.ttl_seconds * 1000);
  if (attempt("set_segmentation", [&] {
        redis_.set(segmentation_key(mesh.info.mesh_id, levels_key), value, ttl_ms);
        return true;
      }))
    metrics_.count_store(Metrics::StoreEvent::write);
}

SharedStore::Lock SharedStore::lock_segmentation(const std::string& mesh_id,
                                                 const std::string& levels_key,
                                                 const std::string& token, int64_t ttl_ms) {
  const auto got = attempt(
      "lock", [&] { return redis_.set_if_absent(lock_key(mesh_id, levels_key), token, ttl_ms); });
  if (!got) return Lock::unavailable;
  return *got ? Lock::held : Lock::busy;
}

void SharedStore::unlock_segmentation(const std::string& mesh_id, const std::string& levels_key,
                                      const std::string& token) {
  attempt("unlock", [&] {
    redis_.del_if_equal(lock_key(mesh_id, levels_key), token);
    return true;
  });
}

bool SharedStore::reachable() {
  return attempt("ping",
                 [&] {
                   redis_.ping();
                   return true;
                 })
      .value_or(false);
}

}  // namespace quadgrasp::server
