// Runs N indexed tasks on up to T threads: the one pool every command and
// campaign shares instead of writing its own.
//
//   std::vector<double> out(n);
//   RunTasks(n, threads, [&](std::size_t i) { out[i] = Work(i); });
//
// Tasks are handed out in index order, each runs exactly once (unless an
// earlier one failed), and each should write only its own slot: the order in
// which they finish is not defined. The calling thread is one of the T.
#pragma once

#include <cstddef>
#include <functional>

namespace beamguide {

// Runs task(i) for every i in [0, count) on min(threads, count,
// MaxWorkerThreads()) threads (threads < 1 counts as 1). After a task throws no
// new task starts; the first exception is rethrown once every thread has
// joined. When a thread cannot start (the system is out of threads or stack
// space), StartThreads stops and joins the started ones and the calling
// thread runs the remaining tasks alone: slower, never std::terminate.
void RunTasks(std::size_t count, int threads, const std::function<void(std::size_t)>& task);

}  // namespace beamguide
