// Runs a campaign's runs on worker threads of this process (common/task_pool.h):
// each worker runs one run after another, with no per-run start-up. A run
// that fails is recorded and the others go on.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "beamguide/sim/campaign/run_list.h"
#include "beamguide/sim/campaign/run_record.h"

namespace beamguide::sim::campaign {

struct Progress {
  std::size_t done = 0;     // finished or skipped
  std::size_t total = 0;
  std::size_t failed = 0;
  std::size_t skipped = 0;  // complete from before (resume)
  double elapsed_s = 0.0;
  double eta_s = 0.0;       // NaN before the first run has finished
};

struct RunnerOptions {
  int jobs = 1;
  bool resume = false;     // skip runs complete with the same resolved config
  std::size_t first = 0;   // the runs [first, last) of the campaign
  std::size_t last = static_cast<std::size_t>(-1);
  std::function<void(const Progress&)> progress;  // after each run, from one thread at a time
};

// The run folder of `run` in the campaign folder `out`.
std::string RunDir(const std::string& out, const RunSpec& run);

// Runs one run into `run_dir` (run folder, then result.json). Throws only
// when result.json cannot be written (InputError).
RunRecord RunOne(const RunSpec& run, const std::string& run_dir);

// True when `run_dir` holds a result of status ok whose config.yaml is the
// one `run` resolves to now.
bool IsComplete(const RunSpec& run, const std::string& run_dir);

// Runs the selected runs; the records are in campaign order.
std::vector<RunRecord> RunCampaign(const Campaign& campaign, const std::string& out, const RunnerOptions& options);

// The records of every run as their folders hold them: missing where there
// is none, or where the folder's config.yaml is not the one the run resolves to.
std::vector<RunRecord> ReadRecords(const Campaign& campaign, const std::string& out);

}  // namespace beamguide::sim::campaign
