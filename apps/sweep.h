// Synthetic sweeps shared by `beamguide record` and `beamguide bench`
// (defined in apps/cmd_record.cc): a full-factorial set of conditions (spot
// size, signal, background, read noise, motion blur), each rendered by sim::CameraRenderer
// from its own random streams (positions/<id>, noise/<id>) derived from the
// seed, so a condition's frames do not depend on any other condition and the
// conditions can be rendered in parallel with the same bytes on any thread count.
//
//   apps::Sweep sweep(LoadYamlFile(path), path, /*seed_override=*/-1, /*frames_override=*/0);
//   sweep.Render(2, [&](data::FrameRecord& f) { writer.Append(f.frame, &f.truth, {}, f.condition); });
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "beamguide/data/dataset.h"
#include "beamguide/data/frame_source.h"

namespace beamguide::apps {

// Receives one rendered frame (with truth and condition id); it may move from it.
using SweepFrameSink = std::function<void(data::FrameRecord&)>;

class Sweep {
 public:
  // Reads and validates the sweep scenario (ConfigError naming `where` and the
  // key); `seed_override` >= 0 and `frames_override` > 0 replace the scenario's.
  Sweep(const YAML::Node& scenario, const std::string& where, std::int64_t seed_override, int frames_override);
  ~Sweep();
  Sweep(const Sweep&) = delete;
  Sweep& operator=(const Sweep&) = delete;

  // Sensor facts, one condition per combination (ids c000, c001, ...), provenance.
  const data::DatasetManifest& manifest() const;
  int frames_per_condition() const;
  std::int64_t frames() const;  // conditions x frames_per_condition

  // The frames of condition `i` (manifest order), in order. Frame indices and
  // times run over the whole sweep (condition i starts at i * frames_per_condition).
  std::vector<data::FrameRecord> RenderCondition(std::size_t i) const;
  // Every frame, in condition order, delivered to `sink` on the calling thread
  // while `threads` workers render up to 2 x threads conditions ahead. The
  // frames are the same for any thread count.
  void Render(int threads, const SweepFrameSink& sink) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The built-in standard sweep of `bench` without a dataset.
YAML::Node StandardSweep();

}  // namespace beamguide::apps
