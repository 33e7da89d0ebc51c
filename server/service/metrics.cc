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

template <class H, size_t N>
void add(H& h, const std::array<double, N>& buckets, double seconds) {
  ++h.count;
  h.sum += seconds;
  for (size_t i = 0; i < N; ++i)
    if (seconds <= buckets[i]) {
      ++h.buckets[i];
      break;
    }
}

// One histogram family: `label_name` is its one label (route, op).
template <class H, size_t N>
void histograms(std::string& out, const char* name, const char* help, const char* label_name,
                const std::map<std::string, H>& family, const std::array<double, N>& buckets) {
  out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " histogram\n";
  for (const auto& [value, h] : family) {
    const std::string l = std::string(label_name) + "=\"" + label(value) + "\"";
    uint64_t cumulative = 0;
    for (size_t i = 0; i < N; ++i) {
      cumulative += h.buckets[i];
      out += std::string(name) + "_bucket{" + l + ",le=\"" + number(buckets[i]) + "\"} " +
             std::to_string(cumulative) + "\n";
    }
    out += std::string(name) + "_bucket{" + l + ",le=\"+Inf\"} " + std::to_string(h.count) + "\n";
    out += std::string(name) + "_sum{" + l + "} " + number(h.sum) + "\n";
    out += std::string(name) + "_count{" + l + "} " + std::to_string(h.count) + "\n";
  }
}

}  // namespace

void Metrics::observe_request(const std::string& route, int status, double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{route, status}];
  add(durations_[route], kBuckets, seconds);
}

void Metrics::observe_store(const std::string& op, double seconds) {
  std::lock_guard lock(mutex_);
  add(store_durations_[op], kStoreBuckets, seconds);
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
    histograms(out, "quadgrasp_request_duration_seconds",
               "Time from a request's first byte to its answer, by route", "route", durations_,
               kBuckets);
    histograms(out, "quadgrasp_store_operation_seconds", "Time of each shared-store call, by call",
               "op", store_durations_, kStoreBuckets);
  }
  counter(out, "quadgrasp_cache_hits_total", "Requests whose segmentation was in the cache",
          cache_hits_.load());
  counter(out, "quadgrasp_cache_misses_total", "Requests whose segmentation was not in the cache",
          cache_misses_.load());
  counter(out, "quadgrasp_segmentations_total",
          "Segmentations computed (with their planning structures)", segmentations_.load());
  counter(out, "quadgrasp_imports_total", "Mesh files and arrays imported", imports_.load());
  static constexpr std::array<std::pair<const char*, const char*>, 6> kStore = {{
      {"quadgrasp_store_hits_total", "Meshes found in the shared store"},
      {"quadgrasp_store_misses_total", "Meshes looked for in the shared store and not there"},
      {"quadgrasp_store_writes_total", "Values written to the shared store"},
      {"quadgrasp_store_errors_total", "Shared-store calls that failed (down, slow, refused)"},
      {"quadgrasp_store_rejected_total",
       "Values read from the shared store that failed their checks (treated as misses)"},
      {"quadgrasp_store_skipped_total",
       "Shared-store calls not tried because the store had just failed"},
  }};
  for (size_t i = 0; i < kStore.size(); ++i)
    counter(out, kStore[i].first, kStore[i].second, store_[i].load());
  for (const Gauge& g : gauges)
    out += "# HELP " + g.name + " " + g.help + "\n# TYPE " + g.name + " gauge\n" + g.name + " " +
           number(g.value) + "\n";
  return out;
}

}  // namespace quadgrasp::server
