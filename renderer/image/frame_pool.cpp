#include "renderer/image/frame_pool.h"

#include <utility>

#include "renderer/core/large_buffer.h"

namespace tpps {

template <class T>
void FramePool::take_from(std::vector<std::vector<T>>& kept, std::vector<T>& v, std::size_t n) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t best = kept.size();
    for (std::size_t i = 0; i < kept.size(); ++i)
      if (kept[i].capacity() >= n && (best == kept.size() || kept[i].capacity() < kept[best].capacity())) best = i;
    if (best < kept.size()) {
      kept_bytes_ -= kept[best].capacity() * sizeof(T);
      ++reuses_;
      v = std::move(kept[best]);
      kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(best));
    }
  }
  resize_large(v, n);  // a kept buffer of n elements or more: no allocation, no fill
}

template <class T>
void FramePool::keep(std::vector<std::vector<T>>& kept, std::vector<T>&& v) {
  const std::size_t size = v.capacity() * sizeof(T);
  if (size == 0 || kept_bytes_ + size > kMaxBytes) return;  // `v` is freed by the caller's frame
  kept_bytes_ += size;
  kept.push_back(std::move(v));
}

template void FramePool::take_from(std::vector<std::vector<unsigned char>>&, std::vector<unsigned char>&, std::size_t);
template void FramePool::take_from(std::vector<std::vector<std::uint16_t>>&, std::vector<std::uint16_t>&, std::size_t);
template void FramePool::take_from(std::vector<std::vector<float>>&, std::vector<float>&, std::size_t);

void FramePool::give(Frame&& frame) {
  Frame f = std::move(frame);
  frame = Frame{};
  std::lock_guard<std::mutex> lock(mutex_);
  keep(bytes_, std::move(f.color8));
  keep(halves_, std::move(f.color16));
  for (std::vector<float>* v : {&f.color, &f.z, &f.depth, &f.normal, &f.entry, &f.exit, &f.more})
    keep(floats_, std::move(*v));
}

std::size_t FramePool::kept_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return kept_bytes_;
}

long FramePool::reuses() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reuses_;
}

void FramePool::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  bytes_.clear();
  halves_.clear();
  floats_.clear();
  kept_bytes_ = 0;
  reuses_ = 0;
}

FramePool& frame_pool() {
  static FramePool* pool = new FramePool;  // never destroyed: frames may be given back during exit
  return *pool;
}

}  // namespace tpps
