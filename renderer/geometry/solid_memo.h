#pragma once
// A small, thread-safe memo of per-solid facts (solid_facts.h), keyed by the solid's
// content: a re-render of the same solid with another camera or method samples nothing.
#include <list>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "renderer/scene/scene.h"

namespace tpps::detail {

/// The solid's exact content: point coordinates (bits) and weights (expr::to_string, which
/// round-trips every number). Equal keys give equal samples.
std::string solid_key(const Solid& solid);

/// The last kEntries results by key (at most kKeyBytes of keys), least recently used dropped
/// first.
template <class T>
class SolidMemo {
 public:
  static constexpr std::size_t kEntries = 2 * 64;      // two requests of kMaxSolids solids
  static constexpr std::size_t kKeyBytes = 1u << 20;  // a request's keys take at most ~40 KB

  std::optional<T> find(const std::string& key) {
    std::lock_guard lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if (it->first == key) {
        entries_.splice(entries_.begin(), entries_, it);
        return it->second;
      }
    return std::nullopt;
  }

  /// Stores `value` under `key`, replacing what the key held.
  void put(std::string key, T value) {
    std::lock_guard lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if (it->first == key) {
        key_bytes_ -= it->first.size();
        entries_.erase(it);
        break;
      }
    key_bytes_ += key.size();
    entries_.emplace_front(std::move(key), std::move(value));
    while (entries_.size() > kEntries || (key_bytes_ > kKeyBytes && entries_.size() > 1)) {
      key_bytes_ -= entries_.back().first.size();
      entries_.pop_back();
    }
  }

 private:
  std::mutex mutex_;
  std::list<std::pair<std::string, T>> entries_;
  std::size_t key_bytes_ = 0;
};

}  // namespace tpps::detail
