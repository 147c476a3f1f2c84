#include "apps/slurm_jobs.h"

#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <sstream>
#include <thread>

#include "beamguide/common/errors.h"
#include "beamguide/common/shell_quote.h"

namespace beamguide::apps {
namespace {

struct Output {
  int status = -1;
  std::string text;
};

// stdout and stderr of a shell command, and its exit status
Output Capture(const std::string& command) {
  Output o;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) throw InputError("campaign: cannot start '" + command + "'");
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) o.text.append(buf, n);
  const int raw = pclose(p);
  o.status = raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return o;
}

std::string Trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string FirstLine(const std::string& s) { return Trimmed(s.substr(0, s.find('\n'))); }

}  // namespace

std::string SubmitBatch(const std::string& script) {
  const Output o = Capture("sbatch --parsable " + ShellQuote(script));
  if (o.status == 127) throw InputError("campaign: sbatch not found (is this a Slurm login node?)");
  if (o.status != 0) throw InputError("campaign: sbatch failed: " + FirstLine(o.text));
  // --parsable prints "ID" or "ID;CLUSTER"
  const std::string id = FirstLine(o.text).substr(0, FirstLine(o.text).find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw InputError("campaign: sbatch printed no job id: " + FirstLine(o.text));
  }
  return id;
}

void WaitForJob(const std::string& job_id, double poll_s) {
  int errors = 0;
  for (;;) {
    const Output o = Capture("squeue -h -j " + job_id);
    // a finished job can make squeue answer "Invalid job id": it has left the queue
    if (o.status == 0 && Trimmed(o.text).empty()) return;
    if (o.status != 0) {
      if (o.text.find("Invalid job id") != std::string::npos) return;
      if (++errors >= 10) throw InputError("campaign: squeue failed 10 times: " + FirstLine(o.text));
    } else {
      errors = 0;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
  }
}

std::optional<std::map<int, std::string>> ArrayTaskStates(const std::string& job_id) {
  const Output o = Capture("sacct -j " + job_id + " --format=JobID,State,ExitCode -n -P");
  if (o.status != 0) return std::nullopt;
  std::map<int, std::string> states;
  std::istringstream lines(o.text);
  for (std::string line; std::getline(lines, line);) {
    // "ID_K|STATE|CODE"; the steps ("ID_K.batch") repeat the task
    const std::size_t bar = line.find('|');
    const std::size_t under = line.find('_');
    if (bar == std::string::npos || under == std::string::npos || under > bar) continue;
    const std::string task = line.substr(under + 1, bar - under - 1);
    if (task.empty() || task.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::size_t bar2 = line.find('|', bar + 1);
    states[std::stoi(task)] = line.substr(bar + 1, bar2 == std::string::npos ? std::string::npos : bar2 - bar - 1);
  }
  if (states.empty()) return std::nullopt;
  return states;
}

}  // namespace beamguide::apps
