#pragma once
// Service metrics, rendered in the Prometheus text exposition format (GET /metrics).
// Counters and histograms are updated from any thread; one mutex guards them (the request
// rate is bounded by the renderer, so contention is not a concern).
#include <array>
#include <atomic>
#include <map>
#include <optional>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace tpps::server {

/// A cumulative histogram with fixed bucket bounds (seconds).
class Histogram {
 public:
  explicit Histogram(std::vector<double> bounds);
  void observe(double value);
  /// Appends `name_bucket{labels,le=...}`, `name_sum`, `name_count` lines.
  void write(std::string& out, const std::string& name, const std::string& labels) const;

 private:
  std::vector<double> bounds_;
  std::vector<unsigned long long> counts_;  // one per bound, plus +Inf
  double sum_ = 0.0;
  unsigned long long count_ = 0;
};

/// Where a render's time went (one observation per finished job).
struct StageTimes {
  double queue_wait_s = 0, compile_s = 0, render_s = 0, readback_s = 0, encode_s = 0;
};

class Metrics {
 public:
  Metrics();
  /// One finished HTTP exchange (every response, including httplib's own 404/413).
  void count_request(const std::string& route, int status, double seconds);
  /// A job that ran on the render thread; `method` is the method that ran (after auto);
  /// cache_hit says whether the program was reused (nullopt: not known, e.g. intersect).
  void count_render(const std::string& kind, const std::string& method, const StageTimes& times,
                    std::optional<bool> cache_hit);
  /// A job that did not produce a result: "queue_full", "deadline", "cancelled".
  void count_rejected(const std::string& reason);
  /// Time the render queue's worker spent running a job (draw and read-back, or a CPU
  /// method), whatever its outcome: busy seconds ÷ wall seconds is the render thread's load.
  void add_render_busy(double seconds);

  std::atomic<long> queue_depth{0};        // jobs waiting for the render thread
  std::atomic<long> renders_in_flight{0};  // jobs on the render thread (0 or 1)
  std::atomic<int> ready{0};               // 1 once the GL context is up (0 while it is rebuilt)
  std::atomic<long> context_rebuilds{0};   // GL contexts rebuilt after a failed draw
  std::atomic<long> context_renewals{0};   // GL contexts replaced after many compiles

  /// The whole exposition text.
  std::string text() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, unsigned long long> requests_;
  std::map<std::string, Histogram> latency_;  // by route
  std::map<std::string, Histogram> stages_;   // by labels: stage, kind, method
  std::map<std::string, unsigned long long> renders_;
  std::map<std::string, unsigned long long> rejected_;
  unsigned long long cache_hits_ = 0, cache_misses_ = 0;
  double compile_seconds_ = 0.0;
  double busy_seconds_ = 0.0;
};

}  // namespace tpps::server
