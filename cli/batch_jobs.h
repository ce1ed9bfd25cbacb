#pragma once
// The job list of `tpps batch`: from a directory of scenes, a JSONL file, or a turntable.
// Reading a job never throws for a bad job: the job carries its error, and the batch goes on.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tpps::cli {

/// Why a job cannot run (the JSON path of the offending field, when there is one).
struct JobError {
  std::string path, message, kind;
};

/// The JobError for the exception being handled (call it inside a catch block): a UserError
/// keeps its path and kind, an IoError is "io_error", anything else "internal".
JobError current_job_error();

/// One output to render.
struct Job {
  std::size_t index = 0;       // position in the full list (shards select by it)
  std::string source;          // "scenes/a.json", "jobs.jsonl:3", "spin.json frame 7"
  std::string name;            // sanitized output stem, unique in the batch
  std::string format_hint;     // "png"/"exr" from a JSONL output name's extension, else ""
  nlohmann::json request;      // the scene JSON (only when !error)
  std::optional<JobError> error;
};

/// Every `*.json` entry directly in `dir` (not hidden ones, not batch-report*.json), sorted
/// by name; output stem = file stem. One that is not a regular file (a directory, a device,
/// a FIFO) becomes a failed job.
/// Throws UserError("", ...) when `dir` cannot be listed.
std::vector<Job> jobs_from_directory(const std::string& dir);

/// One job per non-blank line: {"scene": SCENE-or-"path.json", "output": "name"}; a scene
/// path is relative to the JSONL file; "output" defaults to the scene file's stem or
/// "job-<index>"; a line (or scene file) over kMaxInputBytes is a failed job. Throws
/// UserError("", ...) when the file cannot be read or is not a regular file.
std::vector<Job> jobs_from_jsonl(const std::string& path);

/// `frames` frames of `scene` with the orbit camera's θ = θ₀ + 2π·k/frames (θ₀: the scene's
/// theta, φ and radius unchanged). Throws UserError for an unreadable or invalid scene and
/// for an eye/target camera (a turntable needs an orbit).
std::vector<Job> jobs_from_turntable(const std::string& scene_path, std::size_t frames);

/// Gives every job a unique name: a job whose sanitized name is empty gets "job-<index>";
/// a later job that collides with an earlier one fails with a JobError at "output".
void assign_unique_names(std::vector<Job>& jobs);

}  // namespace tpps::cli
