// Concurrent calls for the same key compute once (DESIGN §2: "concurrent requests for
// the same uncached mesh compute it once").
//
// run(key, make): if no call for `key` is in flight, this one is the leader and runs
// make(); calls that arrive meanwhile wait and share its result, or its exception
// (nothing failed is remembered: the next call after a failure tries again). Callers
// wait on their own threads, never on a compute worker. waiting(key) counts the calls
// that joined the one in flight for key (tests use it to know every caller has joined).
// Thread-safe.
#pragma once

#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

namespace quadgrasp::server {

template <class V>
class SingleFlight {
 public:
  using Ptr = std::shared_ptr<const V>;

  SingleFlight() = default;
  SingleFlight(const SingleFlight&) = delete;  // waiters hold on to its flights
  SingleFlight& operator=(const SingleFlight&) = delete;

  Ptr run(const std::string& key, const std::function<Ptr()>& make, bool* leader = nullptr) {
    std::promise<Ptr> promise;
    std::shared_future<Ptr> shared;
    bool lead = false;
    {
      std::lock_guard lock(mutex_);
      auto it = inflight_.find(key);
      if (it != inflight_.end()) {
        shared = it->second.result;
        ++it->second.waiting;
      } else {
        shared = promise.get_future().share();
        inflight_.emplace(key, InFlight{shared, 0});
        lead = true;
      }
    }
    if (leader) *leader = lead;
    if (!lead) return shared.get();
    try {
      Ptr value = make();
      forget(key);
      promise.set_value(value);
      return value;
    } catch (...) {
      forget(key);
      promise.set_exception(std::current_exception());
      throw;
    }
  }

  size_t in_flight() const {
    std::lock_guard lock(mutex_);
    return inflight_.size();
  }

  // Calls waiting for the leader of key's call in flight (0 when none is in flight).
  size_t waiting(const std::string& key) const {
    std::lock_guard lock(mutex_);
    auto it = inflight_.find(key);
    return it == inflight_.end() ? 0 : it->second.waiting;
  }

 private:
  void forget(const std::string& key) {
    std::lock_guard lock(mutex_);
    inflight_.erase(key);
  }

  struct InFlight {
    std::shared_future<Ptr> result;
    size_t waiting = 0;  // callers that joined the leader
  };
  mutable std::mutex mutex_;
  std::unordered_map<std::string, InFlight> inflight_;
};

}  // namespace quadgrasp::server
