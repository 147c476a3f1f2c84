#include "apps/benchmark_preset.h"

#include "beamguide/common/errors.h"

namespace beamguide::apps {

const std::vector<BenchmarkPreset>& BenchmarkPresets() {
  // 16 conditions x 100 frames of 64 x 64 px: small enough to record in a test
  static const std::vector<BenchmarkPreset> presets = {
      {"benchmark-v1",
       "seed: 1801\n"
       "frames_per_condition: 100\n"
       "range_px: 8\n"
       "renderer: {camera: {width_px: 64, height_px: 64}, noise_generator: sequential}\n"
       "sweep:\n"
       "  spot_sigma_px: [1.0, 2.0]\n"
       "  signal_e: [300, 1000, 3000, 10000]\n"
       "  background_e_per_px: [5, 50]\n"
       "  read_noise_e: [5]\n"
       "  blur_px: [0]\n",
       "e4ba12cd1ac5afa59e74c3b570d8c1281ec67d24660ccd916054e9b9d8cec205"}};
  return presets;
}

const BenchmarkPreset& FindBenchmarkPreset(const std::string& name) {
  std::string names;
  for (const auto& p : BenchmarkPresets()) {
    if (p.name == name) return p;
    names += (names.empty() ? "" : ", ") + p.name;
  }
  throw ConfigError("record: --preset '" + name + "' is not a preset (the presets are " + names + ")");
}

const std::vector<std::string>& BenchmarkChecksumFiles() {
  static const std::vector<std::string> files = {"manifest.yaml", "frames.csv", "frames.raw"};
  return files;
}

}  // namespace beamguide::apps
