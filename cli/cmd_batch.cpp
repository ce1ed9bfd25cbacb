// `tpps batch INPUT -o DIR`: many scenes (a directory, a JSONL file or a turntable) through
// one GL context. Bad jobs are reported and skipped over; outputs are written atomically and
// recorded in a manifest, so a killed batch resumes where it stopped.
#include <algorithm>
#include <chrono>
#include <deque>
#include <filesystem>
#include <functional>
#include <future>
#include <thread>
#include <iostream>
#include <memory>
#include <optional>
#include <set>

#include <cerrno>
#include <cstring>

#include <unistd.h>

#include "cli/batch_jobs.h"
#include "cli/batch_manifest.h"
#include "cli/batch_names.h"
#include "cli/batch_progress.h"
#include "cli/batch_report.h"
#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/scene_set.h"
#include "cli/term_style.h"
#include "renderer/core/error.h"
#include "renderer/image/image_encode.h"
#include "renderer/api/render_api.h"
#include "renderer/plan/render_plan.h"
#include "renderer/scene/scene_json.h"

namespace tpps::cli {

namespace fs = std::filesystem;

namespace {
using Clock = std::chrono::steady_clock;
double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

struct BatchArgs {
  std::string input, output_dir, format, shard = "0/1", backend;
  std::vector<std::string> sets;
  std::size_t turntable = 0;
  int width = 0, height = 0;
  bool force = false, quiet = false;
};

/// A job's encoded and written output (computed on an encoder thread).
struct Written {
  std::size_t size = 0;
  std::string hash;
  DrawStats stats;
  double encode_ms = 0, write_ms = 0;
};

/// A job whose draw is queued on the device (or, for CPU methods, already done); an encoder
/// thread waits for the frame, encodes, hashes and writes it.
struct InFlight {
  std::size_t slot = 0;
  Clock::time_point start;
  std::future<Written> written;
};

class BatchRun {
 public:
  explicit BatchRun(const BatchArgs& a)
      : args_(a), shard_(parse_shard(a.shard)), sets_(parse_sets(a.sets)), colour_(colour_enabled(STDERR_FILENO)) {}

  // Exit 0 all jobs done; 3 some job failed (bad scene, render error: see the report); 1 when
  // a job failed for the environment's sake (I/O error, internal error) or the report could
  // not be written.
  int run() {
    prepare_output_dir();
    collect();
    Progress::Mode mode = args_.quiet                ? Progress::Mode::Quiet
                          : ::isatty(STDERR_FILENO) ? Progress::Mode::Bar
                                                    : Progress::Mode::Lines;
    progress_ = std::make_unique<Progress>(mode, std::cerr, std::cerr, std::chrono::seconds(2));
    progress_->start_rendering();
    render_all();
    if (first_start_) state_.elapsed_s = std::chrono::duration<double>(Clock::now() - *first_start_).count();
    progress_->finish(state_);
    write_report();
    if (!args_.quiet) std::cout << summary() << std::endl;
    if (!state_.failed) return kExitOk;
    for (const Outcome& o : outcomes_)
      if (o.status == "failed" && o.error && (o.error->kind == IoError::kind() || o.error->kind == "internal"))
        return kExitFailure;
    return kExitCheckFailed;
  }

 private:
  // Creates the output directory and removes this shard's report of an earlier run, so a
  // stale report never outlives a run that fails, whatever the reason.
  void prepare_output_dir() {
    std::error_code ec;
    fs::create_directories(args_.output_dir, ec);
    std::error_code type_ec;
    if (!fs::is_directory(args_.output_dir, type_ec)) {
      const std::string message = "cannot create output directory '" + args_.output_dir + "'" +
                                  (ec ? ": " + ec.message() : std::string());
      if (!ec || ec.value() == ENOTDIR || ec.value() == EEXIST || ec.value() == ENOENT)
        throw UserError("-o", message, "bad_output");
      throw IoError(message);
    }
    if (::unlink(report_path().c_str()) != 0 && errno != ENOENT)
      throw IoError("cannot remove the previous report '" + report_path() + "': " + std::strerror(errno));
  }

