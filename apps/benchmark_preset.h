// Frozen benchmarks: `beamguide record --preset NAME` renders a fixed sweep
// (fixed seed, conditions, size; raw frame storage, no creation time in the
// manifest) so that every machine writes the same bytes, and prints their
// SHA-256 (manifest.yaml, frames.csv, frames.raw, concatenated in that order:
// `cat manifest.yaml frames.csv frames.raw | sha256sum`) beside the published
// one (README.md, data/FORMAT.md). Scores on the same checksum are comparable.
#pragma once

#include <string>
#include <vector>

namespace beamguide::apps {

struct BenchmarkPreset {
  std::string name;
  std::string scenario_yaml;  // a sweep scenario (apps/sweep.h)
  std::string sha256;         // of the recorded files, as published
};

// The presets, oldest first. A preset is never changed: a new one gets a new name.
const std::vector<BenchmarkPreset>& BenchmarkPresets();
// The preset called `name`; ConfigError listing the names if there is none.
const BenchmarkPreset& FindBenchmarkPreset(const std::string& name);
// The files a preset's checksum covers, in order.
const std::vector<std::string>& BenchmarkChecksumFiles();

}  // namespace beamguide::apps
