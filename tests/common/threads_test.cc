// StartThreads: a thread that cannot start is an exception after the started
// ones were stopped and joined, never std::terminate.
#include "beamguide/common/threads.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <system_error>

namespace beamguide {
namespace {

TEST(StartThreads, StartsAndCapsWorkers) {
  EXPECT_GE(MaxWorkerThreads(), 4);
  EXPECT_LE(MaxWorkerThreads(), 256);
  std::atomic<int> ran{0};
  std::vector<std::thread> pool;
  StartThreads(pool, 3, [&] { ++ran; }, [] {});
  for (auto& t : pool) t.join();
  EXPECT_EQ(ran, 3);
}

// In a child process whose address space cannot hold many more thread stacks,
// starts far too many workers that wait for `stop`: exits 0 if the error came
// back as std::system_error with every started worker joined.
[[noreturn]] void StartTooManyThreads() {
  // what the process maps now, plus 256 MiB: room for a few dozen 8 MiB stacks
  std::size_t pages = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%zu", &pages) != 1) pages = 0;
    std::fclose(f);
  }
  if (pages == 0) std::_Exit(2);
  const rlim_t bytes = static_cast<rlim_t>(pages) * static_cast<rlim_t>(::sysconf(_SC_PAGESIZE)) + (256u << 20);
  const rlimit limit{bytes, bytes};
  if (::setrlimit(RLIMIT_AS, &limit) != 0) std::_Exit(2);
  std::atomic<bool> stopping{false};
  std::atomic<int> left{0};
  std::vector<std::thread> pool;
  auto wait_for_stop = [&] {
    while (!stopping) std::this_thread::yield();
    ++left;
  };
  try {
    StartThreads(pool, 100000, wait_for_stop, [&] { stopping = true; });
  } catch (const std::system_error&) {
    std::_Exit(pool.empty() && left > 0 ? 0 : 3);
  }
  std::_Exit(4);  // 100000 threads started: the limit did not bite
}

// std::terminate (abort) would be a vector of joinable threads unwinding
TEST(StartThreadsDeathTest, ThreadThatCannotStartStopsAndJoinsTheOthers) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "the sanitizers reserve the address space this test limits";
#else
  ::testing::FLAGS_gtest_death_test_style = "threadsafe";
  EXPECT_EXIT(StartTooManyThreads(), ::testing::ExitedWithCode(0), "");
#endif
}

}  // namespace
}  // namespace beamguide
