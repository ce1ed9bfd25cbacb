#include "renderer/gl/render_device.h"

#include <algorithm>

#include <charconv>
#include <cstdlib>
#include <string_view>

namespace tpps {

namespace {

// The fault-injection switch: process-wide, read once from TPPS_FAULT_INJECT.
struct FaultInjection {
  std::atomic<int> failing_draws{0};
  std::atomic<long long> rebuild_delay_ms{0};
  std::string env_error;  // a malformed TPPS_FAULT_INJECT (reported by RenderDevice)

  FaultInjection() {
    const char* env = std::getenv("TPPS_FAULT_INJECT");
    if (!env || !*env) return;
    std::string_view text(env);
    const std::string_view draws = text.substr(0, text.find(','));
    long long n = 0;
    const bool count_ok = draws == "next-draw" ? (n = 1, true) : parse(draws, n);
    bool delay_ok = true;
    long long delay = 0;
    if (draws.size() < text.size()) {
      constexpr std::string_view key = "rebuild-delay-ms=";
      const std::string_view rest = text.substr(draws.size() + 1);
      delay_ok = rest.substr(0, key.size()) == key && parse(rest.substr(key.size()), delay);
    }
    if (!count_ok || !delay_ok || n > 1000000 || delay > 600000) {
      env_error = "TPPS_FAULT_INJECT: expected 'next-draw' or a draw count, optionally followed by "
                  "',rebuild-delay-ms=MS'; got '" + std::string(text) + "'";
      return;
    }
    failing_draws = static_cast<int>(n);
    rebuild_delay_ms = delay;
  }

  static bool parse(std::string_view s, long long& out) {
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && end == s.data() + s.size() && out >= 0;
  }

  // True when this draw is one of the injected failures (consumes it).
  bool take() {
    int n = failing_draws.load();
    while (n > 0 && !failing_draws.compare_exchange_weak(n, n - 1)) {
    }
    return n > 0;
  }
};

FaultInjection& faults() {
  static FaultInjection f;
  return f;
}

}  // namespace

void inject_draw_failures(int draws, std::chrono::milliseconds rebuild_delay) {
  faults().rebuild_delay_ms = rebuild_delay.count();
  faults().failing_draws = draws;
}

RenderDevice::RenderDevice(const gl::PlatformOptions& options, int compiles_per_context)
    : compiles_per_context_(std::max(1, compiles_per_context)) {
  if (!faults().env_error.empty()) throw InternalError(faults().env_error);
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

std::string RenderDevice::last_failure() const {
  std::lock_guard lock(failure_mutex_);
  return last_failure_;
}

void RenderDevice::fail(const std::string& why) {
  {
    std::lock_guard lock(failure_mutex_);
    last_failure_ = why;
  }
  healthy_ = false;
  needs_rebuild_ = true;
}

bool RenderDevice::rebuild(const gl::PlatformOptions& options, bool planned) {
  driver_.reset();  // the old context goes first: one context per thread at a time
  if (long long delay = faults().rebuild_delay_ms.load(); delay > 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(delay));
  try {
    driver_ = std::make_unique<gl::Driver>(gl::create_platform(options), options.program_cache_dir);
  } catch (const std::exception& e) {
    std::lock_guard lock(failure_mutex_);
    last_failure_ = std::string("rebuilding the GL context failed: ") + e.what();
    return false;
  }
  needs_rebuild_ = false;
  compiles_in_context_ = 0;
  ++(planned ? renewals_ : rebuilds_);
  healthy_ = true;
  return true;
}

void RenderDevice::run(gl::PlatformOptions options, std::promise<void> ready) {
  try {
    driver_ = std::make_unique<gl::Driver>(gl::create_platform(options), options.program_cache_dir);
    renderer_ = driver_->renderer();
    version_ = driver_->version();
    backend_ = gl::to_string(driver_->platform().kind());
    description_ = driver_->platform().description();
  } catch (...) {
    ready.set_exception(std::current_exception());
    return;
  }
  ready.set_value();
  bool retry_before_next_task = false;  // a rebuild right after the failure did not work
  for (;;) {
    if (needs_rebuild_ && !retry_before_next_task) retry_before_next_task = !rebuild(options);
    std::function<void()> task;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !tasks_.empty(); });
      if (tasks_.empty()) break;  // stopping, and everything queued is done
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
    if (needs_rebuild_ && retry_before_next_task) retry_before_next_task = !rebuild(options);
    if (!needs_rebuild_ && compiles_in_context_ >= compiles_per_context_) {
      // Planned renewal between jobs; if it fails, the device is unhealthy as after any
      // failed rebuild and the next task retries.
      if (!rebuild(options, /*planned=*/true)) {
        fail(last_failure());
        retry_before_next_task = true;
      }
    }
    task();
  }
  driver_.reset();  // on this thread: the context is current here
}

std::future<DrawResult> RenderDevice::submit(RenderPlan plan, gl::StopToken stop) {
  auto promise = std::make_shared<std::promise<DrawResult>>();
  std::future<DrawResult> result = promise->get_future();
  {
    std::lock_guard lock(mutex_);
    if (stopping_) throw InternalError("render device is shutting down");
    tasks_.push_back([this, promise, plan = std::move(plan), stop] {
      try {
        if (!driver_) throw ContextLost("no GL context: " + last_failure());
        DrawResult r;
        if (faults().take()) throw ContextLost("injected GL failure (TPPS_FAULT_INJECT)");
        r.frame = driver_->draw(plan, stop, r.stats);
        compiles_in_context_ += r.stats.programs_added;  // a rasterized scene may add two
        promise->set_value(std::move(r));
      } catch (const InternalError& e) {
        // A GL-layer failure: the context may be unusable. Unhealthy before the caller
        // hears of it; the thread rebuilds the context before it takes the next task.
        if (driver_) fail(e.what());
        promise->set_exception(std::current_exception());
      } catch (...) {
        promise->set_exception(std::current_exception());
      }
    });
  }
  wake_.notify_one();
  return result;
}

}  // namespace tpps
