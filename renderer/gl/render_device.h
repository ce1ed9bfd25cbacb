#pragma once
// RenderDevice: one thread that owns one GL context; callers hand it plans and get frames.
// The CLI, the HTTP service and the tests all render through this. When a draw fails in
// the GL layer the thread rebuilds its context (new platform + driver) before the next
// draw, and reports itself unhealthy meanwhile.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "renderer/core/error.h"
#include "renderer/image/frame.h"
#include "renderer/gl/driver.h"
#include "renderer/gl/platform.h"
#include "renderer/plan/render_plan.h"

namespace tpps {

/// A draw failed because the GL context is (or was made) unusable; the device rebuilds it.
/// Retrying later is expected to work (the HTTP service answers 503 gpu_context_lost).
class ContextLost : public InternalError {
 public:
  using InternalError::InternalError;
};

/// Test switch: the next `draws` draws of any RenderDevice in this process fail with
/// ContextLost before touching GL, and each rebuild that follows waits `rebuild_delay`
/// first (so a test can observe the unhealthy window). Also set once from the
/// environment: TPPS_FAULT_INJECT=next-draw | N [,rebuild-delay-ms=MS].
void inject_draw_failures(int draws, std::chrono::milliseconds rebuild_delay = {});

/// A finished draw.
struct DrawResult {
  Frame frame;
  DrawStats stats;
};

class RenderDevice {
 public:
  /// Starts the render thread and creates the context on it; throws tpps::InternalError
  /// (with what was tried) when no backend works.
  /// `compiles_per_context`: program compiles before a planned renewal (see renewals()).
  explicit RenderDevice(const gl::PlatformOptions& options, int compiles_per_context = kCompilesPerContext);
  ~RenderDevice();
  RenderDevice(const RenderDevice&) = delete;
  RenderDevice& operator=(const RenderDevice&) = delete;

  /// Queues a draw; the future carries the frame or the exception (DrawCancelled,
  /// ContextLost, InternalError, ...).
  std::future<DrawResult> submit(RenderPlan plan, gl::StopToken stop = {});
  /// submit() and wait.
  DrawResult draw(RenderPlan plan, gl::StopToken stop = {}) { return submit(std::move(plan), stop).get(); }

  /// False from a GL failure until the context has been rebuilt (or while a rebuild keeps
  /// failing: each later draw retries it and fails with ContextLost if it cannot).
  bool healthy() const { return healthy_.load(); }
  /// Why the device last became unhealthy (empty when it never did).
  std::string last_failure() const;
  /// Completed context rebuilds since construction (after failures).
  long rebuilds() const { return rebuilds_.load(); }
  /// Planned context renewals: every `compiles_per_context` program compiles the render thread
  /// replaces its context between jobs, because llvmpipe keeps ~20 KiB per compiled program
  /// in the context until the context goes (bench/results/soak.md).
  long renewals() const { return renewals_.load(); }
  static constexpr int kCompilesPerContext = 256;

  /// Facts about the context, fixed after construction (a rebuild uses the same options).
  const std::string& renderer() const { return renderer_; }
  const std::string& gl_version() const { return version_; }
  const std::string& backend() const { return backend_; }
  const std::string& backend_description() const { return description_; }

 private:
  void run(gl::PlatformOptions options, std::promise<void> ready);
  // On the render thread: marks the device unhealthy and schedules a rebuild.
  void fail(const std::string& why);
  // On the render thread: replaces the driver; true when the new one is up. `planned`:
  // a renewal (counted in renewals()), not recovery from a failure.
  bool rebuild(const gl::PlatformOptions& options, bool planned = false);

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::string renderer_, version_, backend_, description_;
  std::unique_ptr<gl::Driver> driver_;  // render thread only; null while a rebuild fails
  bool needs_rebuild_ = false;          // render thread only
  int compiles_in_context_ = 0;         // render thread only
  const int compiles_per_context_;
  std::atomic<bool> healthy_{true};
  std::atomic<long> rebuilds_{0}, renewals_{0};
  mutable std::mutex failure_mutex_;
  std::string last_failure_;
  std::thread thread_;
};

}  // namespace tpps
