// `tpps golden DIR`: render every NAME.json in DIR and compare it with NAME.png/NAME.exr beside
// it; on failure write NAME.actual.* and NAME.diff.png. `--update` blesses; `--junit FILE`
// writes a CI test report. The project's own golden tests run through this command.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/image_compare.h"
#include "cli/junit_report.h"
#include "cli/scene_set.h"
#include "cli/term_style.h"
#include "renderer/core/error.h"
#include "renderer/api/render_api.h"
#include "renderer/scene/scene_json.h"

namespace tpps::cli {

namespace fs = std::filesystem;

namespace {
using Clock = std::chrono::steady_clock;

struct GoldenArgs {
  std::string dir, output_dir, backend, junit;
  std::vector<std::string> sets;
  bool update = false;
};

void remove_quietly(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
}

std::string utc_timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

class GoldenRun {
 public:
  explicit GoldenRun(const GoldenArgs& a)
      : args_(a), sets_(parse_sets(a.sets)), colour_(colour_enabled(STDOUT_FILENO)),
        progress_(::isatty(STDERR_FILENO) == 1) {}

  int run() {
    std::error_code ec;
    if (!fs::is_directory(args_.dir, ec)) throw UserError("", "'" + args_.dir + "' is not a directory", "bad_input");
    std::vector<fs::path> scenes;
    for (fs::directory_iterator it(args_.dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string file = it->path().filename().string();
      std::error_code type_ec;
      if (it->is_regular_file(type_ec) && it->path().extension() == ".json" && file[0] != '.')
        scenes.push_back(it->path());
    }
    if (ec) throw UserError("", "cannot list '" + args_.dir + "': " + ec.message(), "bad_input");
    std::sort(scenes.begin(), scenes.end());
    if (scenes.empty()) throw UserError("", "no NAME.json scenes in '" + args_.dir + "'", "bad_input");
    out_dir_ = args_.output_dir.empty() ? fs::path(args_.dir) : fs::path(args_.output_dir);
    fs::create_directories(out_dir_, ec);
    if (!fs::is_directory(out_dir_)) throw UserError("--output-dir", "cannot create '" + out_dir_.string() + "'", "bad_output");
    const auto start = Clock::now();
    suite_.name = "tpps golden " + args_.dir;
    suite_.timestamp = utc_timestamp();
    fs::path dir_name = fs::absolute(args_.dir).lexically_normal();
    if (dir_name.filename().empty()) dir_name = dir_name.parent_path();  // "tests/golden/"
    classname_ = "golden." + dir_name.filename().string();
    device_ = std::make_unique<RenderDevice>(backend_options(args_.backend));
    std::size_t passed = 0, failed = 0;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
      show_progress(i, scenes.size(), scenes[i].stem().string());
      (run_case(scenes[i]) ? passed : failed)++;
    }
    clear_progress();
    suite_.time_s = std::chrono::duration<double>(Clock::now() - start).count();
    suite_.properties = {{"backend", device_->backend()}, {"renderer", device_->renderer()},
                         {"update", args_.update ? "true" : "false"}};
    if (!args_.junit.empty()) {
      const std::string xml = junit_xml(suite_);
      write_file_atomic(args_.junit, std::vector<unsigned char>(xml.begin(), xml.end()));
    }
    const std::string failed_text = std::to_string(failed) + " failed";
    std::cout << "golden: " << passed << (args_.update ? " updated, " : " passed, ")
              << (failed ? paint(failed_text, Colour::Red, colour_) : failed_text) << " (" << device_->backend()
              << ", " << device_->renderer() << ")\n";
    return failed ? kExitCheckFailed : kExitOk;
  }

 private:
  // "[2/5] golden: NAME" on stderr, redrawn in place, on a terminal only.
  void show_progress(std::size_t i, std::size_t n, const std::string& name) {
    if (!progress_) return;
    std::cerr << "\r\033[K[" << i + 1 << "/" << n << "] golden: " << name << std::flush;
  }
  void clear_progress() {
    if (progress_) std::cerr << "\r\033[K" << std::flush;
  }

  // Prints the case's result line and records it for the JUnit report.
  bool record(const std::string& name, const fs::path& scene, Clock::time_point start, JUnitCase::Outcome outcome,
              const std::string& word, const std::string& type, const std::string& message,
              const std::string& detail) {
    clear_progress();
    const Colour colour = word == "PASS" ? Colour::Green : word == "UPDATED" ? Colour::Yellow : Colour::Red;
    std::cout << paint(word, colour, colour_) << " " << name << ": " << message << detail << std::endl;
    JUnitCase c;
    c.name = name;
    c.classname = classname_;
    c.file = scene.string();
    c.time_s = std::chrono::duration<double>(Clock::now() - start).count();
    c.outcome = outcome;
    c.type = type;
    c.message = message;
    c.detail = message + detail;
    suite_.cases.push_back(std::move(c));
    return outcome == JUnitCase::Outcome::Passed;
  }

