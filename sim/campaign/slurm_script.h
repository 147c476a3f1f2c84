// The Slurm backend's job: an sbatch job-array script whose task K runs the
// K-th contiguous chunk of the campaign's runs with `beamguide campaign ...
// --task K --of N`, writing run folders into the campaign folder; a later
// `--collect` merges them. The folder must be on a filesystem every node shares.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "beamguide/sim/campaign/run_list.h"

namespace beamguide::sim::campaign {

struct SlurmParams {
  int tasks = 0;            // array tasks (0: one per runs_per_task runs)
  int runs_per_task = 8;
  int max_parallel = 0;     // at most this many tasks at once (--array=0-N%M; 0: no limit)
  int cpus_per_task = 1;    // worker threads of each task
  std::string partition;    // empty: the cluster's default
  std::string time = "01:00:00";
  std::string mem = "2G";
  std::string job_name = "beamguide-campaign";

  void Validate() const;  // ConfigError naming the option
};

// The number of array tasks for `runs` runs (at least 1, at most `runs`).
int TaskCount(std::size_t runs, const SlurmParams& params);

// The runs [begin, end) of task `k` of `tasks`: contiguous chunks whose sizes differ by at most one.
std::pair<std::size_t, std::size_t> ChunkRange(std::size_t runs, int tasks, int k);

// The script; `tool`, `campaign_file`, `out` and the `detector_plugins` each
// task loads (--detector-plugin) are written as given (pass absolute paths).
std::string SbatchScript(const Campaign& campaign, const SlurmParams& params, const std::string& tool,
                         const std::string& campaign_file, const std::string& out,
                         const std::vector<std::string>& detector_plugins = {});

}  // namespace beamguide::sim::campaign
