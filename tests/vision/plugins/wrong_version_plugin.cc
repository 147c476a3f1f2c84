// A test plugin that says it was built against another beamguide version: its
// entry point is written by hand, as an older or newer release's macro would.
#include "beamguide/vision/detector_plugin.h"

namespace {
void Register(beamguide::vision::DetectorRegistrar&) {}
}  // namespace

extern "C" __attribute__((visibility("default"))) const beamguide::vision::DetectorPluginInfo*
beamguide_detector_plugin_v1() {
  static const beamguide::vision::DetectorPluginInfo info{beamguide::vision::kDetectorPluginAbi, "0.0.9",
                                                          beamguide::vision::DetectorPluginLayout::Compiled(),
                                                          &Register};
  return &info;
}