  // Builds the job list, selects this shard's jobs and marks the complete ones skipped.
  void collect() {
    std::error_code ec;
    std::vector<Job> all;
    if (args_.turntable) all = jobs_from_turntable(args_.input, args_.turntable);
    else if (fs::is_directory(args_.input, ec)) all = jobs_from_directory(args_.input);
    else all = jobs_from_jsonl(args_.input);
    if (all.empty()) throw UserError("", "no jobs in '" + args_.input + "'", "bad_input");
    assign_unique_names(all);
    total_jobs_ = all.size();
    for (Job& j : all)
      if (shard_.selects(j.index)) jobs_.push_back(std::move(j));
    outcomes_.resize(jobs_.size());
    state_.total = jobs_.size();
    load_manifests();
    manifest_path_ = (fs::path(args_.output_dir) / (std::string(kManifestPrefix) + shard_.suffix() + ".json")).string();
    for (std::size_t i = 0; i < jobs_.size(); ++i) {
      try {
        prepare(i);
      } catch (...) {
        if (!jobs_[i].error) jobs_[i].error = current_job_error();
      }
    }
    remove_stale_temporaries();
  }

  void load_manifests() {
    std::error_code ec;
    for (fs::directory_iterator it(args_.output_dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string file = it->path().filename().string();
      if (file.rfind(kManifestPrefix, 0) != 0 || it->path().extension() != ".json") continue;
      try {
        manifest_.merge_json(parse_json_text(read_input(it->path().string())));
      } catch (...) {
        // An unreadable manifest only costs re-renders.
      }
    }
  }

  // Applies the command-line overrides, names the output, and decides render vs skip.
  void prepare(std::size_t i) {
    Job& job = jobs_[i];
    Outcome& o = outcomes_[i];
    if (job.error) return;  // reported when its turn comes
    nlohmann::json& request = job.request;
    apply_sets(request, sets_);  // a pointer this scene has no place for fails this job
    std::string format = !args_.format.empty() ? args_.format : job.format_hint;
    if (request.is_object()) {
      nlohmann::json& image = request["image"];
      if (image.is_null()) image = nlohmann::json::object();
      if (image.is_object()) {
        if (!format.empty()) image["format"] = format;
        else if (image.contains("format") && image["format"] == "exr") format = "exr";
        if (args_.width) image["width"] = args_.width;
        if (args_.height) image["height"] = args_.height;
      }
    }
    if (format.empty()) format = "png";  // the default; an invalid image.format fails in parse_scene
    o.format = format;
    o.output = job.name + "." + format;
    o.request_hash = request_hash(request, format);
    if (args_.force) return;
    const fs::path path = fs::path(args_.output_dir) / o.output;
    const ManifestEntry* entry = manifest_.find(o.output);
    std::error_code ec;
    if (!entry || !fs::is_regular_file(path, ec) || fs::file_size(path, ec) != entry->bytes) return;
    try {
      if (manifest_.complete(o.output, o.request_hash, read_input(path.string(), entry->bytes))) o.status = "skipped";
    } catch (const UserError&) {
      // unreadable: render it again
    }
  }

  // A temporary file of an output we are about to write is a leftover of a killed run.
  void remove_stale_temporaries() {
    std::set<std::string> ours = {fs::path(manifest_path_).filename().string()};
    for (const Outcome& o : outcomes_)
      if (o.status == "pending" && !o.output.empty()) ours.insert(o.output);
    std::error_code ec;
    for (fs::directory_iterator it(args_.output_dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string file = it->path().filename().string();
      const auto pos = file.rfind(".tmp.");
      if (pos == std::string::npos || !ours.count(file.substr(0, pos))) continue;
      std::error_code remove_ec;
      fs::remove(it->path(), remove_ec);
    }
  }

  RenderDevice& device() {
    if (device_) return *device_;
    if (device_error_) throw InternalError(*device_error_);
    try {
      device_ = std::make_unique<RenderDevice>(backend_options(args_.backend));
    } catch (const std::exception& e) {
      device_error_ = e.what();
      throw;
    }
    return *device_;
  }

  void render_all() {
    // Jobs in flight: the device draws them in order while up to `encoders` of them are
    // encoded and written on their own threads; the manifest is updated here, in job order.
    const std::size_t encoders = std::max(2u, std::thread::hardware_concurrency());
    std::deque<InFlight> pending;
    for (std::size_t i = 0; i < jobs_.size(); ++i) {
      Outcome& o = outcomes_[i];
      if (o.status == "skipped") {
        ++state_.done;
        ++state_.skipped;
        progress_->update(state_);
        continue;
      }
      if (jobs_[i].error) {
        fail(i, *jobs_[i].error);
        continue;
      }
      if (std::optional<InFlight> current = start(i)) pending.push_back(std::move(*current));
      while (pending.size() > encoders) {
        finish(pending.front());
        pending.pop_front();
      }
    }
    for (InFlight& f : pending) finish(f);
  }

  // Parses and plans job `i`, queues its draw and hands the frame to an encoder thread;
  // nullopt when it failed already.
  std::optional<InFlight> start(std::size_t i) {
    InFlight f;
    f.slot = i;
    f.start = Clock::now();
    first_start();
    try {
      const Scene scene = parse_scene(jobs_[i].request);
      PreparedFrame prepared = prepare_render(scene);
      // Queued on the render thread; this thread goes on to the next job while it draws.
      auto frame = std::make_shared<std::future<RenderedFrame>>(submit_frame(device(), std::move(prepared)));
      const std::string path = (fs::path(args_.output_dir) / outcomes_[i].output).string();
      f.written = std::async(std::launch::async, [frame = std::move(frame), image = scene.image, path] {
        Written w;
        RenderOutput out = encode_rendered(frame->get(), image);
        w.stats = out.stats;
        w.encode_ms = out.encode_ms;
        const auto w0 = Clock::now();
        write_file_atomic(path, out.bytes);
        w.size = out.bytes.size();
        w.hash = content_hash({reinterpret_cast<const char*>(out.bytes.data()), out.bytes.size()});
        w.write_ms = ms_between(w0, Clock::now());
        return w;
      });
      return f;
    } catch (...) {
      fail(i, current_job_error());
    }
    return std::nullopt;
  }

  void finish(InFlight& f) {
    Outcome& o = outcomes_[f.slot];
    try {
      Written w = f.written.get();
      const DrawStats& stats = w.stats;
      o.encode_ms = w.encode_ms;
      const auto w0 = Clock::now();
      manifest_.set(o.output, {o.request_hash, w.size, w.hash});
      const std::string m = manifest_.to_json().dump(1);
      write_file_atomic(manifest_path_, std::vector<unsigned char>(m.begin(), m.end()));
      o.write_ms = w.write_ms + ms_between(w0, Clock::now());
      o.has_stats = true;
      o.cache_hit = stats.cache_hit;
      o.compile_ms = stats.compile_ms;
      o.render_ms = stats.render_ms;
      o.readback_ms = stats.readback_ms;
      if (renderer_.empty()) {
        renderer_ = stats.renderer;
        backend_ = stats.backend;
      }
      if (!stats.cache_hit && stats.backend != "cpu") ++programs_compiled_;
      o.status = "ok";
      o.total_ms = ms_between(f.start, Clock::now());
      ++state_.done;
      ++state_.rendered;
      state_.elapsed_s = std::chrono::duration<double>(Clock::now() - first_start()).count();
      progress_->update(state_);
    } catch (...) {
      fail(f.slot, current_job_error());
    }
  }

  Clock::time_point first_start() {
    if (!first_start_) first_start_ = Clock::now();
    return *first_start_;
  }

  void fail(std::size_t i, JobError error) {
    Outcome& o = outcomes_[i];
    o.status = "failed";
    o.error = std::move(error);
    ++state_.done;
    ++state_.failed;
    const std::string where = o.error->path.empty() ? "" : o.error->path + ": ";
    progress_->message("tpps batch: job " + std::to_string(jobs_[i].index) + " (" + jobs_[i].source + ") " +
                       paint("failed", Colour::Red, colour_) + ": " + where + o.error->message);
    progress_->update(state_);
  }

  std::string report_path() const {
    return (fs::path(args_.output_dir) / ("batch-report" + shard_.suffix() + ".json")).string();
  }

  void write_report() {
    ReportHeader header;
    header.input = args_.input;
    header.output_dir = args_.output_dir;
    header.shard = std::to_string(shard_.index) + "/" + std::to_string(shard_.count);
    header.backend = backend_;
    header.renderer = renderer_;
    header.jobs_total = total_jobs_;
    header.programs_compiled = programs_compiled_;
    const std::string text = report_text(header, jobs_, outcomes_, state_);
    write_file_atomic(report_path(), std::vector<unsigned char>(text.begin(), text.end()));
  }

  std::string summary() const {
    char rate[64];
    std::snprintf(rate, sizeof rate, "%.1f s (%.1f frames/s)", state_.elapsed_s, frames_per_second(state_));
    return "batch: " + std::to_string(state_.total) + " jobs: " + std::to_string(state_.rendered) + " rendered, " +
           std::to_string(state_.skipped) + " skipped, " + std::to_string(state_.failed) + " failed in " + rate +
           "; " + std::to_string(programs_compiled_) + " program(s) compiled; report: " + report_path();
  }

  BatchArgs args_;
  Shard shard_;
  std::vector<SceneSet> sets_;
  bool colour_;
  std::vector<Job> jobs_;
  std::vector<Outcome> outcomes_;
  std::size_t total_jobs_ = 0, programs_compiled_ = 0;
  Manifest manifest_;
  std::string manifest_path_, renderer_, backend_;
  ProgressState state_;
  std::unique_ptr<Progress> progress_;
  std::unique_ptr<RenderDevice> device_;
  std::optional<std::string> device_error_;
  std::optional<Clock::time_point> first_start_;
};
}  // namespace

static void register_batch(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<BatchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "batch",
      "Render many scenes through one GL context: a directory of *.json scenes, a JSONL file\n"
      "(one {\"scene\": SCENE|\"path.json\", \"output\": \"name\"} per line) or a turntable.\n"
      "Outputs are written atomically into DIR with a manifest: a re-run skips complete ones.\n"
      "Writes DIR/batch-report.json; exit 0 when every job succeeded, 3 when any failed (1 when\n"
      "one failed for an I/O or internal error). Progress on stderr (a bar on a terminal).\n"
      "  tpps batch scenes/ -o out/\n"
      "  tpps batch jobs.jsonl -o out/ --format exr --shard 0/4\n"
      "  tpps batch --turntable 120 examples/tetrahedron.json -o spin/ --width 320 --height 240");
  cmd->add_option("input", args->input, "a directory of scenes, a .jsonl file, or (with --turntable) one scene")
      ->required();
  cmd->add_option("-o,--output-dir", args->output_dir, "output directory (created; outputs never leave it)")
      ->required();
  cmd->add_option("--turntable", args->turntable,
                  "render N frames of the scene orbiting theta through a full turn (phi fixed)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000000}));
  cmd->add_option("--format", args->format, "output format for every job (default: the scene's image.format)")
      ->check(CLI::IsMember({"png", "exr"}));
  cmd->add_option("--width", args->width, "image width for every job")->check(CLI::Range(1, 8192));
  cmd->add_option("--height", args->height, "image height for every job")->check(CLI::Range(1, 8192));
  cmd->add_flag("--force", args->force, "re-render outputs even when the manifest says they are complete");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress and no summary (job failures still go to stderr)");
  cmd->add_option("--shard", args->shard,
                  "I/N: render only the jobs whose index = I (mod N), 0 <= I < N (e.g. a Kubernetes "
                  "Indexed Job's $JOB_COMPLETION_INDEX)");
  add_set_option(*cmd, args->sets);
  add_backend_option(*cmd, args->backend);
  cmd->callback([args, &exit_code] {
    exit_code = guarded("batch", [&] { return BatchRun(*args).run(); });
  });
}

TPPS_REGISTER_COMMAND(50, register_batch);

}  // namespace tpps::cli
