#include "server/elastic_pool.h"

namespace tpps::server {

ElasticPool::ElasticPool(std::size_t max_threads, std::chrono::seconds idle_exit)
    : max_threads_(std::max<std::size_t>(1, max_threads)), idle_exit_(idle_exit) {}

ElasticPool::~ElasticPool() { shutdown(); }

std::size_t ElasticPool::threads() const {
  std::lock_guard lock(mutex_);
  return threads_.size();
}

void ElasticPool::join_finished() {
  std::list<std::thread> done;
  {
    std::lock_guard lock(mutex_);
    done.swap(finished_);
  }
  for (std::thread& t : done) t.join();
}

void ElasticPool::enqueue(std::function<void()> fn) {
  join_finished();
  std::lock_guard lock(mutex_);
  if (stopping_) return;  // httplib stops accepting before it shuts the queue down
  tasks_.push_back(std::move(fn));
  if (idle_ >= tasks_.size()) {
    wake_.notify_one();
    return;
  }
  if (threads_.size() < max_threads_) {
    threads_.emplace_back();
    auto self = std::prev(threads_.end());
    *self = std::thread([this, self] { work(self); });
  }
}

void ElasticPool::work(std::list<std::thread>::iterator self) {
  std::unique_lock lock(mutex_);
  for (;;) {
    ++idle_;
    const bool woke = wake_.wait_for(lock, idle_exit_, [this] { return stopping_ || !tasks_.empty(); });
    --idle_;
    if (!tasks_.empty()) {
      auto fn = std::move(tasks_.front());
      tasks_.pop_front();
      lock.unlock();
      fn();
      lock.lock();
      continue;
    }
    if (stopping_) return;
    if (!woke) {  // a quiet minute: leave, and let the next enqueue (or shutdown) join us
      finished_.splice(finished_.end(), threads_, self);
      return;
    }
  }
}

void ElasticPool::shutdown() {
  std::list<std::thread> all;
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && threads_.empty() && finished_.empty()) return;
    stopping_ = true;
    wake_.notify_all();
  }
  // Threads finish the queued tasks first (work() drains before it looks at stopping_).
  for (;;) {
    {
      std::lock_guard lock(mutex_);
      if (threads_.empty()) {
        all.swap(finished_);
        break;
      }
      all.splice(all.end(), threads_);
    }
    for (std::thread& t : all) t.join();
    all.clear();
  }
  for (std::thread& t : all) t.join();
}

}  // namespace tpps::server
