#pragma once
// A small, thread-safe memo of per-solid sampling results (sampled_bounds, analyze_faces),
// keyed by the solid's content: one request asks for them several times (auto's method
// choice, the camera, the plan), and a re-render with another camera asks again. Until a
// resolve step computes them once per scene, this keeps the sampling to once per solid.
#include <list>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "renderer/scene.h"

namespace tpps::detail {

/// The solid's exact content: point coordinates (bits) and weights (expr::to_string, which
/// round-trips every number). Equal keys give equal samples.
std::string solid_key(const Solid& solid);

/// The last kEntries results by key, least recently used dropped first.
template <class T>
class SolidMemo {
 public:
  static constexpr std::size_t kEntries = 16;

  std::optional<T> find(const std::string& key) {
    std::lock_guard lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if (it->first == key) {
        entries_.splice(entries_.begin(), entries_, it);
        return it->second;
      }
    return std::nullopt;
  }

  void put(std::string key, T value) {
    std::lock_guard lock(mutex_);
    entries_.emplace_front(std::move(key), std::move(value));
    if (entries_.size() > kEntries) entries_.pop_back();
  }

 private:
  std::mutex mutex_;
  std::list<std::pair<std::string, T>> entries_;
};

}  // namespace tpps::detail
