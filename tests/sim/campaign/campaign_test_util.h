// Tiny campaigns for the tests: 0.3 s runs of the paper's impulse (at 0.1 s).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace beamguide::sim::campaign::testing {

// A fresh folder for this test (ctest runs tests in parallel processes).
inline std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "campaign_" + name + "_" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The overrides that make a 0.3 s impulse run, as a campaign's `set:`.
inline std::string ShortSet() {
  return "set: [duration_s=0.3, disturbances.0.time_s=0.1, metrics.event_time_s=0.1, "
         "'guidance.program.segments=[{type: dwell, duration_s: 0.3}]']\n";
}

// A campaign file in `dir`: both controllers, then `body` (grid, samples, ...).
// The joint variant's scenario is `joint_scenario` (a name beside the file, or a path).
inline std::string TinyCampaign(const std::string& dir, const std::string& body, const std::string& name = "c.yaml",
                                const std::string& joint_scenario = std::string(BEAMGUIDE_SCENARIOS) + "/impulse_joint.yaml") {
  const std::string scenarios = BEAMGUIDE_SCENARIOS;
  return WriteText(dir + "/" + name, "name: tiny\nseed: 5\n" + ShortSet() +
                                         "variants:\n"
                                         "  - {name: endpoint, scenario: " + scenarios + "/impulse_endpoint.yaml}\n"
                                         "  - {name: joint, scenario: " + joint_scenario + "}\n" + body);
}

// campaign.csv without its last two columns (wall_time_s, realtime_factor).
inline std::string WithoutWallTime(const std::string& csv) {
  std::istringstream in(csv);
  std::string out, line;
  while (std::getline(in, line)) {
    for (int k = 0; k < 2; ++k) line = line.substr(0, line.rfind(','));
    out += line + "\n";
  }
  return out;
}

}  // namespace beamguide::sim::campaign::testing
