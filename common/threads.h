// Worker threads that fail to start without std::terminate.
//
// A std::vector<std::thread> that unwinds while it holds joinable threads
// calls std::terminate; std::thread's constructor throws std::system_error
// when the system runs out of threads (or memory for their stacks). The pools
// start their workers with StartThreads, which stops, joins and rethrows.
#pragma once

#include <algorithm>
#include <cstddef>
#include <functional>
#include <thread>
#include <vector>

namespace beamguide {

// The most worker threads a command starts: 4 per core, at most 256 (beyond
// that no pool here runs faster, and each thread costs a stack).
inline int MaxWorkerThreads() {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  return static_cast<int>(std::min(256u, 4u * cores));
}

// Appends `count` threads running `work` to `pool`. If one cannot start,
// calls `stop` (which must make the started workers return soon), joins every
// thread of `pool` and rethrows the error.
inline void StartThreads(std::vector<std::thread>& pool, std::size_t count, const std::function<void()>& work,
                         const std::function<void()>& stop) {
  try {
    pool.reserve(pool.size() + count);
    for (std::size_t t = 0; t < count; ++t) pool.emplace_back(work);
  } catch (...) {
    stop();
    for (auto& t : pool) t.join();
    pool.clear();
    throw;
  }
}

}  // namespace beamguide
