#pragma once
// batch-report.json of `tpps batch`: what happened to every job of a run, and the totals.
#include <optional>
#include <string>
#include <vector>

#include "cli/batch_jobs.h"
#include "cli/batch_progress.h"

namespace tpps::cli {

/// What happened to one job (one entry of the report).
struct Outcome {
  std::string status = "pending";  // ok | skipped | failed
  std::string output, format, request_hash;
  bool has_stats = false, cache_hit = false;
  double compile_ms = 0, render_ms = 0, readback_ms = 0, encode_ms = 0, write_ms = 0, total_ms = 0;
  std::optional<JobError> error;
};

/// The run-wide facts of a report.
struct ReportHeader {
  std::string input, output_dir, shard, backend, renderer;
  std::size_t jobs_total = 0, programs_compiled = 0;
};

/// The report's text (README, `DIR/batch-report.json`); `outcomes[i]` belongs to `jobs[i]`.
/// Invalid UTF-8 (a file name, a message quoting a file) is replaced, never thrown on.
std::string report_text(const ReportHeader& header, const std::vector<Job>& jobs, const std::vector<Outcome>& outcomes,
                        const ProgressState& state);

}  // namespace tpps::cli
