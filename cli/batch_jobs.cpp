#include "cli/batch_jobs.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>

#include "cli/batch_names.h"
#include "cli/cli_common.h"
#include "renderer/core/error.h"
#include "renderer/scene/scene_json.h"

namespace tpps::cli {

namespace fs = std::filesystem;

JobError current_job_error() {
  try {
    throw;
  } catch (const UserError& e) {
    return {e.path(), e.message(), e.kind()};
  } catch (const IoError& e) {
    return {"", e.what(), IoError::kind()};
  } catch (const std::exception& e) {
    return {"", e.what(), "internal"};
  } catch (...) {
    return {"", "unknown exception", "internal"};
  }
}

namespace {
std::string lower_extension(const std::string& name) {
  std::string ext = fs::path(name).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// Reads and parses one scene file into `job` (or records why not: nothing a file holds
// may stop the batch).
void load_scene_file(Job& job, const std::string& path, const std::string& field) {
  try {
    job.request = parse_json_text(read_input(path));
  } catch (...) {
    job.error = current_job_error();
    if (!field.empty()) job.error->path = field;
  }
}
}  // namespace

std::vector<Job> jobs_from_directory(const std::string& dir) {
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) throw UserError("", "cannot list '" + dir + "': " + ec.message(), "bad_input");
  std::vector<fs::path> files;
  for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string file = it->path().filename().string();
    // Hidden files (the batch manifest) and batch reports are never scenes.
    if (file.empty() || file[0] == '.' || file.rfind("batch-report", 0) == 0) continue;
    // One that is not a regular file (a directory, a device) is read and refused as a failed job.
    if (lower_extension(file) == ".json") files.push_back(it->path());
  }
  if (ec) throw UserError("", "cannot list '" + dir + "': " + ec.message(), "bad_input");
  std::sort(files.begin(), files.end());
  std::vector<Job> jobs;
  for (const fs::path& f : files) {
    Job job;
    job.index = jobs.size();
    job.source = f.string();
    job.name = sanitize_output_name(f.stem().string());
    load_scene_file(job, f.string(), "");
    jobs.push_back(std::move(job));
  }
  return jobs;
}

std::vector<Job> jobs_from_jsonl(const std::string& path) {
  const fs::path base = fs::path(path).parent_path();
  std::vector<Job> jobs;
  for_each_line(path, kMaxInputBytes, [&](std::size_t line_no, const std::string* line) {
    if (line && line->find_first_not_of(" \t\r") == std::string::npos) return;
    Job job;
    job.index = jobs.size();
    job.source = path + ":" + std::to_string(line_no);
    try {
      if (!line)
        throw UserError("", "line longer than the limit of " + std::to_string(kMaxInputBytes >> 20) + " MiB",
                        "bad_input");
      nlohmann::json j = parse_json_text(*line);
      if (!j.is_object()) throw UserError("", "expected an object {\"scene\": ..., \"output\": \"name\"}");
      for (const auto& [key, value] : j.items())
        if (key != "scene" && key != "output")
          throw UserError(key, "unknown field (a line has \"scene\" and \"output\")");
      if (!j.contains("scene")) throw UserError("scene", "missing (a scene object or a path to one)");
      std::string default_name;
      if (j["scene"].is_string()) {
        fs::path scene_path = j["scene"].get<std::string>();
        if (scene_path.is_relative()) scene_path = base / scene_path;
        default_name = scene_path.stem().string();
        load_scene_file(job, scene_path.string(), "scene");
      } else {
        job.request = j["scene"];
      }
      if (j.contains("output")) {
        if (!j["output"].is_string()) throw UserError("output", "expected a string (the output file name)");
        const std::string output = j["output"].get<std::string>();
        job.name = sanitize_output_name(output);
        const std::string ext = lower_extension(output);
        if (ext == ".png" || ext == ".exr") job.format_hint = ext.substr(1);
      } else {
        job.name = sanitize_output_name(default_name);
      }
    } catch (...) {
      job.error = current_job_error();
    }
    jobs.push_back(std::move(job));
  });
  return jobs;
}

std::vector<Job> jobs_from_turntable(const std::string& scene_path, std::size_t frames) {
  if (frames == 0) throw UserError("--turntable", "needs at least one frame", "bad_input");
  const nlohmann::json base = parse_json_text(read_input(scene_path));
  const Scene scene = parse_scene(base);  // a broken turntable scene is bad input, not N failures
  if (scene.camera.has_eye)
    throw UserError("camera.eye", "a turntable orbits the target: use \"camera\": {\"orbit\": {...}}", "bad_input");
  const std::string stem = sanitize_output_name(fs::path(scene_path).stem().string());
  std::vector<Job> jobs;
  for (std::size_t k = 0; k < frames; ++k) {
    Job job;
    job.index = k;
    job.source = scene_path + " frame " + std::to_string(k);
    job.name = frame_name(stem.empty() ? "frame" : stem, k, frames);
    job.request = base;
    nlohmann::json& camera = job.request["camera"];
    if (camera.is_null()) camera = nlohmann::json::object();
    nlohmann::json& orbit = camera["orbit"];
    if (orbit.is_null()) orbit = nlohmann::json::object();
    orbit["theta"] = scene.camera.theta + 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(frames);
    jobs.push_back(std::move(job));
  }
  return jobs;
}

void assign_unique_names(std::vector<Job>& jobs) {
  std::map<std::string, std::size_t> used;
  for (Job& job : jobs) {
    if (job.name.empty()) job.name = "job-" + std::to_string(job.index);
    auto [it, inserted] = used.emplace(job.name, job.index);
    if (!inserted && !job.error)
      job.error = JobError{"output",
                           "output name '" + job.name + "' is already used by job " + std::to_string(it->second),
                           "bad_input"};
  }
}

}  // namespace tpps::cli
