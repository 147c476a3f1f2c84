#include "beamguide/sim/campaign/campaign_runner.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>

#include "beamguide/common/atomic_file.h"
#include "beamguide/common/errors.h"
#include "beamguide/common/task_pool.h"
#include "beamguide/sim/loop/closed_loop.h"
#include "beamguide/sim/loop/run_folder.h"
#include "beamguide/sim/loop/scenario.h"

namespace beamguide::sim::campaign {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// config.yaml as WriteRunFolder writes it
std::string ConfigText(const Scenario& s) {
  YAML::Emitter config;
  config << s.Resolved();
  return std::string(config.c_str()) + "\n";
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

RunRecord Failed(const std::string& id, int exit_status, const std::string& error, double wall_time_s) {
  RunRecord r;
  r.id = id;
  r.status = "failed";
  r.exit_status = exit_status;
  r.error = error;
  r.wall_time_s = wall_time_s;
  r.realtime_factor = std::numeric_limits<double>::quiet_NaN();
  return r;
}

}  // namespace

std::string RunDir(const std::string& out, const RunSpec& run) { return out + "/runs/" + run.id; }

RunRecord RunOne(const RunSpec& run, const std::string& run_dir) {
  const auto t0 = Clock::now();
  RunRecord record;
  try {
    const Scenario scenario = LoadScenario(run.scenario, run.overrides);
    const RunResult result = RunScenario(scenario);
    const RunMetrics metrics = ComputeMetrics(scenario, result);
    WriteRunFolder(run_dir, scenario, result, metrics);
    record = OkRecord(run.id, metrics, Since(t0));
  } catch (const ConfigError& e) {
    record = Failed(run.id, 2, std::string("configuration error: ") + e.what(), Since(t0));
  } catch (const InputError& e) {
    record = Failed(run.id, 3, std::string("input error: ") + e.what(), Since(t0));
  } catch (const std::exception& e) {
    record = Failed(run.id, 1, std::string("internal error: ") + e.what(), Since(t0));
  }
  std::error_code ec;
  fs::create_directories(run_dir, ec);
  WriteFileAtomic(run_dir + "/result.json", RecordJson(record));
  return record;
}

bool IsComplete(const RunSpec& run, const std::string& run_dir) {
  if (ReadRecord(run_dir + "/result.json", run.id).status != "ok") return false;
  try {
    return ReadText(run_dir + "/config.yaml") == ConfigText(LoadScenario(run.scenario, run.overrides));
  } catch (const std::exception&) {
    return false;  // it no longer loads: rerun it and record why
  }
}

std::vector<RunRecord> RunCampaign(const Campaign& campaign, const std::string& out, const RunnerOptions& o) {
  const std::size_t first = std::min(o.first, campaign.runs.size());
  const std::size_t last = std::min(o.last, campaign.runs.size());
  const std::size_t n = last > first ? last - first : 0;
  std::vector<RunRecord> records(n);
  std::vector<std::size_t> todo;
  Progress progress;
  progress.total = n;
  for (std::size_t i = 0; i < n; ++i) {
    const RunSpec& run = campaign.runs[first + i];
    if (o.resume && IsComplete(run, RunDir(out, run))) {
      records[i] = ReadRecord(RunDir(out, run) + "/result.json", run.id);
      ++progress.skipped;
    } else {
      todo.push_back(i);
    }
  }
  progress.done = progress.skipped;
  progress.eta_s = todo.empty() ? 0.0 : std::numeric_limits<double>::quiet_NaN();
  if (o.progress) o.progress(progress);

  const auto t0 = Clock::now();
  std::mutex mutex;
  std::size_t ran = 0;
  RunTasks(todo.size(), o.jobs, [&](std::size_t k) {
    const std::size_t i = todo[k];
    const RunSpec& run = campaign.runs[first + i];
    RunRecord record = RunOne(run, RunDir(out, run));
    std::lock_guard<std::mutex> lock(mutex);
    if (record.status != "ok") ++progress.failed;
    records[i] = std::move(record);
    ++ran;
    ++progress.done;
    progress.elapsed_s = Since(t0);
    progress.eta_s = progress.elapsed_s / static_cast<double>(ran) * static_cast<double>(todo.size() - ran);
    if (o.progress) o.progress(progress);
  });
  return records;
}

std::vector<RunRecord> ReadRecords(const Campaign& campaign, const std::string& out) {
  std::vector<RunRecord> records;
  records.reserve(campaign.runs.size());
  for (const RunSpec& run : campaign.runs) {
    RunRecord r = ReadRecord(RunDir(out, run) + "/result.json", run.id);
    if (r.status == "ok" && !IsComplete(run, RunDir(out, run))) {
      // a result of another campaign file in the same folder is not this run's
      r = RunRecord{};
      r.id = run.id;
      r.error = "runs/" + run.id + "/config.yaml is not this campaign's (rerun with --resume)";
    }
    records.push_back(std::move(r));
  }
  return records;
}

}  // namespace beamguide::sim::campaign
