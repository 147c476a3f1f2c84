// A test plugin that registers "test-extra" and then "cog", a built-in's name:
// the load fails and neither name is kept.
#include "beamguide/vision/detector_plugin.h"

namespace {
std::unique_ptr<beamguide::vision::SpotDetector> Nothing(const YAML::Node&, const beamguide::vision::CameraModel&) {
  return nullptr;
}
void Register(beamguide::vision::DetectorRegistrar& registrar) {
  registrar.Add("test-extra", Nothing);
  registrar.Add("cog", Nothing);
}
}  // namespace

BEAMGUIDE_DETECTOR_PLUGIN(Register)
