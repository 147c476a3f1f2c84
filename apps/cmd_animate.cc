// `beamguide animate RUN_DIR --out FILE.mp4|.gif`: a video of a run folder
// (scripts/animate_run.py draws it; apps/animation.h).
#include <CLI/CLI.hpp>

#include <memory>

#include "apps/animation.h"
#include "apps/command.h"

namespace beamguide::apps {
namespace {

struct AnimateOptions {
  std::string run_dir;
  std::string out;
  AnimationOptions animation;
};

const CommandRegistrar kAnimate(
    "animate", "A video of a run folder: the arm from above, the detector, the tip error and the mode",
    [](CLI::App& app) {
      auto o = std::make_shared<AnimateOptions>();
      app.add_option("run_dir", o->run_dir, "Run folder (beamguide run --out)")->required();
      app.add_option("--out", o->out, "Video to write: FILE.mp4 (H.264, needs ffmpeg) or FILE.gif")->required();
      app.add_option("--speed", o->animation.speed, "Simulated seconds per second of video")->capture_default_str();
      app.add_option("--fps", o->animation.fps, "Frames per second of video")->capture_default_str();
      app.add_option("--dataset", o->animation.dataset,
                     "The dataset recorded with the run (run --record): the detector inset shows its frames "
                     "(else a schematic of the true and measured spot)");
      return [o]() { return Animate(o->run_dir, o->out, o->animation); };
    });

}  // namespace
}  // namespace beamguide::apps
