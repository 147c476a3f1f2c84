#include "beamguide/data/prefetch_source.h"

namespace beamguide::data {

PrefetchingSource::PrefetchingSource(std::unique_ptr<FrameSource> inner, int depth)
    : inner_(std::move(inner)), depth_(depth < 1 ? 1 : static_cast<std::size_t>(depth)) {
  info_ = inner_->info();
  worker_ = std::thread([this] { Produce(); });
}

PrefetchingSource::~PrefetchingSource() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

void PrefetchingSource::Produce() {
  for (;;) {
    FrameRecord rec;
    bool more = false;
    try {
      more = inner_->Next(rec);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      done_ = true;
      cv_.notify_all();
      return;
    }
    std::unique_lock<std::mutex> lock(mutex_);
    if (!more) {
      done_ = true;
      cv_.notify_all();
      return;
    }
    cv_.wait(lock, [&] { return stop_ || queue_.size() < depth_; });
    if (stop_) return;
    queue_.push_back(std::move(rec));
    cv_.notify_all();
  }
}

bool PrefetchingSource::Next(FrameRecord& out) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [&] { return !queue_.empty() || done_; });
  if (!queue_.empty()) {
    out = std::move(queue_.front());
    queue_.pop_front();
    cv_.notify_all();
    return true;
  }
  skipped_ = inner_->skipped();
  if (error_) std::rethrow_exception(error_);
  return false;
}

std::unique_ptr<FrameSource> Prefetch(std::unique_ptr<FrameSource> inner, int depth) {
  return std::make_unique<PrefetchingSource>(std::move(inner), depth);
}

}  // namespace beamguide::data
