// `beamguide campaign CAMPAIGN.yaml --out DIR`: many runs of a scenario over a
// grid, random samples and seeds (sim/campaign), on worker threads of this
// process or as a Slurm job array, and their tables, report and figures.
// `beamguide campaign gather DIR` collects a campaign folder again (after a
// Slurm job submitted with --no-wait, or an interrupted run), finding the
// campaign file through the folder's runs.json.
//
// Exit status: 0 when every run is ok; kRunsFailed when the campaign ran and
// wrote its outputs but some runs failed or left no results (campaign.csv
// says which), so that scripts and Slurm see it; 2-4 as every command.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "apps/command.h"
#include "apps/plots.h"
#include "apps/plugin_option.h"
#include "apps/slurm_jobs.h"
#include "apps/threads_option.h"
#include "beamguide/common/atomic_file.h"
#include "beamguide/common/errors.h"
#include "beamguide/common/shell_quote.h"
#include "beamguide/sim/campaign/campaign_outputs.h"
#include "beamguide/sim/campaign/campaign_runner.h"
#include "beamguide/sim/campaign/run_list.h"
#include "beamguide/sim/campaign/slurm_script.h"

namespace beamguide::apps {
namespace {

namespace fs = std::filesystem;
namespace cg = sim::campaign;

constexpr int kRunsFailed = 5;

struct CampaignOptions {
  std::string campaign;
  std::string out;
  std::string backend = "local";
  int jobs = 0;
  bool resume = false;
  int task = -1;
  int of = 0;
  bool collect = false;
  std::string gather;  // `campaign gather DIR`
  bool no_submit = false;
  bool no_wait = false;
  double poll_s = 5.0;
  bool no_plots = false;
  bool quiet = false;
  cg::SlurmParams slurm;
  std::vector<std::string> detector_plugins;  // absolute once loaded
};

std::string Seconds(double s) {
  if (!std::isfinite(s)) return "?";
  char buf[32];
  if (s < 120) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else std::snprintf(buf, sizeof buf, "%.1f min", s / 60.0);
  return buf;
}

// done/total, failures, ETA: on a terminal one line rewritten; in a log a line every 10 %
std::function<void(const cg::Progress&)> ProgressPrinter(bool quiet) {
  if (quiet) return {};
  const bool tty = isatty(fileno(stderr));
  auto last_decile = std::make_shared<long>(-1);
  return [tty, last_decile](const cg::Progress& p) {
    const long decile = p.total ? static_cast<long>(10 * p.done / p.total) : 10;
    if (!tty && decile == *last_decile && p.done != p.total) return;
    *last_decile = decile;
    std::fprintf(stderr, "%scampaign: %zu/%zu done, %zu failed%s, %s elapsed, ETA %s%s", tty ? "\r" : "", p.done,
                 p.total, p.failed, p.skipped ? (", " + std::to_string(p.skipped) + " complete before").c_str() : "",
                 Seconds(p.elapsed_s).c_str(), Seconds(p.eta_s).c_str(), tty && p.done != p.total ? "   " : "\n");
  };
}

std::string Absolute(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

std::vector<std::string> Figures(const std::string& out) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out, ec)) {
    if (e.path().extension() == ".png") names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// tables, figures, then the report that lists them
int Finish(const cg::Campaign& c, const std::vector<cg::RunRecord>& records, const CampaignOptions& o) {
  cg::WriteCampaignTables(c, records, o.out);
  if (!o.no_plots) PlotFolder("plot_campaign.py", o.out);
  WriteFileAtomic(o.out + "/report.md", cg::ReportMarkdown(c, records, Figures(o.out)));
  const bool html = !o.no_plots && PlotFolder("html_report.py", o.out);  // report.html, the table sortable
  std::size_t ok = 0, failed = 0, missing = 0;
  for (const cg::RunRecord& r : records) {
    ok += r.status == "ok";
    failed += r.status == "failed";
    missing += r.status == "missing";
  }
  std::printf("campaign %s: %zu runs, %zu ok, %zu failed, %zu missing\n", c.spec.name.c_str(), records.size(), ok,
              failed, missing);
  if (missing > 0) std::printf("  missing runs: rerun with --resume (or gather again after the array tasks end)\n");
  std::printf("campaign folder: %s (campaign.csv, summary.json, report.md%s)\n", o.out.c_str(),
              html ? ", report.html" : "");
  return failed + missing > 0 ? kRunsFailed : 0;
}

// the script and the run list; returns the script's path
std::string WriteSlurmJob(const cg::Campaign& c, const CampaignOptions& o) {
  std::error_code ec;
  const std::string tool = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec || tool.empty()) throw InputError("campaign: cannot find the beamguide executable (/proc/self/exe)");
  const std::string out = Absolute(o.out);
  if (out.find_first_of(" \t\n") != std::string::npos) {
    throw ConfigError("campaign: --out '" + out + "': an #SBATCH --output line cannot hold spaces");
  }
  PrepareOutputFolder(out + "/slurm", "Slurm task logs");
  WriteFileAtomic(out + "/runs.json", cg::RunListJson(c).dump(2) + "\n");
  WriteFileAtomic(out + "/campaign.sbatch",
                  cg::SbatchScript(c, o.slurm, tool, Absolute(o.campaign), out, o.detector_plugins));
  std::printf("wrote %s/campaign.sbatch: %zu runs in %d array tasks\n", out.c_str(), c.runs.size(),
              cg::TaskCount(c.runs.size(), o.slurm));
  std::printf("  the folder must be on a filesystem every node shares\n");
  return out + "/campaign.sbatch";
}

// The array tasks that failed: by Slurm's accounting when it has any, else by
// the results files their runs left (a task that died leaves runs missing).
std::vector<std::pair<int, std::string>> FailedTasks(const cg::Campaign& c, const std::vector<cg::RunRecord>& records,
                                     const std::string& job_id, const CampaignOptions& o) {
  const int tasks = cg::TaskCount(c.runs.size(), o.slurm);
  const auto states = ArrayTaskStates(job_id);
  std::vector<std::pair<int, std::string>> failed;
  for (int k = 0; k < tasks; ++k) {
    std::string why;
    if (states) {
      const auto it = states->find(k);
      why = it == states->end() ? "not in sacct" : it->second == "COMPLETED" ? "" : it->second;
    } else {
      const auto [first, last] = cg::ChunkRange(c.runs.size(), tasks, k);
      std::size_t missing = 0, failed_runs = 0;
      for (std::size_t i = first; i < last && i < records.size(); ++i) {
        missing += records[i].status == "missing";
        failed_runs += records[i].status == "failed";
      }
      if (failed_runs) why = std::to_string(failed_runs) + " runs failed";
      if (missing) why += std::string(why.empty() ? "" : ", ") + std::to_string(missing) + " runs left no results";
    }
    if (!why.empty()) failed.emplace_back(k, why);
  }
  return failed;
}

// submit, follow the job until it leaves the queue, then collect
int RunOnSlurm(const cg::Campaign& c, const CampaignOptions& o) {
  const std::string script = WriteSlurmJob(c, o);
  // a campaign of plugin detectors needs them to load its scenarios again
  std::string collect = "beamguide campaign gather " + Absolute(o.out);
  for (const std::string& p : o.detector_plugins) collect += " --detector-plugin " + ShellQuote(p);
  if (o.no_submit) {
    std::printf("  submit:  sbatch %s\n  collect: %s\n", script.c_str(), collect.c_str());
    return 0;
  }
  const std::string job_id = SubmitBatch(script);
  std::printf("submitted job %s\n", job_id.c_str());
  std::fflush(stdout);
  if (o.no_wait) {
    std::printf("  follow:  squeue -j %s\n  collect: %s\n", job_id.c_str(), collect.c_str());
    return 0;
  }
  WaitForJob(job_id, o.poll_s);
  const auto records = cg::ReadRecords(c, o.out);
  const auto failed = FailedTasks(c, records, job_id, o);
  const int status = Finish(c, records, o);
  for (const auto& [k, why] : failed) {
    std::printf("  failed array task %d: %s (log: %s/slurm/task-%d.out)\n", k, why.c_str(), Absolute(o.out).c_str(), k);
  }
  std::printf("job %s: %zu of %d array tasks failed\n", job_id.c_str(), failed.size(),
              cg::TaskCount(c.runs.size(), o.slurm));
  return failed.empty() ? status : kRunsFailed;
}

// The campaign file a campaign folder was made from, and the runs it ran, by its runs.json.
struct GatherSource {
  std::string file;
  nlohmann::json runs;
};
GatherSource CampaignFileOf(const std::string& dir) {
  const std::string list = dir + "/runs.json";
  if (!fs::is_directory(dir)) throw InputError("campaign gather: '" + dir + "' is not a folder");
  if (!fs::exists(list)) {
    throw InputError("campaign gather: " + list + " is missing: '" + dir + "' is not a campaign folder "
                     "(or the campaign stopped before its first run)");
  }
  std::ifstream in(list);
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
  if (!in || j.is_discarded()) throw InputError("campaign gather: " + list + ": cannot be read as JSON");
  if (!j.is_object() || !j.contains("campaign") || !j["campaign"].is_string()) {
    throw InputError("campaign gather: " + list + ": no \"campaign\" (the campaign file's path)");
  }
  const std::string file = j["campaign"].get<std::string>();
  if (!fs::exists(file)) {
    throw InputError("campaign gather: " + list + " names the campaign file " + file + ", which no longer exists");
  }
  return {file, j.value("runs", nlohmann::json())};
}

int Run(CampaignOptions o) {
  // the scenarios name their detectors when the campaign loads; the worker
  // threads share this process's plugins, Slurm tasks get the same paths
  std::vector<std::string> plugin_paths;
  for (const auto& p : LoadDetectorPlugins(o.detector_plugins)) plugin_paths.push_back(p.path);
  o.detector_plugins = plugin_paths;
  GatherSource gathered;
  if (!o.gather.empty()) {
    gathered = CampaignFileOf(o.gather);
    o.out = o.gather;
    o.campaign = gathered.file;
    o.collect = true;
  }
  if (o.campaign.empty()) throw ConfigError("campaign: give a CAMPAIGN.yaml (or `campaign gather DIR`)");
  if (!fs::is_regular_file(o.campaign)) throw InputError("campaign: " + o.campaign + ": no such file");
  if (o.out.empty()) throw ConfigError("campaign: --out DIR is required");
  if (o.backend != "local" && o.backend != "slurm") {
    throw ConfigError("campaign: --backend must be local or slurm (got '" + o.backend + "')");
  }
  if ((o.task >= 0) != (o.of > 0)) throw ConfigError("campaign: --task K and --of N go together");
  if (o.task >= 0 && o.task >= o.of) {
    throw ConfigError("campaign: --task " + std::to_string(o.task) + " is not below --of " + std::to_string(o.of));
  }
  if (o.collect && o.task >= 0) throw ConfigError("campaign: --collect merges every task's runs; drop --task");
  if ((o.no_submit || o.no_wait) && o.backend != "slurm") {
    throw ConfigError("campaign: --no-submit and --no-wait need --backend slurm");
  }
  if (!(o.poll_s > 0)) throw ConfigError("campaign: --slurm-poll must be > 0 seconds");
  o.slurm.Validate();
  const int jobs = ThreadsOption(o.jobs, "campaign --jobs");
  const cg::Campaign c = cg::LoadCampaign(o.campaign);  // every key checked before anything runs
  // gather: the runs must be those the file gives today, else the folder is not its campaign's
  if (!o.gather.empty() && cg::RunListJson(c)["runs"] != gathered.runs) {
    throw InputError("campaign gather: " + o.campaign + " has changed since the campaign in '" + o.gather +
                     "' ran (its runs differ from runs.json); rerun it with --resume");
  }
  PrepareOutputFolder(o.out, "campaign folder");

  if (o.collect) return Finish(c, cg::ReadRecords(c, o.out), o);
  if (o.backend == "slurm" && o.task < 0) return RunOnSlurm(c, o);
  // the run list first, so that an interrupted campaign can be gathered
  if (o.task < 0) WriteFileAtomic(o.out + "/runs.json", cg::RunListJson(c).dump(2) + "\n");

  cg::RunnerOptions r;
  r.jobs = jobs;
  r.resume = o.resume;
  r.progress = ProgressPrinter(o.quiet);
  if (o.task >= 0) {  // one array task: its chunk's run folders only
    const auto [first, last] = cg::ChunkRange(c.runs.size(), o.of, o.task);
    r.first = first;
    r.last = last;
    const auto records = cg::RunCampaign(c, o.out, r);
    std::size_t failed = 0;
    for (const auto& rec : records) failed += rec.status != "ok";
    std::printf("task %d of %d: runs %zu-%zu, %zu failed\n", o.task, o.of, first, last, failed);
    return failed > 0 ? kRunsFailed : 0;
  }
  return Finish(c, cg::RunCampaign(c, o.out, r), o);
}

const CommandRegistrar kCampaign(
    "campaign", "Run a scenario over a grid, random samples and seeds: tables, summary, report, figures",
    [](CLI::App& app) {
      auto o = std::make_shared<CampaignOptions>();
      // not ->required(): `campaign gather DIR` gives neither
      app.add_option("campaign", o->campaign, "Campaign YAML file (docs/campaigns.md)");
      app.add_option("--out", o->out, "Campaign folder to write (required)");
      AddDetectorPluginOption(app, o->detector_plugins);
      CLI::App* gather = app.add_subcommand(
          "gather", "Merge a campaign folder's run folders into its tables, report and figures again");
      gather->add_option("dir", o->gather, "The campaign folder (its runs.json names the campaign file)")->required();
      gather->fallthrough();  // --no-plots, --quiet, --detector-plugin after DIR
      app.add_option("--backend", o->backend, "local (worker threads here) or slurm (submit an sbatch job array, wait, collect)")
          ->capture_default_str();
      app.add_option("--jobs", o->jobs, "Worker threads (0: one per core)")->capture_default_str();
      app.add_flag("--resume", o->resume, "Skip runs complete with the same resolved config; rerun failed and missing ones");
      app.add_option("--task", o->task, "Run only chunk K (0-based) of --of N (what each Slurm array task runs)");
      app.add_option("--of", o->of, "The number of chunks of --task");
      app.add_flag("--collect", o->collect, "Merge the run folders in --out into the tables, report and figures (as gather)");
      app.add_flag("--no-submit", o->no_submit, "slurm: write the script only (submit it with sbatch yourself)");
      app.add_flag("--no-wait", o->no_wait, "slurm: submit, print the job id and return (then gather)");
      app.add_option("--slurm-poll", o->poll_s, "slurm: seconds between squeue polls")->capture_default_str();
      app.add_flag("--no-plots", o->no_plots, "Do not draw the figures");
      app.add_flag("--quiet", o->quiet, "No progress on stderr");
      app.add_option("--slurm-tasks", o->slurm.tasks, "Array tasks (0: one per --slurm-runs-per-task runs)")
          ->capture_default_str();
      app.add_option("--slurm-runs-per-task", o->slurm.runs_per_task, "Runs per array task")->capture_default_str();
      app.add_option("--slurm-max-parallel", o->slurm.max_parallel, "At most this many array tasks at once (0: no limit)")
          ->capture_default_str();
      app.add_option("--slurm-cpus-per-task", o->slurm.cpus_per_task, "CPUs (worker threads) of each task")
          ->capture_default_str();
      app.add_option("--slurm-partition", o->slurm.partition, "Partition (empty: the default)");
      app.add_option("--slurm-time", o->slurm.time, "Time limit of each task")->capture_default_str();
      app.add_option("--slurm-mem", o->slurm.mem, "Memory of each task")->capture_default_str();
      return [o]() { return Run(*o); };
    });

}  // namespace
}  // namespace beamguide::apps
