#include "beamguide/common/task_pool.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include "beamguide/common/threads.h"

namespace beamguide {

void RunTasks(std::size_t count, int threads, const std::function<void(std::size_t)>& task) {
  if (count == 0) return;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stopping{false};
  std::mutex mutex;
  std::exception_ptr first_error;
  // every index handed out runs to its end, so none is lost when a worker stops
  auto work = [&] {
    while (!stopping) {
      const std::size_t i = next.fetch_add(1);
      if (i >= count) return;
      try {
        task(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!first_error) first_error = std::current_exception();
        stopping = true;  // hand out no further task
      }
    }
  };
  // at most one thread per task, and no more than the system sensibly runs
  const std::size_t most = std::min<std::size_t>(count, static_cast<std::size_t>(MaxWorkerThreads()));
  const std::size_t total = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), 1, most);
  std::vector<std::thread> helpers;
  try {
    StartThreads(helpers, total - 1, work, [&] { stopping = true; });
  } catch (const std::system_error&) {
    // a helper that cannot start means fewer threads, not a failure: the
    // started ones were stopped and joined, and this thread does the rest
    if (!first_error) stopping = false;
  }
  work();
  for (auto& t : helpers) t.join();
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace beamguide
