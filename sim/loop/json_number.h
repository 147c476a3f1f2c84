// A double for a JSON output: NaN and infinities (a metric that does not
// apply, a margin that does not exist) become null, which every reader takes.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>

namespace beamguide::sim {

inline nlohmann::json JsonNumber(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

}  // namespace beamguide::sim
