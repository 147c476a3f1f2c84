// Scenario files: `base:` chains (a fuzzed base file, or any shipped scenario
// by name) and `--set` overrides. Input: the scenario, then optionally
// "--8<--" and a base file (fuzz_base.yaml), then "--8<--" and one override
// per line. A scenario that loads must load again from what it writes
// (config.yaml of a run re-runs the same run).
#include <filesystem>
#include <string>
#include <vector>

#include "beamguide/sim/loop/scenario.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

const std::string& Dir() {
  static const std::string dir = [] {
    const std::string d = beamguide::fuzz::ScratchDir() + "/scenarios";
    std::filesystem::create_directories(d);
    beamguide::fuzz::LinkFilesOf(BEAMGUIDE_SCENARIOS_DIR, d);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beamguide;
  const auto parts = fuzz::SplitParts(data, size, 3);
  const std::string path = Dir() + "/fuzz.yaml";
  fuzz::WriteFile(path, parts[0]);
  fuzz::WriteFile(Dir() + "/fuzz_base.yaml", parts.size() > 1 ? parts[1] : "");
  const std::vector<std::string> overrides = parts.size() > 2 ? fuzz::Lines(parts[2]) : std::vector<std::string>{};
  fuzz::ExpectOnlyOurErrors([&] {
    const sim::Scenario s = sim::LoadScenario(path, overrides);
    YAML::Node resolved = s.Resolved();
    try {
      const sim::Scenario again = sim::ScenarioFromYaml(resolved, "resolved");
      fuzz::Require(YAML::Dump(again.Resolved()) == YAML::Dump(resolved), "the resolved scenario reads back the same");
    } catch (const ConfigError& e) {
      fuzz::Require(false, std::string("the resolved scenario does not load: ") + e.what());
    }
  });
  return 0;
}
