#pragma once
// Why long work may stop early — a flag someone else sets, a deadline — and the exception it
// stops with. Shared by the GL driver (between tiles), the CPU oracle and planning (expression
// evaluation on sample grids, code generation), so one catch maps every stop to 499 / 504.
#include <atomic>
#include <chrono>
#include <optional>
#include <stdexcept>

namespace tpps::gl {

/// Thrown when work stops early because it was cancelled or ran past its deadline.
class DrawCancelled : public std::runtime_error {
 public:
  explicit DrawCancelled(bool deadline)
      : std::runtime_error(deadline ? "render passed its deadline" : "render cancelled"),
        deadline_(deadline) {}
  bool deadline() const { return deadline_; }

 private:
  bool deadline_;
};

/// Why work may stop early: a flag someone else sets, and/or a deadline. Empty: never.
struct StopToken {
  const std::atomic<bool>* cancel = nullptr;
  std::optional<std::chrono::steady_clock::time_point> deadline;
};

/// Throws DrawCancelled(false) when `stop` is cancelled, DrawCancelled(true) when its deadline
/// has passed; returns otherwise. Costs one clock read when a deadline is set.
inline void throw_if_stopped(const StopToken& stop) {
  if (stop.cancel && stop.cancel->load(std::memory_order_relaxed)) throw DrawCancelled(false);
  if (stop.deadline && std::chrono::steady_clock::now() > *stop.deadline) throw DrawCancelled(true);
}

}  // namespace tpps::gl
