#include "renderer/render_device.h"

#include "renderer/error.h"

namespace tpps {

RenderDevice::RenderDevice(const gl::PlatformOptions& options) {
  std::promise<void> ready;
  std::future<void> started = ready.get_future();
  thread_ = std::thread(&RenderDevice::run, this, options, std::move(ready));
  try {
    started.get();
  } catch (...) {
    thread_.join();
    throw;
  }
}

RenderDevice::~RenderDevice() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void RenderDevice::run(gl::PlatformOptions options, std::promise<void> ready) {
  std::unique_ptr<gl::Driver> driver;
  try {
    driver = std::make_unique<gl::Driver>(gl::create_platform(options));
    renderer_ = driver->renderer();
    version_ = driver->version();
    backend_ = gl::to_string(driver->platform().kind());
    description_ = driver->platform().description();
  } catch (...) {
    ready.set_exception(std::current_exception());
    return;
  }
  ready.set_value();
  for (;;) {
    std::function<void(gl::Driver&)> task;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !tasks_.empty(); });
      if (tasks_.empty()) return;  // stopping, and everything queued is done
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
    task(*driver);
  }
}

std::future<DrawResult> RenderDevice::submit(RenderPlan plan, gl::StopToken stop) {
  auto promise = std::make_shared<std::promise<DrawResult>>();
  std::future<DrawResult> result = promise->get_future();
  {
    std::lock_guard lock(mutex_);
    if (stopping_) throw InternalError("render device is shutting down");
    tasks_.push_back([promise, plan = std::move(plan), stop](gl::Driver& driver) {
      try {
        DrawResult r;
        r.frame = driver.draw(plan, stop, r.stats);
        promise->set_value(std::move(r));
      } catch (...) {
        promise->set_exception(std::current_exception());
      }
    });
  }
  wake_.notify_one();
  return result;
}

}  // namespace tpps
