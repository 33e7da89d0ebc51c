// Counters and histograms of the server, rendered in the Prometheus text format
// (version 0.0.4) at GET /metrics.
//
//   quadgrasp_requests_total{route,status}          counter
//   quadgrasp_request_duration_seconds{route}       histogram (first byte to answer written)
//   quadgrasp_cache_hits_total / _misses_total      counters (a hit: the segmentation was stored)
//   quadgrasp_segmentations_total                   counter (segmentations computed)
//   quadgrasp_imports_total                         counter (mesh files parsed)
//   quadgrasp_store_{hits,misses,writes,errors,rejected,skipped}_total
//                                                   counters of the shared store (--store):
//                                                   rejected = a value that failed its checks,
//                                                   skipped = not tried while it was down
//   quadgrasp_store_operation_seconds{op}           histogram of each store call
// and, sampled when rendered, the gauges the caller passes in (quadgrasp_cache_bytes,
// quadgrasp_queue_depth, quadgrasp_workers, ...). `route` is the route's pattern
// (/v1/meshes/{id}), never the raw path, so its values are few. Thread-safe.
#pragma once

#include <array>
#include <atomic>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace quadgrasp::server {

struct Gauge {
  std::string name, help;
  double value = 0;
};

class Metrics {
 public:
  Metrics() = default;
  Metrics(const Metrics&) = delete;  // one set of counters per server
  Metrics& operator=(const Metrics&) = delete;
  void observe_request(const std::string& route, int status, double seconds);
  void count_cache_hit() { cache_hits_.fetch_add(1); }
  void count_cache_miss() { cache_misses_.fetch_add(1); }
  void count_segmentation() { segmentations_.fetch_add(1); }
  void count_import() { imports_.fetch_add(1); }

  enum class StoreEvent { hit, miss, write, error, rejected, skipped };
  void count_store(StoreEvent event) { store_[size_t(event)].fetch_add(1); }
  void observe_store(const std::string& op, double seconds);

  std::string render(const std::vector<Gauge>& gauges) const;

  static constexpr std::array<double, 14> kBuckets = {0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1,
                                                      0.25,  0.5,    1,     2.5,  5,     10,   30};
  // A store call on a healthy network takes well under a millisecond.
  static constexpr std::array<double, 14> kStoreBuckets = {
      0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 5};

 private:
  struct Histogram {
    std::array<uint64_t, kBuckets.size()> buckets{};  // cumulative at render time, per bucket here
    uint64_t count = 0;
    double sum = 0;
  };
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, uint64_t> requests_;
  std::map<std::string, Histogram> durations_, store_durations_;
  std::atomic<uint64_t> cache_hits_{0}, cache_misses_{0}, segmentations_{0}, imports_{0};
  std::array<std::atomic<uint64_t>, 6> store_{};
};

}  // namespace quadgrasp::server
