// Videos of run folders, drawn by scripts/animate_run.py (the libraries do not
// draw). `beamguide animate` and the --animate flags of `run` and `paper` share it.
#pragma once

#include <string>

namespace beamguide::apps {

struct AnimationOptions {
  double speed = 1.0;   // simulated seconds per second of video
  int fps = 25;         // frames per second of video
  std::string dataset;  // the dataset recorded with the run (real detector frames); empty: a schematic
};

// Checks the run folder, the output's type (.mp4 or .gif) and the options,
// throwing ConfigError (usage) or InputError (a folder that is not a run
// folder) with one line naming it, before any drawing starts.
void CheckAnimation(const std::string& run_dir, const std::string& out, const AnimationOptions& o);

// Checks, then writes `out` (and out's .json beside it). Returns the tool's
// exit code: 0, or the script's 2 / 3 / 4 after its one-line message; 1 when
// no interpreter could run the script.
int Animate(const std::string& run_dir, const std::string& out, const AnimationOptions& o);

}  // namespace beamguide::apps
