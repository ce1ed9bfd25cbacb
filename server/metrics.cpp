#include "server/metrics.h"

#include <cstdio>

namespace tpps::server {

namespace {
std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::vector<double> latency_bounds() {
  return {0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30, 60};
}

void help(std::string& out, const char* name, const char* type, const char* text) {
  out += std::string("# HELP ") + name + " " + text + "\n# TYPE " + name + " " + type + "\n";
}
}  // namespace

Histogram::Histogram(std::vector<double> bounds) : bounds_(std::move(bounds)), counts_(bounds_.size() + 1, 0) {}

void Histogram::observe(double value) {
  std::size_t i = 0;
  while (i < bounds_.size() && value > bounds_[i]) ++i;
  ++counts_[i];
  sum_ += value;
  ++count_;
}

void Histogram::write(std::string& out, const std::string& name, const std::string& labels) const {
  const std::string sep = labels.empty() ? "" : ",";
  unsigned long long cumulative = 0;
  for (std::size_t i = 0; i < bounds_.size(); ++i) {
    cumulative += counts_[i];
    out += name + "_bucket{" + labels + sep + "le=\"" + number(bounds_[i]) + "\"} " + std::to_string(cumulative) + "\n";
  }
  cumulative += counts_.back();
  out += name + "_bucket{" + labels + sep + "le=\"+Inf\"} " + std::to_string(cumulative) + "\n";
  const std::string braces = labels.empty() ? "" : "{" + labels + "}";
  out += name + "_sum" + braces + " " + number(sum_) + "\n";
  out += name + "_count" + braces + " " + std::to_string(count_) + "\n";
}

Metrics::Metrics() = default;

void Metrics::count_request(const std::string& route, int status, double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{route, status}];
  latency_.try_emplace(route, latency_bounds()).first->second.observe(seconds);
}

void Metrics::count_render(const std::string& kind, const std::string& method, const StageTimes& t,
                           std::optional<bool> cache_hit) {
  std::lock_guard lock(mutex_);
  ++renders_[kind];
  auto observe = [&](const char* stage, double seconds) {
    const std::string labels = "stage=\"" + std::string(stage) + "\",kind=\"" + kind + "\",method=\"" + method + "\"";
    stages_.try_emplace(labels, latency_bounds()).first->second.observe(seconds);
  };
  observe("queue_wait", t.queue_wait_s);
  if (kind != "render") {  // intersect: no per-stage split
    observe("render", t.render_s);
    return;
  }
  observe("compile", t.compile_s);
  observe("render", t.render_s);
  observe("readback", t.readback_s);
  observe("encode", t.encode_s);
  if (cache_hit) (*cache_hit ? cache_hits_ : cache_misses_) += 1;
  compile_seconds_ += t.compile_s;
}

void Metrics::add_render_busy(double seconds) {
  std::lock_guard lock(mutex_);
  busy_seconds_ += seconds;
}

void Metrics::count_rejected(const std::string& reason) {
  std::lock_guard lock(mutex_);
  ++rejected_[reason];
}

std::string Metrics::text() const {
  std::lock_guard lock(mutex_);
  std::string out;
  help(out, "tpps_up", "gauge", "1 once the GL context is up and the service renders.");
  out += "tpps_up " + std::to_string(ready.load()) + "\n";
  help(out, "tpps_http_requests_total", "counter", "HTTP responses by route and status.");
  for (const auto& [key, n] : requests_)
    out += "tpps_http_requests_total{route=\"" + key.first + "\",status=\"" + std::to_string(key.second) + "\"} " +
           std::to_string(n) + "\n";
  help(out, "tpps_http_request_duration_seconds", "histogram", "Time from request headers to response, by route.");
  for (const auto& [route, h] : latency_) h.write(out, "tpps_http_request_duration_seconds", "route=\"" + route + "\"");
  help(out, "tpps_queue_depth", "gauge", "Jobs waiting for the render thread.");
  out += "tpps_queue_depth " + std::to_string(queue_depth.load()) + "\n";
  help(out, "tpps_renders_in_flight", "gauge", "Jobs running on the render thread.");
  out += "tpps_renders_in_flight " + std::to_string(renders_in_flight.load()) + "\n";
  help(out, "tpps_renders_total", "counter", "Finished jobs by kind (render, intersect).");
  for (const auto& [kind, n] : renders_) out += "tpps_renders_total{kind=\"" + kind + "\"} " + std::to_string(n) + "\n";
  help(out, "tpps_jobs_rejected_total", "counter", "Jobs that produced no result, by reason.");
  for (const auto& [reason, n] : rejected_)
    out += "tpps_jobs_rejected_total{reason=\"" + reason + "\"} " + std::to_string(n) + "\n";
  help(out, "tpps_render_stage_seconds", "histogram",
       "Per finished job, by kind and method: queue wait, program compile, tile rendering, read-back, image encode.");
  for (const auto& [labels, h] : stages_) h.write(out, "tpps_render_stage_seconds", labels);
  help(out, "tpps_program_cache_hits_total", "counter", "Jobs that reused a compiled GL program.");
  out += "tpps_program_cache_hits_total " + std::to_string(cache_hits_) + "\n";
  help(out, "tpps_program_cache_misses_total", "counter", "Jobs that compiled a new GL program.");
  out += "tpps_program_cache_misses_total " + std::to_string(cache_misses_) + "\n";
  help(out, "tpps_gpu_context_rebuilds_total", "counter", "GL contexts rebuilt after a draw failed in the GL layer.");
  out += "tpps_gpu_context_rebuilds_total " + std::to_string(context_rebuilds.load()) + "\n";
  help(out, "tpps_gpu_context_renewals_total", "counter",
       "GL contexts replaced on purpose after many program compiles (llvmpipe keeps memory per compile).");
  out += "tpps_gpu_context_renewals_total " + std::to_string(context_renewals.load()) + "\n";
  help(out, "tpps_render_busy_seconds_total", "counter",
       "Time the render thread spent on jobs (compile, draw, read-back; CPU methods): its load is the rate.");
  out += "tpps_render_busy_seconds_total " + number(busy_seconds_) + "\n";
  help(out, "tpps_compile_seconds_total", "counter", "Time spent compiling GL programs.");
  out += "tpps_compile_seconds_total " + number(compile_seconds_) + "\n";
  return out;
}

}  // namespace tpps::server
