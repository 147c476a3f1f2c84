// The --threads option of bench, paper and record.
#pragma once

#include <iostream>
#include <string>

#include "beamguide/common/errors.h"
#include "beamguide/common/threads.h"

namespace beamguide::apps {

// The worker count for `--threads requested` of `command`: 0 (the default)
// is one per core; more than MaxWorkerThreads() is capped with a one-line
// note on stderr; a negative count is a ConfigError naming the option.
inline int ThreadsOption(int requested, const std::string& command) {
  if (requested < 0) throw ConfigError(command + ": --threads must be >= 0 (0: one per core), got " + std::to_string(requested));
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (requested == 0) return std::min(cores, MaxWorkerThreads());
  if (requested > MaxWorkerThreads()) {
    std::cerr << "beamguide: " << command << ": --threads " << requested << " capped to " << MaxWorkerThreads()
              << " (4 per core, at most 256)\n";
    return MaxWorkerThreads();
  }
  return requested;
}

}  // namespace beamguide::apps
