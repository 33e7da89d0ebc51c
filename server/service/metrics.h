// Counters and histograms of the server, rendered in the Prometheus text format
// (version 0.0.4) at GET /metrics.
//
//   quadgrasp_requests_total{route,status}          counter
//   quadgrasp_request_duration_seconds{route}       histogram (first byte to answer written)
//   quadgrasp_cache_hits_total / _misses_total      counters (a hit: the segmentation was stored)
//   quadgrasp_segmentations_total                   counter (segmentations computed)
//   quadgrasp_imports_total                         counter (mesh files parsed)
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

  std::string render(const std::vector<Gauge>& gauges) const;

  static constexpr std::array<double, 14> kBuckets = {0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1,
                                                      0.25,  0.5,    1,     2.5,  5,     10,   30};

 private:
  struct Histogram {
    std::array<uint64_t, kBuckets.size()> buckets{};  // cumulative at render time, per bucket here
    uint64_t count = 0;
    double sum = 0;
  };
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, uint64_t> requests_;
  std::map<std::string, Histogram> durations_;
  std::atomic<uint64_t> cache_hits_{0}, cache_misses_{0}, segmentations_{0}, imports_{0};
};

}  // namespace quadgrasp::server
