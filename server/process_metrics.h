#pragma once
// Process facts for /metrics in the Prometheus conventions (process_* names as the client
// libraries write them): resident memory, CPU seconds, open descriptors, start time, and
// tpps_build_info. Read from /proc/self on each scrape.
#include <string>

namespace tpps::server {

/// process_resident_memory_bytes, process_virtual_memory_bytes, process_cpu_seconds_total,
/// process_open_fds, process_max_fds, process_start_time_seconds, process_threads.
std::string process_metrics();

/// tpps_build_info{version, renderer} 1 (renderer: the GL renderer string, "" before the
/// context is up).
std::string build_info_metric(const std::string& renderer);

}  // namespace tpps::server
