// The recorded-dataset format (data/FORMAT.md): a folder holding
//   manifest.yaml  what the frames are (sensor, size, bit depth, camera, truth, provenance)
//   frames.csv     one row per frame: index, time, file, condition, truth, extra columns
//   frames/        lossless PNG files (16-bit for 16-bit frames), or
//   frames.raw     the raw frame container (data/raw_frames.h), per manifest frame_storage
// This header holds the manifest value type and the fixed column names shared
// by the writer (dataset_writer.h) and the reader (frame_source.h).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "beamguide/vision/camera_model.h"

namespace beamguide::data {

// Version 2 added frame_storage (raw container); readers still read version 1
// (always PNG frames). Writers write version 2.
inline constexpr int kFormatVersion = 2;
inline constexpr int kOldestFormatVersion = 1;
inline constexpr const char* kManifestFile = "manifest.yaml";
inline constexpr const char* kFramesCsv = "frames.csv";
inline constexpr const char* kFramesDir = "frames";

// The columns every frames.csv starts with, in this order. Truth cells are
// empty when the dataset has no ground truth.
const std::vector<std::string>& CoreColumns();

// Where a dataset keeps its pixels.
enum class FrameStorage {
  kPng,  // frames/NNNNNN.png, one lossless PNG per frame (any tool reads them)
  kRaw,  // frames.raw, fixed-size little-endian frames appended to one file (fast to write)
};
const char* ToString(FrameStorage storage);
// "png" or "raw"; anything else is a ConfigError naming `key`.
FrameStorage ParseFrameStorage(const std::string& text, const std::string& key);

// A named set of conditions (the parameters a synthetic sweep varied), e.g.
// {"spot_sigma_px": 1.5, "signal_e": 2000, "background_e_per_px": 10, "read_noise_e": 5}.
struct DatasetCondition {
  std::string id;
  std::vector<std::pair<std::string, double>> values;

  // The value of `key`, or `fallback` when the condition does not set it.
  double Get(const std::string& key, double fallback) const;
};

struct DatasetManifest {
  int format_version = kFormatVersion;
  std::string sensor = "camera";         // only imaging sensors are stored as frames
  int width_px = 128;
  int height_px = 128;
  int bit_depth = 16;                    // significant bits per pixel (1..16)
  FrameStorage frame_storage = FrameStorage::kPng;  // PNG files or the raw container
  double pixel_pitch_m = 0.0;            // sensor pixel pitch; 0 = unknown
  vision::CameraModel::Params camera;    // detector-plane geometry (metres per pixel etc.)
  double gain_e_per_adu = 1.0;           // photo-electrons per pixel count
  double black_level_adu = 0.0;          // pedestal added before quantisation
  double read_noise_e = 0.0;             // read noise, electrons rms; 0 = unknown
  bool has_truth = false;                // frames.csv carries SpotTruth columns
  std::vector<std::string> extra_columns;  // after the core columns, e.g. theta1_rad
  std::vector<DatasetCondition> conditions;
  std::map<std::string, std::string> provenance;  // generator, version, seed, scenario, created_utc
  std::int64_t frame_count = 0;          // rows in frames.csv (only valid when complete)
  bool complete = false;                 // false while (or if a crash happened while) writing

  // The YAML text of the manifest.
  std::string ToYaml() const;
  // Parses and validates manifest text; errors are InputError naming `where` and the key.
  static DatasetManifest FromYaml(const std::string& text, const std::string& where);
  // The condition with this id, or nullptr.
  const DatasetCondition* FindCondition(const std::string& id) const;
};

}  // namespace beamguide::data
