// Readers of frames behind one interface: our datasets (manifest + frames.csv),
// a plain folder or glob of images (PNG, TIFF, BMP, PGM) without a manifest,
// and a video file (OpenCV VideoCapture).
//
//   data::ReadOptions opt;  opt.skip_bad_frames = true;
//   auto source = data::OpenFrameSource("data/samples/realdata/fokuspokus-real1", opt);
//   data::FrameRecord rec;
//   while (source->Next(rec)) detector.Detect(rec.frame);
//
// Every reader validates: a missing or corrupt frame, a frame of the wrong size
// or type, a frames.csv row that does not parse, a path leaving the dataset
// folder: each is an InputError naming the file and the line, or, with
// skip_bad_frames, a warning (ReadOptions::warn) and the frame is skipped.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "beamguide/data/dataset.h"
#include "beamguide/vision/image_frame.h"

namespace beamguide::data {

struct ReadOptions {
  bool skip_bad_frames = false;
  // Receives each warning (one line, no line break); default: stderr.
  std::function<void(const std::string&)> warn;
};

// One frame and what is known about it.
struct FrameRecord {
  vision::ImageFrame frame;
  bool has_truth = false;
  vision::SpotTruth truth;
  std::string file;                 // as named by the source (relative to a dataset folder)
  std::string condition;            // condition id, empty if none
  std::vector<std::string> extras;  // cells of info().manifest.extra_columns
  std::int64_t line = 0;            // line in frames.csv (0 when there is none)
};

struct SourceInfo {
  std::string kind;           // "dataset", "images" or "video"
  std::string path;           // as opened
  DatasetManifest manifest;   // read (datasets) or made up from the first frame (others)
  std::int64_t frames = -1;   // number of frames the source expects to give, -1 if unknown
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame, or false at the end. Throws InputError on a bad frame
  // unless skip_bad_frames (then warns and moves on).
  virtual bool Next(FrameRecord& out) = 0;
  const SourceInfo& info() const { return info_; }
  // Frames skipped so far because they were bad.
  std::int64_t skipped() const { return skipped_; }

 protected:
  // Throws InputError(message) or, with skip_bad_frames, warns and counts a skip.
  void Bad(const std::string& message);
  void Warn(const std::string& message) const;

  SourceInfo info_;
  ReadOptions options_;
  std::int64_t skipped_ = 0;
};

// Opens a dataset folder (has manifest.yaml; or the manifest.yaml itself), an
// image folder, a glob pattern in the last path component ("dir/*.png"), a
// single image, or a video file. Throws InputError if nothing usable is there.
std::unique_ptr<FrameSource> OpenFrameSource(const std::string& path, const ReadOptions& options = {});

// Reads every remaining frame of a source into memory.
std::vector<FrameRecord> ReadAll(FrameSource& source);

// True if `name` ends in an image extension the folder reader takes.
bool IsImageFileName(const std::string& name);
// "Natural" order: digit runs compare as numbers (z_2p0 before z_10p0).
bool NaturalLess(const std::string& a, const std::string& b);

}  // namespace beamguide::data
