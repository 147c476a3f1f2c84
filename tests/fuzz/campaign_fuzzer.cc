// Campaign files, read as `beamguide campaign` reads them before any run: the
// spec, its expansion into runs and the check of every varied key against
// its scenario. Input: the campaign file, then optionally "--8<--" and a
// scenario file beside it (fuzz_scenario.yaml); the shipped scenarios are
// beside it too.
#include <filesystem>
#include <string>

#include "beamguide/sim/campaign/run_list.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

const std::string& Dir() {
  static const std::string dir = [] {
    const std::string d = beamguide::fuzz::ScratchDir() + "/campaign";
    std::filesystem::create_directories(d);
    beamguide::fuzz::LinkFilesOf(BEAMGUIDE_SCENARIOS_DIR, d);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beamguide;
  const auto parts = fuzz::SplitParts(data, size, 2);
  const std::string path = Dir() + "/fuzz_campaign.yaml";
  fuzz::WriteFile(path, parts[0]);
  fuzz::WriteFile(Dir() + "/fuzz_scenario.yaml", parts.size() > 1 ? parts[1] : "");
  fuzz::ExpectOnlyOurErrors([&] {
    const sim::campaign::Campaign c = sim::campaign::LoadCampaign(path);
    (void)sim::campaign::RunListJson(c).dump();
  });
  return 0;
}
