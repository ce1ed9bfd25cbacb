#pragma once
// Progress of `tpps batch`: a live bar on a terminal, plain periodic lines otherwise.
#include <chrono>
#include <cstddef>
#include <iosfwd>
#include <string>

namespace tpps::cli {

/// What the progress display knows at one moment.
struct ProgressState {
  std::size_t done = 0, total = 0, failed = 0, skipped = 0;
  std::size_t rendered = 0;  // done - skipped - failed: the frames that set the rate
  double elapsed_s = 0.0;    // since the first render started
};

/// Frames per second over the rendered jobs (0 before the first one).
double frames_per_second(const ProgressState& s);

/// "1:05" style; "?" when unknown.
std::string format_duration(double seconds);

/// One bar line, e.g. "[#######.......]  37/120  31%  24.3 frames/s  ETA 0:03  1 failed",
/// `width` characters of bar.
std::string format_bar(const ProgressState& s, int width = 30);

/// One plain line, e.g. "batch: 37/120 done, 1 failed, 0 skipped, 24.3 frames/s, ETA 0:03".
std::string format_line(const ProgressState& s);

/// Draws the bar (TTY: redrawn at most 10×/s with \r) or prints a line every `interval`
/// (not a TTY); Quiet prints nothing. Messages (job failures) go to `err`, clearing the bar.
class Progress {
 public:
  enum class Mode { Bar, Lines, Quiet };
  Progress(Mode mode, std::ostream& out, std::ostream& err, std::chrono::milliseconds interval);

  void start_rendering();            // the clock starts at the first render
  void update(const ProgressState& s, bool force = false);
  void message(const std::string& line);  // always printed (on `err`)
  void finish(const ProgressState& s);    // final bar/line

 private:
  using Clock = std::chrono::steady_clock;
  Mode mode_;
  std::ostream& out_;
  std::ostream& err_;
  std::chrono::milliseconds interval_;
  Clock::time_point last_draw_{};
  bool bar_visible_ = false;
};

}  // namespace tpps::cli
