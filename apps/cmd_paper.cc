// `beamguide paper --out DIR`: the four experiments of the paper's section 4
// (and the tolerance claim of section 2), with joint and endpoint control,
// their run folders, paper-style figures, report.md and summary.json.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "apps/animation.h"
#include "apps/command.h"
#include "apps/plot_queue.h"
#include "apps/threads_option.h"
#include "beamguide/common/atomic_file.h"
#include "beamguide/common/share_dir.h"
#include "beamguide/sim/loop/paper.h"

namespace beamguide::apps {
namespace {

struct PaperOptions {
  std::string out;
  std::string scenarios = SharePath("scenarios");
  int threads = 0;
  bool no_plots = false;
  bool animate = false;
};

// the run --animate films: the impulse under endpoint control (Figs. 5-6)
constexpr const char* kAnimatedRun = "impulse_endpoint";

int RunPaperCommand(const PaperOptions& o) {
  const int threads = ThreadsOption(o.threads, "paper");
  auto runs = sim::PaperRuns(o.scenarios);
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) throw OutputError("cannot create " + o.out + ": " + ec.message());
  const auto t0 = std::chrono::steady_clock::now();
  // one interpreter draws every figure, each run's as soon as it is written
  // (in parallel with the runs still simulating), the paper's at the end
  PlotQueue plots;
  sim::PaperRunDone plot_run;
  if (!o.no_plots) {
    plot_run = [&plots, &o](const sim::PaperRun& run, const std::string& folder) {
      plots.Add("plot_run.py", folder);
      if (o.animate && run.key == kAnimatedRun) plots.Add("animate_run.py", folder);  // animation.mp4
    };
  }
  sim::RunPaper(runs, o.out, threads, plot_run);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // real-time factor of one image-in-loop run on one core: simulated / wall, summed
  double simulated = 0.0, run_wall = 0.0;
  for (const auto& r : runs) {
    simulated += r.loaded.duration_s;
    run_wall += r.wall_s;
  }
  const double rtf = run_wall > 0 ? simulated / run_wall : 0.0;
  WriteFileAtomic(o.out + "/summary.json", sim::PaperSummaryJson(runs, rtf));
  WriteFileAtomic(o.out + "/report.md", sim::PaperReportMarkdown(runs, rtf, wall));
  std::printf("paper: %zu runs in %.1f s (real-time factor %.1f per core)\n", runs.size(), wall, rtf);
  if (!o.no_plots) {
    std::fflush(stdout);
    plots.Add("plot_paper.py", o.out);
    plots.Add("html_report.py", o.out);  // after the figures and the animation it embeds
    if (!plots.Finish()) std::cerr << "beamguide: paper figures could not be made (python with matplotlib needed)\n";
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("paper: figures drawn, %.1f s in all\n", total);
  }
  int rc = 0;
  if (o.animate && o.no_plots) {
    const std::string folder = o.out + "/" + kAnimatedRun;
    rc = Animate(folder, folder + "/animation.mp4", AnimationOptions{});
  }
  if (o.animate) std::printf("animation: %s/%s/animation.mp4\n", o.out.c_str(), kAnimatedRun);
  if (!o.no_plots) std::printf("report: %s/report.html\n", o.out.c_str());
  std::printf("report: %s/report.md\nsummary: %s/summary.json\n", o.out.c_str(), o.out.c_str());
  return rc;
}

const CommandRegistrar kPaper("paper", "Reproduce the paper's experiments (section 4) and write a report",
                              [](CLI::App& app) {
                                auto o = std::make_shared<PaperOptions>();
                                app.add_option("--out", o->out, "Folder for the runs, figures and report")->required();
                                app.add_option("--scenarios", o->scenarios, "Folder of the paper scenarios");
                                app.add_option("--threads", o->threads, "Runs in parallel (default: all cores)");
                                app.add_flag("--no-plots", o->no_plots, "Skip the PNG figures (and report.html)");
                                app.add_flag("--animate", o->animate,
                                             "Also film the impulse run: impulse_endpoint/animation.mp4");
                                return [o]() { return RunPaperCommand(*o); };
                              });

}  // namespace
}  // namespace beamguide::apps
