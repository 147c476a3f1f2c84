#include "beamguide/sim/loop/paper.h"

#include <cstdio>
#include <mutex>

#include "beamguide/common/task_pool.h"
#include "beamguide/sim/loop/closed_loop.h"
#include "beamguide/sim/loop/run_folder.h"

namespace beamguide::sim {

void RunPaper(std::vector<PaperRun>& runs, const std::string& out, int threads, const PaperRunDone& on_done) {
  std::mutex io;
  RunTasks(runs.size(), threads, [&](std::size_t i) {
    PaperRun& r = runs[i];
    const RunResult result = RunScenario(r.loaded);
    r.metrics = ComputeMetrics(r.loaded, result);
    r.wall_s = result.timing.wall_s;
    if (!out.empty()) {
      const std::string folder = out + "/" + r.key;
      WriteRunFolder(folder, r.loaded, result, r.metrics);
      if (on_done) on_done(r, folder);
    }
    std::lock_guard<std::mutex> lock(io);
    std::fprintf(stderr, "paper: %-26s done (%.1f s simulated in %.1f s)\n", r.key.c_str(), result.timing.simulated_s,
                 result.timing.wall_s);
  });
}

}  // namespace beamguide::sim
