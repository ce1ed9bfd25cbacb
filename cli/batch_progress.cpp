#include "cli/batch_progress.h"

#include <cmath>
#include <cstdio>
#include <ostream>

namespace tpps::cli {

double frames_per_second(const ProgressState& s) {
  return s.rendered > 0 && s.elapsed_s > 0 ? static_cast<double>(s.rendered) / s.elapsed_s : 0.0;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long long total = static_cast<long long>(std::llround(seconds));
  char buf[32];
  if (total >= 3600)
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", total / 3600, (total / 60) % 60, total % 60);
  else
    std::snprintf(buf, sizeof buf, "%lld:%02lld", total / 60, total % 60);
  return buf;
}

namespace {
std::string eta(const ProgressState& s) {
  const double fps = frames_per_second(s);
  if (s.done >= s.total) return "0:00";
  return fps > 0 ? format_duration(static_cast<double>(s.total - s.done) / fps) : "?";
}
std::string rate(const ProgressState& s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f frames/s", frames_per_second(s));
  return buf;
}
}  // namespace

std::string format_bar(const ProgressState& s, int width) {
  const double frac = s.total ? static_cast<double>(s.done) / static_cast<double>(s.total) : 1.0;
  const int filled = static_cast<int>(std::floor(frac * width));
  std::string bar = "[" + std::string(static_cast<std::size_t>(filled), '#') +
                    std::string(static_cast<std::size_t>(width - filled), '.') + "]";
  char buf[64];
  std::snprintf(buf, sizeof buf, " %zu/%zu %3d%%  ", s.done, s.total, static_cast<int>(std::floor(frac * 100)));
  std::string line = bar + buf + rate(s) + "  ETA " + eta(s);
  if (s.failed) line += "  " + std::to_string(s.failed) + " failed";
  return line;
}

std::string format_line(const ProgressState& s) {
  return "batch: " + std::to_string(s.done) + "/" + std::to_string(s.total) + " done, " + std::to_string(s.failed) +
         " failed, " + std::to_string(s.skipped) + " skipped, " + rate(s) + ", ETA " + eta(s);
}

Progress::Progress(Mode mode, std::ostream& out, std::ostream& err, std::chrono::milliseconds interval)
    : mode_(mode), out_(out), err_(err), interval_(interval) {}

void Progress::start_rendering() { last_draw_ = Clock::now(); }

void Progress::update(const ProgressState& s, bool force) {
  if (mode_ == Mode::Quiet) return;
  const auto now = Clock::now();
  const auto min_gap = mode_ == Mode::Bar ? std::chrono::milliseconds(100) : interval_;
  if (!force && now - last_draw_ < min_gap) return;
  last_draw_ = now;
  if (mode_ == Mode::Bar) {
    out_ << "\r\033[K" << format_bar(s) << std::flush;
    bar_visible_ = true;
  } else {
    out_ << format_line(s) << std::endl;
  }
}

void Progress::message(const std::string& line) {
  if (bar_visible_) {
    out_ << "\r\033[K" << std::flush;
    bar_visible_ = false;
  }
  err_ << line << std::endl;
}

void Progress::finish(const ProgressState& s) {
  if (mode_ == Mode::Quiet) return;
  if (mode_ == Mode::Bar) {
    out_ << "\r\033[K" << format_bar(s) << "\n" << std::flush;
    bar_visible_ = false;
  }
}

}  // namespace tpps::cli
