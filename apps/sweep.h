// Synthetic sweeps shared by `beamguide record` and `beamguide bench`
// (defined in apps/cmd_record.cc).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <string>

#include "data/dataset.h"
#include "vision/image_frame.h"

namespace beamguide::apps {

using SweepFrameSink =
    std::function<void(const vision::ImageFrame&, const vision::SpotTruth&, const std::string& condition)>;

// Renders the sweep described by `scenario` (conditions x frames), calling
// `begin` with the manifest before the first frame and `sink` for every frame.
data::DatasetManifest RenderSweep(const YAML::Node& scenario, const std::string& where, std::int64_t seed_override,
                                  int frames_override, const std::function<void(const data::DatasetManifest&)>& begin,
                                  const SweepFrameSink& sink);
// The built-in standard sweep of `bench` without a dataset.
YAML::Node StandardSweep();

}  // namespace beamguide::apps