  // One scene; true when it passed (or was blessed).
  bool run_case(const fs::path& scene_path) {
    const std::string name = scene_path.stem().string();
    const auto start = Clock::now();
    using O = JUnitCase::Outcome;
    try {
      nlohmann::json request = parse_json_text(read_input(scene_path.string()));
      apply_sets(request, sets_);
      const Thresholds t = take_golden_thresholds(request);
      const Scene scene = parse_scene(request);
      const std::string ext = scene.image.format == ImageFormat::Exr ? ".exr" : ".png";
      const fs::path reference = scene_path.parent_path() / (name + ext);
      const fs::path actual = out_dir_ / (name + ".actual" + ext), diff = out_dir_ / (name + ".diff.png");
      const RenderOutput out = render_scene(*device_, scene);
      if (args_.update || !fs::exists(reference)) {
        write_file_atomic(reference.string(), out.bytes);
        remove_quietly(actual);
        remove_quietly(diff);
        if (args_.update)
          return record(name, scene_path, start, O::Passed, "UPDATED", "", "wrote " + reference.string(), "");
        return record(name, scene_path, start, O::Failure, "FAIL", "missing_reference",
                      "no reference; wrote " + reference.string(), " (check it, then commit it)");
      }
      const Image expected = read_image(reference.string());
      const Image got = decode_image(out.bytes, name + ext);
      CompareResult r;
      try {
        r = compare_images(expected, got, t);
      } catch (const UserError& e) {
        write_file_atomic(actual.string(), out.bytes);
        return record(name, scene_path, start, O::Failure, "FAIL", "incomparable", e.message(),
                      "; wrote " + actual.string());
      }
      char stats[200];
      std::snprintf(stats, sizeof stats, "max error %.4g, %zu failing pixels (%.3g%%, limit %.3g%% over %.4g)",
                    r.max_error, r.failing_pixels, r.failing_percent, t.failpercent, t.fail);
      if (r.pass) {
        remove_quietly(actual);
        remove_quietly(diff);
        return record(name, scene_path, start, O::Passed, "PASS", "", stats, "");
      }
      write_file_atomic(actual.string(), out.bytes);
      write_diff_image(r, t, diff.string());
      return record(name, scene_path, start, O::Failure, "FAIL", "mismatch",
                    std::string(stats) + (r.hardfail ? " (hardfail)" : ""),
                    "; wrote " + actual.string() + ", " + diff.string());
    } catch (const UserError& e) {
      return record(name, scene_path, start, O::Error, "FAIL", e.kind(), e.what(), "");
    }
  }

  GoldenArgs args_;
  std::vector<SceneSet> sets_;
  bool colour_, progress_;
  fs::path out_dir_;
  std::string classname_;
  JUnitSuite suite_;
  std::unique_ptr<RenderDevice> device_;
};
}  // namespace

static void register_golden(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<GoldenArgs>();
  CLI::App* cmd = app.add_subcommand(
      "golden",
      "Golden-image tests: render every NAME.json in DIR and compare it with the NAME.png (or\n"
      "NAME.exr) beside it. Thresholds: the scene's optional \"golden\": {\"fail\": 0.02,\n"
      "\"failpercent\": 0.5, \"hardfail\": ...} (those are the defaults; see tpps compare).\n"
      "On failure writes NAME.actual.png and NAME.diff.png (beside the scene, or in\n"
      "--output-dir); a missing reference is written and counts as a failure.\n"
      "PASS/FAIL lines on stdout (coloured on a terminal unless NO_COLOR is set); progress on\n"
      "stderr when it is a terminal. Exit 0 all passed, 3 any failed, 2 bad input, 1 I/O error.\n"
      "  tpps golden tests/golden --output-dir build/golden-out --junit build/golden.xml\n"
      "  tpps golden tests/golden --update        # bless the current renders");
  cmd->add_option("dir", args->dir, "directory of NAME.json scenes and their references")->required();
  cmd->add_flag("--update", args->update, "re-render every scene and overwrite its reference");
  cmd->add_option("--output-dir", args->output_dir, "where NAME.actual.* and NAME.diff.png go on failure");
  cmd->add_option("--junit", args->junit,
                  "write a JUnit XML report here (one testcase per scene; failures carry the diff numbers)");
  add_set_option(*cmd, args->sets);
  add_backend_option(*cmd, args->backend);
  cmd->callback([args, &exit_code] { exit_code = guarded("golden", [&] { return GoldenRun(*args).run(); }); });
}

TPPS_REGISTER_COMMAND(61, register_golden);

}  // namespace tpps::cli
