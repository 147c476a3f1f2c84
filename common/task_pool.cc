#include "beamguide/common/task_pool.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "beamguide/common/threads.h"

namespace beamguide {

void RunTasks(std::size_t count, int threads, const std::function<void(std::size_t)>& task) {
  if (count == 0) return;
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::exception_ptr first_error;
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < count;) {
      try {
        task(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!first_error) first_error = std::current_exception();
        next = count;  // hand out no further task
      }
    }
  };
  // at most one thread per task, and no more than the system sensibly runs
  const std::size_t most = std::min<std::size_t>(count, static_cast<std::size_t>(MaxWorkerThreads()));
  const std::size_t total = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), 1, most);
  std::vector<std::thread> helpers;
  StartThreads(helpers, total - 1, work, [&] { next = count; });
  work();
  for (auto& t : helpers) t.join();
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace beamguide
