#pragma once
// RenderQueue: the bounded FIFO in front of the render thread. HTTP threads parse, validate
// and plan, then enqueue a job that only draws and reads back (they encode its frame once it
// is done); one worker thread runs jobs in order on the RenderDevice
// (which owns the GL context). A full queue refuses at once (the caller answers 503), so
// memory and latency stay bounded under load. Each job carries a cancel flag (client gone)
// and a deadline; a job whose deadline passes while waiting is dropped without touching GL.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "renderer/gl/driver.h"
#include "renderer/gl/render_device.h"
#include "server/metrics.h"

namespace tpps::server {

using Clock = std::chrono::steady_clock;

/// One queued unit of work and its outcome; shared by the HTTP thread and the worker.
struct Job {
  std::function<void(RenderDevice&, const gl::StopToken&)> work;
  std::atomic<bool> cancel{false};
  Clock::time_point deadline;
  Clock::time_point enqueued, started;
  std::exception_ptr error;  // DrawCancelled, UserError, ... thrown by work

  /// Waits until the job finished (or was dropped), at most `timeout`; true when done.
  bool wait_for(std::chrono::milliseconds timeout);
  bool done() const;
  double queue_wait_ms() const;

 private:
  friend class RenderQueue;
  void finish(std::exception_ptr e);
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
};

class RenderQueue {
 public:
  /// `capacity`: jobs that may wait (the running one not counted).
  RenderQueue(std::size_t capacity, Metrics& metrics);
  ~RenderQueue();
  RenderQueue(const RenderQueue&) = delete;
  RenderQueue& operator=(const RenderQueue&) = delete;

  /// Starts the worker on `device` (which must outlive stop()).
  void start(RenderDevice& device);
  /// Enqueues `job`; false when the queue is full or stopping (nothing was queued).
  bool try_submit(const std::shared_ptr<Job>& job);
  /// Finishes every queued job, then stops the worker. Idempotent.
  void stop();

  std::size_t capacity() const { return capacity_; }

 private:
  void run(RenderDevice& device);

  const std::size_t capacity_;
  Metrics& metrics_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::shared_ptr<Job>> jobs_;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace tpps::server
