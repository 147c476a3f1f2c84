// One Python interpreter that draws every figure of a command (scripts/plot_jobs.py):
// Python and matplotlib start once (about a second each time on this class of
// machine) instead of once per folder, and the figures are drawn while the
// command is still simulating. Jobs are plot scripts run on a folder.
#pragma once

#include <cstdio>
#include <mutex>
#include <string>

namespace beamguide::apps {

class PlotQueue {
 public:
  PlotQueue() = default;
  ~PlotQueue();
  PlotQueue(const PlotQueue&) = delete;
  PlotQueue& operator=(const PlotQueue&) = delete;

  // Queues `script` (plot_run.py, plot_paper.py, ...) on `folder`; starts the
  // interpreter at the first job; returns at once. Thread-safe.
  void Add(const std::string& script, const std::string& folder);
  // Waits until every queued figure is drawn. False, with a warning on
  // stderr, when the interpreter could not start or a job failed.
  bool Finish();

 private:
  bool Start();  // with mutex_ held

  std::mutex mutex_;
  std::FILE* pipe_ = nullptr;
  bool started_ = false;
  bool ok_ = true;
};

}  // namespace beamguide::apps
