// RunTasks: every index runs exactly once whatever the thread count, results
// do not depend on the order tasks finish in, and the first error comes out
// only after every thread has joined.
#include "beamguide/common/task_pool.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <set>
#include <chrono>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace beamguide {
namespace {

// Squares of 0..n-1 computed with staggered task lengths, so tasks finish out
// of order on more than one thread.
std::vector<long> Squares(std::size_t n, int threads) {
  std::vector<long> out(n, -1);
  RunTasks(n, threads, [&](std::size_t i) {
    std::this_thread::sleep_for(std::chrono::microseconds(50 * ((n - i) % 4)));
    out[i] = static_cast<long>(i * i);
  });
  return out;
}

TEST(RunTasks, ResultsDoNotDependOnTheThreadCount) {
  const std::vector<long> one = Squares(40, 1);
  for (long i = 0; i < 40; ++i) ASSERT_EQ(one[static_cast<std::size_t>(i)], i * i);
  for (int threads : {2, 3, 8}) EXPECT_EQ(Squares(40, threads), one) << threads << " threads";
}

TEST(RunTasks, MoreThreadsThanTasksRunsEachTaskOnce) {
  std::vector<std::atomic<int>> runs(3);
  RunTasks(3, 64, [&](std::size_t i) { ++runs[i]; });
  for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
}

TEST(RunTasks, OneThreadRunsInIndexOrderOnTheCallingThread) {
  std::vector<std::size_t> order;
  std::vector<std::thread::id> where;
  RunTasks(5, 1, [&](std::size_t i) {
    order.push_back(i);
    where.push_back(std::this_thread::get_id());
  });
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  for (const auto& id : where) EXPECT_EQ(id, std::this_thread::get_id());
}

TEST(RunTasks, NoTasksAndNonPositiveThreadCounts) {
  int ran = 0;
  RunTasks(0, 4, [&](std::size_t) { ++ran; });
  EXPECT_EQ(ran, 0);
  RunTasks(3, 0, [&](std::size_t) { ++ran; });
  RunTasks(3, -2, [&](std::size_t) { ++ran; });
  EXPECT_EQ(ran, 6);
}

TEST(RunTasks, FirstErrorIsRethrownAndLaterTasksDoNotStart) {
  std::vector<std::size_t> ran;
  try {
    RunTasks(10, 1, [&](std::size_t i) {
      ran.push_back(i);
      if (i == 2 || i == 4) throw std::runtime_error("task " + std::to_string(i));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task 2");
  }
  EXPECT_EQ(ran, (std::vector<std::size_t>{0, 1, 2}));
}

TEST(RunTasks, ErrorComesOutAfterEveryThreadJoined) {
  std::atomic<int> running{0};
  std::atomic<int> finished{0};
  EXPECT_THROW(RunTasks(8, 4,
                        [&](std::size_t i) {
                          ++running;
                          if (i == 0) {
                            --running;
                            throw std::logic_error("first task");
                          }
                          // the others are still busy when the error is caught
                          std::this_thread::sleep_for(std::chrono::milliseconds(20));
                          ++finished;
                          --running;
                        }),
               std::logic_error);
  // nothing runs any more once RunTasks has returned
  EXPECT_EQ(running.load(), 0);
  const int done = finished.load();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(finished.load(), done);
}

// In a child process whose address space has no room for another thread
// stack: exits 0 if every task still ran, all of them on the calling thread.
[[noreturn]] void RunTasksWithoutRoomForThreads() {
  std::size_t pages = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%zu", &pages) != 1) pages = 0;
    std::fclose(f);
  }
  if (pages == 0) std::_Exit(2);
  // what the process maps now plus 1 MiB: less than one 8 MiB thread stack
  const rlim_t bytes = static_cast<rlim_t>(pages) * static_cast<rlim_t>(::sysconf(_SC_PAGESIZE)) + (1u << 20);
  const rlimit limit{bytes, bytes};
  if (::setrlimit(RLIMIT_AS, &limit) != 0) std::_Exit(2);
  std::atomic<int> ran{0};
  std::mutex mutex;
  std::set<std::thread::id> where;
  try {
    RunTasks(16, 8, [&](std::size_t) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      ++ran;
      std::lock_guard<std::mutex> lock(mutex);
      where.insert(std::this_thread::get_id());
    });
  } catch (...) {
    std::_Exit(3);
  }
  if (ran != 16) std::_Exit(4);
  std::_Exit(where.size() == 1 && *where.begin() == std::this_thread::get_id() ? 0 : 5);  // 5: the limit did not bite
}

TEST(RunTasksDeathTest, ThreadsThatCannotStartLeaveTheWorkToTheCallingThread) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "the sanitizers reserve the address space this test limits";
#else
  ::testing::FLAGS_gtest_death_test_style = "threadsafe";
  EXPECT_EXIT(RunTasksWithoutRoomForThreads(), ::testing::ExitedWithCode(0), "");
#endif
}

}  // namespace
}  // namespace beamguide
