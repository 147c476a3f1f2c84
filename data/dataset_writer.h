// Streaming, crash-safe writer of a dataset folder (data/FORMAT.md).
//
//   data::DatasetManifest m;                 // size, bit depth, camera, truth, extras
//   m.width_px = m.height_px = 128; m.has_truth = true;
//   m.frame_storage = data::FrameStorage::kRaw;   // or kPng (one PNG per frame)
//   m.extra_columns = {"theta1_rad", "theta2_rad", "beam_x_m", "beam_y_m", "mode"};
//   data::DatasetWriter writer("out/run1.dataset", m);
//   for (...) writer.Append(frame, &truth, {FormatDouble(q1), ..., "endpoint"});
//   writer.Finish();                         // manifest: frame_count, complete: true
//
// Order of writes, so that a crash never leaves a manifest claiming frames that
// are not there: the manifest is written first with frame_count 0 and complete:
// false; each frame's pixels are written (its PNG written and closed, or its
// bytes appended to frames.raw and flushed), and only then is its frames.csv
// row appended and flushed; Finish() replaces the manifest atomically (write
// then rename) with the row count and complete: true. After a crash every row
// of frames.csv names a whole frame and readers recover them; a torn frame at
// the end of frames.raw is named by no row.
//
// Encoding, row formatting and file writes run on a background thread by
// default (bounded queue), so a recorded closed-loop run pays about one image
// copy per frame. The worker takes frames in batches: it writes the batch's
// pixels, flushes them, then its rows, flushed (two write calls per batch for
// raw frames). A crash loses at most the frames not yet written, never the
// order "pixels before the row that names them".
#pragma once

#include <algorithm>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "beamguide/data/dataset.h"
#include "beamguide/data/raw_frames.h"
#include "beamguide/vision/image_frame.h"

namespace beamguide::data {

class DatasetWriter {
 public:
  struct Params {
    int png_compression = 1;     // 0..9; 1 is fast and still lossless
    bool huffman_only = true;    // zlib Z_HUFFMAN_ONLY: faster, about the same size on noisy frames
    bool overwrite = false;      // replace an existing dataset folder's files
    bool background = true;      // encode and write on a worker thread
    int queue_frames = 256;      // frames waiting for the worker before Append blocks
    int batch_frames = 32;       // the worker is woken when this many wait (else every 20 ms)
    // frames.raw layout (data/raw_frames.h): 2 adds a CRC-32 to every frame;
    // 1 keeps the older bytes (a frozen benchmark must not change them)
    int raw_container_version = kRawContainerVersion;

    template <class V>
    void VisitFields(V& v) {
      v("png_compression", png_compression);
      v("huffman_only", huffman_only);
      v("overwrite", overwrite);
      v("background", background);
      v("queue_frames", queue_frames);
      v("batch_frames", batch_frames);
      v("raw_container_version", raw_container_version);
    }
    void Validate() const;
  };

  // Creates `folder` (and frames/ or frames.raw, per manifest.frame_storage)
  // and writes the provisional manifest. A folder that already holds a
  // manifest.yaml, frames.csv or frames.raw is an InputError unless
  // params.overwrite (which also clears old frames of either storage).
  // `manifest.frame_count`, `complete` and `format_version` are ignored.
  DatasetWriter(std::string folder, DatasetManifest manifest, Params params);
  DatasetWriter(std::string folder, DatasetManifest manifest);
  // Finishes the dataset if Finish() was not called (errors are swallowed).
  ~DatasetWriter();
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  // Queues one frame. The image must be CV_8UC1 or CV_16UC1 of the manifest's
  // size; `truth` may be null only when the manifest has no truth; `extras`
  // holds one cell per manifest extra column (commas and quotes are quoted,
  // line breaks refused); `condition` is a manifest condition id or empty. Throws InputError on a mismatch or a failed write.
  void Append(const vision::ImageFrame& frame, const vision::SpotTruth* truth,
              const std::vector<std::string>& extras = {}, const std::string& condition = "");

  // Waits for every queued frame, then writes the final manifest. Returns the
  // number of frames. Calling it twice is harmless. complete = false keeps the
  // manifest's `complete: false` (a copy of an interrupted source, or a copy
  // that stopped at a bad frame); `provenance` entries are added to it.
  std::int64_t Finish(bool complete = true, const std::map<std::string, std::string>& provenance = {});

  std::int64_t frames_queued() const { return queued_; }
  const std::string& folder() const { return folder_; }

 private:
  struct Job {  // one frame, formatted into its row by whoever writes it
    cv::Mat image;
    std::int64_t slot = 0;  // frame number in this dataset: PNG name or raw slot
    std::int64_t index = 0;
    double time_s = 0.0;
    bool has_truth = false;
    vision::SpotTruth truth;
    std::vector<std::string> extras;
    std::string condition;
  };
  std::string FormatRow(const Job& job, const std::string& file) const;
  // writes the frames of `jobs`, then their rows (the rows only once every frame is whole)
  void WriteJobs(std::deque<Job>& jobs);
  void WorkerLoop();
  // frames that make the worker start writing (never more than the queue holds)
  std::size_t BatchFrames() const {
    return static_cast<std::size_t>(std::min(params_.batch_frames, params_.queue_frames));
  }
  void RethrowWorkerError();

  std::string folder_;
  DatasetManifest manifest_;
  Params params_;
  std::FILE* csv_ = nullptr;
  std::unique_ptr<RawFrameWriter> raw_;  // frame_storage raw
  std::int64_t queued_ = 0;
  std::int64_t written_ = 0;
  bool finished_ = false;
  std::vector<int> png_flags_;

  std::thread worker_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Job> queue_;       // waiting for the worker
  std::vector<cv::Mat> spare_images_;  // written frames' buffers, reused by Append (no page faults)
  std::size_t pending_ = 0;     // queued or being written
  bool worker_idle_ = false;    // the worker waits for frames
  bool flush_now_ = false;      // Finish() wants everything written
  bool stop_ = false;
  std::exception_ptr worker_error_;
};

}  // namespace beamguide::data
