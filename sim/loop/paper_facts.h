// The facts report.md quotes about the experimental system, read from the
// loaded scenarios (the arm's Params, the camera, the mirror, the encoders,
// the detector) instead of written into prose, so the report cannot disagree
// with what ran.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "beamguide/sim/loop/paper_runs.h"

namespace beamguide::sim {

using PaperFacts = std::map<std::string, std::string>;

// Facts by name, e.g. {"first_mode_hz", "6"}, {"camera_width_px", "128"},
// {"mirror_tau_s", "0.01"}, {"encoder2_counts", "512"}, {"detector", "cog"}.
// Needs the impulse, load and tolerance runs of `runs`.
PaperFacts CollectPaperFacts(const std::vector<PaperRun>& runs);

// `text` with every {name} replaced by facts[name]; an unknown name is a
// std::logic_error (a typo in the table, not a user's mistake).
std::string FillFacts(const std::string& text, const PaperFacts& facts);

}  // namespace beamguide::sim
