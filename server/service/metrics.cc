#include "server/service/metrics.h"

#include <cstdio>

namespace quadgrasp::server {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Label values are our own route patterns, but escape them as the format says anyway.
std::string label(const std::string& v) {
  std::string out;
  for (char c : v) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}

void counter(std::string& out, const char* name, const char* help, uint64_t value) {
  out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " counter\n" + name +
         " " + std::to_string(value) + "\n";
}

}  // namespace

void Metrics::observe_request(const std::string& route, int status, double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{route, status}];
  Histogram& h = durations_[route];
  ++h.count;
  h.sum += seconds;
  for (size_t i = 0; i < kBuckets.size(); ++i)
    if (seconds <= kBuckets[i]) {
      ++h.buckets[i];
      break;
    }
}

std::string Metrics::render(const std::vector<Gauge>& gauges) const {
  std::string out;
  out.reserve(4096);
  {
    std::lock_guard lock(mutex_);
    out +=
        "# HELP quadgrasp_requests_total HTTP requests answered, by route pattern and status\n"
        "# TYPE quadgrasp_requests_total counter\n";
    for (const auto& [key, n] : requests_)
      out += "quadgrasp_requests_total{route=\"" + label(key.first) + "\",status=\"" +
             std::to_string(key.second) + "\"} " + std::to_string(n) + "\n";
    out +=
        "# HELP quadgrasp_request_duration_seconds Time from a request's first byte to its answer, "
        "by route\n"
        "# TYPE quadgrasp_request_duration_seconds histogram\n";
    for (const auto& [route, h] : durations_) {
      const std::string r = label(route);
      uint64_t cumulative = 0;
      for (size_t i = 0; i < kBuckets.size(); ++i) {
        cumulative += h.buckets[i];
        out += "quadgrasp_request_duration_seconds_bucket{route=\"" + r + "\",le=\"" +
               number(kBuckets[i]) + "\"} " + std::to_string(cumulative) + "\n";
      }
      out += "quadgrasp_request_duration_seconds_bucket{route=\"" + r + "\",le=\"+Inf\"} " +
             std::to_string(h.count) + "\n";
      out += "quadgrasp_request_duration_seconds_sum{route=\"" + r + "\"} " + number(h.sum) + "\n";
      out += "quadgrasp_request_duration_seconds_count{route=\"" + r + "\"} " +
             std::to_string(h.count) + "\n";
    }
  }
  counter(out, "quadgrasp_cache_hits_total", "Requests whose segmentation was in the cache",
          cache_hits_.load());
  counter(out, "quadgrasp_cache_misses_total", "Requests whose segmentation was not in the cache",
          cache_misses_.load());
  counter(out, "quadgrasp_segmentations_total",
          "Segmentations computed (with their planning structures)", segmentations_.load());
  counter(out, "quadgrasp_imports_total", "Mesh files and arrays imported", imports_.load());
  for (const Gauge& g : gauges)
    out += "# HELP " + g.name + " " + g.help + "\n# TYPE " + g.name + " gauge\n" + g.name + " " +
           number(g.value) + "\n";
  return out;
}

}  // namespace quadgrasp::server
