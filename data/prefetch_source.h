// A FrameSource that decodes ahead on a worker thread, so replaying a folder
// costs max(decode, detect) per frame instead of their sum on a 2-core machine.
//
//   auto source = data::Prefetch(data::OpenFrameSource(path, options), 16);
//
// Frames come out in the same order; an InputError raised while decoding is
// rethrown by Next() at the frame where it happened (the frames before it are
// delivered first).
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "beamguide/data/frame_source.h"

namespace beamguide::data {

class PrefetchingSource final : public FrameSource {
 public:
  PrefetchingSource(std::unique_ptr<FrameSource> inner, int depth);
  ~PrefetchingSource() override;
  bool Next(FrameRecord& out) override;
  // Frames the inner source skipped (valid once Next() returned false).
  std::int64_t inner_skipped() const { return inner_->skipped(); }

 private:
  void Produce();

  std::unique_ptr<FrameSource> inner_;
  std::size_t depth_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<FrameRecord> queue_;
  bool done_ = false;
  bool stop_ = false;
  std::exception_ptr error_;
  std::thread worker_;
};

std::unique_ptr<FrameSource> Prefetch(std::unique_ptr<FrameSource> inner, int depth = 16);

}  // namespace beamguide::data
