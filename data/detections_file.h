// Reader of a detections file made by any tool, for scoring against a
// dataset's truth (data/FORMAT.md "Detections made elsewhere"): one CSV row per
// frame, the columns of `beamguide replay`'s detections.csv.
//
//   auto frames = data::ReadAll(*data::OpenFrameSource("bench.dataset"));
//   data::Detections d = data::ReadDetections("mine.csv", frames);
//   auto rows = data::ScoreAnswers("mine", manifest, frames, d.answers, {});
//
// A bad file is an InputError naming the file and the line: a missing or
// unknown column, a row with the wrong number of cells, an unparsable or
// non-finite cell where a number is needed, a frame that is not in the
// dataset, a frame given twice. A dataset frame without a row counts as not
// found (Detections::missing lists them, for the caller to state).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "beamguide/data/frame_source.h"
#include "beamguide/vision/spot_measurement.h"

namespace beamguide::data {

struct Detections {
  std::vector<vision::SpotMeasurement> answers;  // one per dataset frame, in its order
  std::vector<std::int64_t> missing;             // indices of the dataset frames without a row
  std::string key;                               // what rows were matched by: "frame" or "file"
  std::int64_t rows = 0;
};

// The columns a detections file may hold; frame or file, found, u_px and v_px are required.
const std::vector<std::string>& DetectionColumns();

// Reads `path` and matches its rows to `frames` by the frame column (the
// dataset's frame index; then a file cell, if any, must name the same frame),
// else by the file column.
Detections ReadDetections(const std::string& path, const std::vector<FrameRecord>& frames);

}  // namespace beamguide::data
