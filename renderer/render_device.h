#pragma once
// RenderDevice: one thread that owns one GL context; callers hand it plans and get frames.
// The CLI, the HTTP service and the tests all render through this.
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "renderer/frame.h"
#include "renderer/gl/driver.h"
#include "renderer/gl/platform.h"
#include "renderer/render_plan.h"

namespace tpps {

/// A finished draw.
struct DrawResult {
  Frame frame;
  DrawStats stats;
};

class RenderDevice {
 public:
  /// Starts the render thread and creates the context on it; throws tpps::InternalError
  /// (with what was tried) when no backend works.
  explicit RenderDevice(const gl::PlatformOptions& options);
  ~RenderDevice();
  RenderDevice(const RenderDevice&) = delete;
  RenderDevice& operator=(const RenderDevice&) = delete;

  /// Queues a draw; the future carries the frame or the exception (DrawCancelled, ...).
  std::future<DrawResult> submit(RenderPlan plan, gl::StopToken stop = {});
  /// submit() and wait.
  DrawResult draw(RenderPlan plan, gl::StopToken stop = {}) { return submit(std::move(plan), stop).get(); }

  /// Facts about the context, fixed after construction.
  const std::string& renderer() const { return renderer_; }
  const std::string& gl_version() const { return version_; }
  const std::string& backend() const { return backend_; }
  const std::string& backend_description() const { return description_; }

 private:
  void run(gl::PlatformOptions options, std::promise<void> ready);

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void(gl::Driver&)>> tasks_;
  bool stopping_ = false;
  std::string renderer_, version_, backend_, description_;
  std::thread thread_;
};

}  // namespace tpps
