#pragma once
// FramePool: the buffers of frames already encoded, kept for the next read-back. A fresh
// 1080p EXR frame is 91 MB of new memory; its first touch (page faults, the zero fill of
// std::vector) cost about twice what glReadPixels itself does. Thread-safe: the render
// thread takes, the threads that encode give back.
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include "renderer/image/frame.h"

namespace tpps {

class FramePool {
 public:
  /// Retained bytes at most: about three 1080p frames with the 13 EXR channels (what `tpps
  /// batch` has in flight on two cores); a buffer that would pass it is freed instead.
  static constexpr std::size_t kMaxBytes = std::size_t{288} << 20;

  /// Sizes `v` to `n` elements, reusing a kept buffer of its type with room for `n` (the
  /// smallest such; its contents are left as they are: the caller overwrites all `n`), else
  /// fresh memory (resize_large: huge pages, value-initialized).
  void take(std::vector<unsigned char>& v, std::size_t n) { take_from(bytes_, v, n); }
  void take(std::vector<std::uint16_t>& v, std::size_t n) { take_from(halves_, v, n); }
  void take(std::vector<float>& v, std::size_t n) { take_from(floats_, v, n); }

  /// Keeps every non-empty buffer of `frame` (up to kMaxBytes) and leaves `frame` empty.
  void give(Frame&& frame);

  std::size_t kept_bytes() const;  // retained now
  long reuses() const;             // takes served from a kept buffer, since start or clear()
  void clear();                    // frees everything kept (tests)

 private:
  template <class T>
  void take_from(std::vector<std::vector<T>>& kept, std::vector<T>& v, std::size_t n);
  template <class T>
  void keep(std::vector<std::vector<T>>& kept, std::vector<T>&& v);

  mutable std::mutex mutex_;
  std::vector<std::vector<unsigned char>> bytes_;
  std::vector<std::vector<std::uint16_t>> halves_;
  std::vector<std::vector<float>> floats_;
  std::size_t kept_bytes_ = 0;
  long reuses_ = 0;
};

/// The process's pool: Driver::read_back takes from it, encode_rendered gives back.
FramePool& frame_pool();

}  // namespace tpps
