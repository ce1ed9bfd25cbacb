#include "server/service.h"

namespace tpps::server {

Service::Service(ServerOptions opts) : options(std::move(opts)), queue(options.queue, metrics) {}

Service::~Service() { stop_device(); }

void Service::start_device() {
  try {
    auto device = std::make_unique<RenderDevice>(options.platform);
    device_ = std::move(device);
    queue.start(*device_);
    state_ = DeviceState::Ready;
    metrics.ready = 1;
  } catch (const std::exception& e) {
    std::lock_guard lock(mutex_);
    error_ = e.what();
    state_ = DeviceState::Broken;
  }
}

void Service::stop_device() {
  queue.stop();
  if (state_ == DeviceState::Ready) {
    std::lock_guard lock(mutex_);
    error_ = "shutting down";
    state_ = DeviceState::Broken;
  }
  metrics.ready = 0;
  device_.reset();
}

DeviceState Service::state() const {
  const DeviceState s = state_.load();
  if (s == DeviceState::Ready && !device_->healthy()) return DeviceState::Recovering;
  return s;
}

std::string Service::device_error() const {
  if (state() == DeviceState::Recovering) return device_->last_failure();
  std::lock_guard lock(mutex_);
  return error_;
}

}  // namespace tpps::server
