#include "beamguide/sim/campaign/slurm_script.h"

#include <algorithm>
#include <sstream>

#include "beamguide/common/errors.h"
#include "beamguide/common/shell_quote.h"

namespace beamguide::sim::campaign {
namespace {

// an sbatch option value: no spaces or quotes (the #SBATCH line is not a shell line)
void RequireToken(const std::string& value, const std::string& option) {
  if (value.find_first_of(" \t\r\n'\"") != std::string::npos) {
    throw ConfigError(option + " '" + value + "': no spaces or quotes");
  }
}

}  // namespace

void SlurmParams::Validate() const {
  if (tasks < 0) throw ConfigError("--slurm-tasks: must be >= 0 (got " + std::to_string(tasks) + ")");
  if (runs_per_task < 1) throw ConfigError("--slurm-runs-per-task: must be >= 1 (got " + std::to_string(runs_per_task) + ")");
  if (max_parallel < 0) throw ConfigError("--slurm-max-parallel: must be >= 0 (got " + std::to_string(max_parallel) + ")");
  if (cpus_per_task < 1) throw ConfigError("--slurm-cpus-per-task: must be >= 1 (got " + std::to_string(cpus_per_task) + ")");
  RequireToken(partition, "--slurm-partition");
  RequireToken(time, "--slurm-time");
  RequireToken(mem, "--slurm-mem");
  RequireToken(job_name, "--slurm-job-name");
  if (time.empty()) throw ConfigError("--slurm-time: empty");
  if (mem.empty()) throw ConfigError("--slurm-mem: empty");
}

int TaskCount(std::size_t runs, const SlurmParams& p) {
  const std::size_t n = std::max<std::size_t>(runs, 1);
  const std::size_t wanted = p.tasks > 0 ? static_cast<std::size_t>(p.tasks)
                                         : (n + static_cast<std::size_t>(p.runs_per_task) - 1) / static_cast<std::size_t>(p.runs_per_task);
  return static_cast<int>(std::clamp<std::size_t>(wanted, 1, n));
}

std::pair<std::size_t, std::size_t> ChunkRange(std::size_t runs, int tasks, int k) {
  const std::size_t t = static_cast<std::size_t>(std::max(tasks, 1));
  const std::size_t kk = static_cast<std::size_t>(std::clamp(k, 0, static_cast<int>(t)));
  return {runs * kk / t, runs * (kk + 1 > t ? t : kk + 1) / t};
}

std::string SbatchScript(const Campaign& c, const SlurmParams& p, const std::string& tool,
                         const std::string& campaign_file, const std::string& out,
                         const std::vector<std::string>& detector_plugins) {
  const int tasks = TaskCount(c.runs.size(), p);
  std::string plugins;
  for (const std::string& path : detector_plugins) plugins += " --detector-plugin " + ShellQuote(path);
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Campaign " << c.spec.name << ": " << c.runs.size() << " runs in " << tasks
    << " array tasks, written by `beamguide campaign --backend slurm`.\n"
    << "# The campaign folder must be on a filesystem every node shares: each task\n"
    << "# writes its runs' folders there. Submit with `sbatch " << out << "/campaign.sbatch`;\n"
    << "# afterwards `beamguide campaign " << campaign_file << " --out " << out << plugins << " --collect`\n"
    << "# merges the results (and names the runs a failed task left missing).\n"
    << "#SBATCH --job-name=" << p.job_name << "\n"
    << "#SBATCH --array=0-" << tasks - 1;
  if (p.max_parallel > 0) s << "%" << p.max_parallel;
  s << "\n#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << p.cpus_per_task << "\n"
    << "#SBATCH --time=" << p.time << "\n"
    << "#SBATCH --mem=" << p.mem << "\n";
  if (!p.partition.empty()) s << "#SBATCH --partition=" << p.partition << "\n";
  s << "#SBATCH --output=" << out << "/slurm/task-%a.out\n"
    << "set -euo pipefail\n"
    << "exec " << ShellQuote(tool) << " campaign " << ShellQuote(campaign_file) << " --out " << ShellQuote(out)
    << plugins
    << " --task \"$SLURM_ARRAY_TASK_ID\" --of " << tasks << " --jobs " << p.cpus_per_task
    << " --resume --no-plots --quiet\n";
  return s.str();
}

}  // namespace beamguide::sim::campaign
