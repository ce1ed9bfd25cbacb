#pragma once
// A small fork-join helper for the CPU oracle: work split into chunks over all cores.
#include <cstddef>
#include <functional>

namespace tpps::oracle {

/// Calls body(begin, end) over [0, n) in chunks of `grain` on up to hardware_concurrency
/// threads. `before_chunk` (optional) runs before each chunk and may throw to stop the work
/// (e.g. cancellation); the first exception from any thread is rethrown after all joined.
void parallel_chunks(std::size_t n, std::size_t grain,
                     const std::function<void(std::size_t, std::size_t)>& body,
                     const std::function<void()>& before_chunk = {});

}  // namespace tpps::oracle
