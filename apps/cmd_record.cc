// `beamguide record --scenario FILE --out DATASET`: a synthetic dataset from the
// camera renderer alone (sim/optics), a full-factorial sweep of spot size,
// signal, background, read noise and motion blur, with full ground truth.
// The same sweep feeds `beamguide bench --synthetic FILE` (in memory). The
// conditions render in parallel (--threads), each from its own random streams,
// and are written in order: the dataset's bytes do not depend on the thread count.
// --format png (default: one PNG per frame, for any tool) or raw (frames.raw).
// --preset benchmark-v1 records a frozen benchmark (apps/benchmark_preset.h)
// and prints its SHA-256 beside the published one.
//
// Scenario file (every key optional; unknown keys are errors):
//   seed: 1
//   frames_per_condition: 100
//   range_px: 10            # true centres uniform in +-range_px around the image centre
//   renderer: {...}         # sim::CameraRenderer::Params (camera, gain, bit depth, hot pixels, ...)
//   sweep:                  # lists; one condition per combination
//     spot_sigma_px: [1.0, 2.0]
//     signal_e: [200, 500, 1000, 3000, 10000, 30000]
//     background_e_per_px: [5, 50]
//     read_noise_e: [5]
//     blur_px: [0]          # spot travel along u during the exposure
#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <thread>

#include "apps/benchmark_preset.h"
#include "apps/command.h"
#include "apps/option_checks.h"
#include "apps/threads_option.h"
#include "apps/sweep.h"
#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"
#include "beamguide/common/sha256.h"
#include "beamguide/data/dataset_writer.h"

namespace beamguide::apps {

namespace {

struct RecordArgs {
  std::string scenario;
  std::string out;
  std::int64_t seed = -1;
  int frames = 0;
  int threads = 0;
  bool overwrite = false;
  int png_compression = 1;
  std::string format = "png";
  std::string preset;
};

// The checksum of a recorded preset, and whether it is the published one.
void PrintPresetChecksum(const BenchmarkPreset& preset, const std::string& folder) {
  Sha256 sha;
  std::uintmax_t bytes = 0;
  for (const auto& name : BenchmarkChecksumFiles()) {
    const std::string path = (std::filesystem::path(folder) / name).string();
    sha.UpdateFile(path);
    bytes += std::filesystem::file_size(path);
  }
  const std::string hex = sha.HexDigest();
  std::cout << "record: " << preset.name << " sha256 " << hex << " (" << bytes << " bytes: manifest.yaml, frames.csv, "
            << "frames.raw in that order)\n";
  if (hex == preset.sha256) {
    std::cout << "record: this is the published " << preset.name << " checksum: scores on it are comparable\n";
  } else {
    std::cerr << "record: warning: the published " << preset.name << " checksum is " << preset.sha256
              << ": this machine rendered other bytes, so its scores are not comparable with published ones\n";
  }
}

int RunRecord(const RecordArgs& args) {
  const BenchmarkPreset* preset = args.preset.empty() ? nullptr : &FindBenchmarkPreset(args.preset);
  YAML::Node scenario = args.scenario.empty() ? StandardSweep() : LoadYamlFile(args.scenario);
  std::string where = args.scenario.empty() ? "standard sweep" : args.scenario;
  if (preset) {
    scenario = YAML::Load(preset->scenario_yaml);
    where = "preset " + preset->name;
  }
  const Sweep sweep(scenario, where, args.seed, args.frames);
  data::DatasetManifest m = sweep.manifest();
  m.frame_storage = data::ParseFrameStorage(args.format, "record --format");
  if (preset) {
    // the same bytes on every machine and day: raw frames (PNG bytes depend on
    // the zlib build), and no creation time or tool version in the manifest
    m.frame_storage = data::FrameStorage::kRaw;
    m.provenance.erase("created_utc");
    m.provenance.erase("version");
    m.provenance["preset"] = preset->name;
  }
  data::DatasetWriter::Params wp;
  wp.overwrite = args.overwrite;
  wp.png_compression = args.png_compression;
  // a frozen benchmark keeps the container layout its checksum was published with
  if (preset) wp.raw_container_version = 1;
  data::DatasetWriter writer(args.out, m, wp);
  const int threads = ThreadsOption(args.threads, "record");
  const std::int64_t total = sweep.frames();
  std::int64_t done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  sweep.Render(threads, [&](data::FrameRecord& f) {
    writer.Append(f.frame, &f.truth, {}, f.condition);
    ++done;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last).count() > 0.5) {
      last = now;
      std::cerr << "record: " << done << "/" << total << " frames\r" << std::flush;
    }
  });
  const std::int64_t n = writer.Finish();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cerr << std::string(40, ' ') << "\r";
  std::cout << "record: " << n << " frames in " << args.out << " (" << data::ToString(m.frame_storage) << ", " << s
            << " s)\n";
  if (preset) PrintPresetChecksum(*preset, args.out);
  return 0;
}

const CommandRegistrar kRecord(
    "record", "Render a synthetic dataset (a sweep of spot, signal, background, noise, blur)", [](CLI::App& sub) {
      auto args = std::make_shared<RecordArgs>();
      auto* scenario = sub.add_option("--scenario", args->scenario, "sweep scenario YAML (default: the standard sweep)");
      sub.add_option("--out", args->out, "dataset folder to create")->required();
      auto* seed = sub.add_option("--seed", args->seed, "override the scenario's seed");
      auto* frames = sub.add_option("--frames", args->frames, "override frames_per_condition");
      auto* format = sub.add_option("--format", args->format, "frame storage: png (one file per frame) or raw (frames.raw)")
          ->capture_default_str();
      sub.add_option("--preset", args->preset,
                     "a frozen benchmark (benchmark-v1): fixed sweep, raw frames, prints its sha256")
          ->excludes(scenario)
          ->excludes(seed)
          ->excludes(frames)
          ->excludes(format);
      sub.add_option("--threads", args->threads, "render threads (default: all cores); same bytes for any count");
      sub.add_option("--png-compression", args->png_compression, "PNG level 0..9")->capture_default_str();
      sub.add_flag("--overwrite", args->overwrite, "replace an existing dataset in --out");
      return [args, frames]() {
        RequireAtLeast(frames, args->frames, 1, "record");
        return RunRecord(*args);
      };
    });

}  // namespace
}  // namespace beamguide::apps
