#pragma once
// ElasticPool: cpp-httplib's task queue (one task = one connection) with threads started on
// demand up to a maximum and stopped again after a quiet minute. httplib's fixed pool lets a
// few dozen slow clients take every thread, and then /healthz waits behind them; here every
// connection gets a thread at once while fewer than `max_threads` are open, and a connection
// that stalls is ended by its own deadlines (GuardedStream), not by waiting for a free thread.
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <list>
#include <mutex>
#include <thread>

#include <httplib.h>

namespace tpps::server {

class ElasticPool final : public httplib::TaskQueue {
 public:
  /// `max_threads` connections are served at once; more wait in order.
  explicit ElasticPool(std::size_t max_threads, std::chrono::seconds idle_exit = std::chrono::seconds(60));
  ~ElasticPool() override;

  void enqueue(std::function<void()> fn) override;
  /// Runs what is queued, then joins every thread.
  void shutdown() override;

  /// Threads alive now (for /metrics and tests).
  std::size_t threads() const;

 private:
  void work(std::list<std::thread>::iterator self);
  void join_finished();

  const std::size_t max_threads_;
  const std::chrono::seconds idle_exit_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> tasks_;
  std::list<std::thread> threads_;
  std::list<std::thread> finished_;  // exited after idling, to be joined
  std::size_t idle_ = 0;
  bool stopping_ = false;
};

}  // namespace tpps::server
