#include "cli/batch_report.h"

#include <nlohmann/json.hpp>

namespace tpps::cli {

std::string report_text(const ReportHeader& header, const std::vector<Job>& jobs, const std::vector<Outcome>& outcomes,
                        const ProgressState& state) {
  nlohmann::json entries = nlohmann::json::array();
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const Outcome& o = outcomes[i];
    nlohmann::json j = {{"index", jobs[i].index}, {"source", jobs[i].source}, {"status", o.status}};
    if (!o.output.empty()) j["output"] = o.output;
    if (!o.request_hash.empty()) j["request_hash"] = o.request_hash;
    if (o.has_stats) {
      j["timings_ms"] = {{"compile", o.compile_ms}, {"render", o.render_ms}, {"readback", o.readback_ms},
                         {"encode", o.encode_ms},   {"write", o.write_ms},   {"total", o.total_ms}};
      j["cache_hit"] = o.cache_hit;
    }
    if (o.error) j["error"] = {{"path", o.error->path}, {"message", o.error->message}, {"kind", o.error->kind}};
    entries.push_back(std::move(j));
  }
  nlohmann::json report = {{"tpps_version", TPPS_VERSION},
                           {"input", header.input},
                           {"output_dir", header.output_dir},
                           {"shard", header.shard},
                           {"backend", header.backend},
                           {"renderer", header.renderer},
                           {"summary",
                            {{"jobs_total", header.jobs_total},
                             {"jobs", jobs.size()},
                             {"rendered", state.rendered},
                             {"skipped", state.skipped},
                             {"failed", state.failed},
                             {"programs_compiled", header.programs_compiled},
                             {"wall_s", state.elapsed_s},
                             {"frames_per_s", frames_per_second(state)}}},
                           {"jobs", std::move(entries)}};
  return report.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace tpps::cli
