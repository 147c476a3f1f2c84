// The Slurm commands the campaign's slurm backend calls (sbatch, squeue,
// sacct): the tool starts processes, the libraries do not.
#pragma once

#include <map>
#include <optional>
#include <string>

namespace beamguide::apps {

// `sbatch --parsable SCRIPT`: the job id (InputError with sbatch's message when it fails).
std::string SubmitBatch(const std::string& script);

// Polls `squeue -j ID -h` every `poll_s` seconds until the job has left the queue.
void WaitForJob(const std::string& job_id, double poll_s);

// Array task id -> Slurm state (COMPLETED, FAILED, TIMEOUT, ...) from `sacct`;
// nothing when sacct cannot answer (a cluster without accounting storage).
std::optional<std::map<int, std::string>> ArrayTaskStates(const std::string& job_id);

}  // namespace beamguide::apps
