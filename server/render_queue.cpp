#include "server/render_queue.h"

namespace tpps::server {

bool Job::wait_for(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return cv_.wait_for(lock, timeout, [&] { return done_; });
}

bool Job::done() const {
  std::lock_guard lock(mutex_);
  return done_;
}

double Job::queue_wait_ms() const {
  return std::chrono::duration<double, std::milli>(started - enqueued).count();
}

void Job::finish(std::exception_ptr e) {
  {
    std::lock_guard lock(mutex_);
    error = std::move(e);
    done_ = true;
  }
  cv_.notify_all();
}

RenderQueue::RenderQueue(std::size_t capacity, Metrics& metrics) : capacity_(capacity), metrics_(metrics) {}

RenderQueue::~RenderQueue() { stop(); }

void RenderQueue::start(RenderDevice& device) {
  std::lock_guard lock(mutex_);
  if (worker_.joinable() || stopping_) return;
  worker_ = std::thread(&RenderQueue::run, this, std::ref(device));
}

bool RenderQueue::try_submit(const std::shared_ptr<Job>& job) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || jobs_.size() >= capacity_) return false;
    job->enqueued = Clock::now();
    jobs_.push_back(job);
    metrics_.queue_depth = static_cast<long>(jobs_.size());
  }
  wake_.notify_one();
  return true;
}

void RenderQueue::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
  // Never started (no device): fail what is left so no caller waits forever.
  std::deque<std::shared_ptr<Job>> left;
  {
    std::lock_guard lock(mutex_);
    left.swap(jobs_);
    metrics_.queue_depth = 0;
  }
  for (auto& job : left) job->finish(std::make_exception_ptr(gl::DrawCancelled(false)));
}

void RenderQueue::run(RenderDevice& device) {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stopping, and everything queued is done
      job = std::move(jobs_.front());
      jobs_.pop_front();
      metrics_.queue_depth = static_cast<long>(jobs_.size());
    }
    job->started = Clock::now();
    // Dropped before any GL work: the client left or the deadline passed while waiting.
    if (job->cancel.load()) {
      job->finish(std::make_exception_ptr(gl::DrawCancelled(false)));
      continue;
    }
    if (job->started > job->deadline) {
      job->finish(std::make_exception_ptr(gl::DrawCancelled(true)));
      continue;
    }
    metrics_.renders_in_flight = 1;
    std::exception_ptr error;
    try {
      gl::StopToken stop{&job->cancel, job->deadline};
      job->work(device, stop);
    } catch (...) {
      error = std::current_exception();
    }
    metrics_.add_render_busy(std::chrono::duration<double>(Clock::now() - job->started).count());
    metrics_.renders_in_flight = 0;
    job->finish(error);
  }
}

}  // namespace tpps::server
