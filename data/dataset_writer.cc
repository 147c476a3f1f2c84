#include "beamguide/data/dataset_writer.h"

#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <filesystem>

#include "beamguide/common/atomic_file.h"
#include "beamguide/common/errors.h"
#include "beamguide/data/csv.h"

namespace beamguide::data {

namespace fs = std::filesystem;

void DatasetWriter::Params::Validate() const {
  RequireInRange(png_compression, 0, 9, "dataset_writer.png_compression");
  if (queue_frames < 1) throw ConfigError("dataset_writer.queue_frames must be >= 1");
  if (batch_frames < 1) throw ConfigError("dataset_writer.batch_frames must be >= 1");
  RequireInRange(raw_container_version, 1, 2, "dataset_writer.raw_container_version");
}

DatasetWriter::DatasetWriter(std::string folder, DatasetManifest manifest)
    : DatasetWriter(std::move(folder), std::move(manifest), Params{}) {}

DatasetWriter::DatasetWriter(std::string folder, DatasetManifest manifest, Params params)
    : folder_(std::move(folder)), manifest_(std::move(manifest)), params_(params) {
  params_.Validate();
  if (manifest_.bit_depth < 1 || manifest_.bit_depth > 16) {
    throw ConfigError("dataset manifest bit_depth must be in 1..16");
  }
  for (const auto& c : manifest_.extra_columns) {
    if (!IsPlainCell(c) || c.empty()) throw ConfigError("dataset extra column name '" + c + "' is not a plain CSV cell");
  }
  manifest_.camera.width_px = manifest_.width_px;
  manifest_.camera.height_px = manifest_.height_px;
  manifest_.format_version = kFormatVersion;
  manifest_.frame_count = 0;
  manifest_.complete = false;

  // refuse to mix with an existing dataset
  std::error_code ec;
  const fs::path dir(folder_);
  if (!params_.overwrite && (fs::exists(dir / kManifestFile, ec) || fs::exists(dir / kFramesCsv, ec) ||
                             fs::exists(dir / kRawFramesFile, ec))) {
    throw InputError(folder_ + ": already holds a dataset (refusing to overwrite)");
  }
  fs::create_directories(dir, ec);
  if (ec) throw InputError(folder_ + ": cannot create folder: " + ec.message());
  if (params_.overwrite) {  // the old frames of either storage go
    for (const auto& entry : fs::directory_iterator(dir / kFramesDir, ec)) fs::remove(entry.path(), ec);
    fs::remove(dir / kRawFramesFile, ec);
  }
  if (manifest_.frame_storage == FrameStorage::kPng) {
    fs::create_directories(dir / kFramesDir, ec);
    if (ec) throw InputError(folder_ + ": cannot create folder " + kFramesDir + ": " + ec.message());
  }

  // provisional manifest: claims no frames
  WriteFileAtomic((dir / kManifestFile).string(), manifest_.ToYaml());

  if (manifest_.frame_storage == FrameStorage::kRaw) {
    raw_ = std::make_unique<RawFrameWriter>((dir / kRawFramesFile).string(), manifest_.width_px,
                                            manifest_.height_px, manifest_.bit_depth, params_.raw_container_version);
  }
  const std::string csv_path = (dir / kFramesCsv).string();
  csv_ = std::fopen(csv_path.c_str(), "wb");
  if (!csv_) throw InputError("cannot open " + csv_path + " for writing");
  std::string header;
  for (const auto& c : CoreColumns()) header += (header.empty() ? "" : ",") + c;
  for (const auto& c : manifest_.extra_columns) header += "," + c;
  header += "\n";
  if (std::fputs(header.c_str(), csv_) < 0 || std::fflush(csv_) != 0) {
    throw InputError("cannot write " + csv_path);
  }

  // Huffman-only deflate: on noisy 12-bit frames it compresses about as well as
  // the default strategy (the noise leaves LZ77 little to match) in less time
  png_flags_ = {cv::IMWRITE_PNG_COMPRESSION, params_.png_compression, cv::IMWRITE_PNG_STRATEGY,
                params_.huffman_only ? cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY : cv::IMWRITE_PNG_STRATEGY_DEFAULT};
  if (params_.background) worker_ = std::thread([this] { WorkerLoop(); });
}

DatasetWriter::~DatasetWriter() {
  try {
    Finish();
  } catch (...) {
    // a destructor must not throw; rows already flushed stay readable
  }
  if (worker_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    worker_.join();
  }
  if (csv_) std::fclose(csv_);
}

void DatasetWriter::Append(const vision::ImageFrame& frame, const vision::SpotTruth* truth,
                           const std::vector<std::string>& extras, const std::string& condition) {
  if (finished_) throw InputError(folder_ + ": Append after Finish");
  RethrowWorkerError();
  const std::string what = folder_ + ": frame " + std::to_string(frame.index);
  const cv::Mat& img = frame.image;
  if (img.empty() || img.channels() != 1 || (img.depth() != CV_8U && img.depth() != CV_16U)) {
    throw InputError(what + ": image must be CV_8UC1 or CV_16UC1");
  }
  if (img.cols != manifest_.width_px || img.rows != manifest_.height_px) {
    throw InputError(what + ": image is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                     ", dataset is " + std::to_string(manifest_.width_px) + "x" +
                     std::to_string(manifest_.height_px));
  }
  if (manifest_.has_truth && !truth) throw InputError(what + ": the dataset has truth but none was given");
  if (extras.size() != manifest_.extra_columns.size()) {
    throw InputError(what + ": " + std::to_string(extras.size()) + " extra values for " +
                     std::to_string(manifest_.extra_columns.size()) + " extra columns");
  }
  if (!condition.empty() && !manifest_.FindCondition(condition)) {
    throw InputError(what + ": unknown condition '" + condition + "'");
  }
  // cells with commas or quotes are quoted; a frames.csv row is one line
  if (HasLineBreak(condition)) throw InputError(what + ": condition id holds a line break");
  for (const auto& e : extras) {
    if (HasLineBreak(e)) throw InputError(what + ": extra value '" + e + "' holds a line break");
  }
  // the row is formatted by the writing thread (a dozen shortest-exact doubles cost microseconds)
  Job job;
  job.slot = queued_;
  job.index = frame.index;
  job.time_s = frame.time_s;
  job.has_truth = manifest_.has_truth;
  if (manifest_.has_truth) job.truth = *truth;
  job.extras = extras;
  job.condition = condition;
  ++queued_;

  if (!params_.background) {
    job.image = img;
    std::deque<Job> one;
    one.push_back(std::move(job));
    WriteJobs(one);
    return;
  }
  // copy into a recycled buffer: fresh 32 kB blocks, freed in batches by the
  // worker, went back to the system and page-faulted on every copy
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!spare_images_.empty()) {
      job.image = std::move(spare_images_.back());
      spare_images_.pop_back();
    }
  }
  img.copyTo(job.image);  // reallocates only if the spare's size or type differs
  bool wake = false;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return pending_ < static_cast<std::size_t>(params_.queue_frames) || worker_error_; });
    if (worker_error_) std::rethrow_exception(worker_error_);
    queue_.push_back(std::move(job));
    ++pending_;
    // wake the worker for a full batch only: a wake-up per frame would cost
    // a system call and a context switch per frame
    wake = worker_idle_ && queue_.size() >= BatchFrames();
  }
  if (wake) cv_.notify_all();
}

std::string DatasetWriter::FormatRow(const Job& job, const std::string& file) const {
  std::string r = std::to_string(job.index) + "," + FormatDouble(job.time_s) + "," + CsvCell(file) + "," +
                  CsvCell(job.condition);
  if (job.has_truth) {
    const vision::SpotTruth& t = job.truth;
    r += std::string(",") + (t.beam_on ? "1" : "0") + "," + (t.on_active_area ? "1" : "0");
    for (double v : {t.u_px, t.v_px, t.x_m, t.y_m, t.signal_e, t.sigma_u_px, t.sigma_v_px, t.incidence_rad}) {
      r += "," + FormatDouble(v);
    }
  } else {
    r += ",,,,,,,,,,";
  }
  for (const auto& e : job.extras) r += "," + CsvCell(e);
  r += "\n";
  return r;
}

void DatasetWriter::WriteJobs(std::deque<Job>& jobs) {
  // the frames first, whole, and only then their rows: a row never names a
  // partial frame (a crash mid-frame leaves at most an orphan PNG or a torn
  // tail of frames.raw that no row points to)
  std::string rows;
  for (const Job& job : jobs) {
    std::string file;
    if (raw_) {
      const std::int64_t slot = raw_->Append(job.image);
      file = std::string(kRawFramesFile) + "#" + std::to_string(slot);
    } else {
      char name[32];
      std::snprintf(name, sizeof(name), "%06lld.png", static_cast<long long>(job.slot));
      file = std::string(kFramesDir) + "/" + name;
      const fs::path final_path = fs::path(folder_) / file;
      std::vector<uchar> png;
      if (!cv::imencode(".png", job.image, png, png_flags_)) throw InputError("cannot encode " + final_path.string());
      std::FILE* f = std::fopen(final_path.c_str(), "wb");
      if (!f) throw InputError("cannot open " + final_path.string() + " for writing");
      const bool ok = std::fwrite(png.data(), 1, png.size(), f) == png.size();
      if (std::fclose(f) != 0 || !ok) throw InputError("cannot write " + final_path.string());
    }
    rows += FormatRow(job, file);
  }
  if (raw_) raw_->Flush();
  // then their rows, flushed
  if (std::fputs(rows.c_str(), csv_) < 0 || std::fflush(csv_) != 0) {
    throw InputError("cannot append to " + (fs::path(folder_) / kFramesCsv).string());
  }
  written_ += static_cast<std::int64_t>(jobs.size());
}

void DatasetWriter::WorkerLoop() {
  std::deque<Job> batch;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      worker_idle_ = true;
      if (flush_now_ && queue_.empty()) {
        // finished: no frame will come, sleep until the destructor
        cv_.wait(lock, [&] { return stop_; });
      } else {
        // a full batch, Finish(), the destructor, or 20 ms without either
        cv_.wait_for(lock, std::chrono::milliseconds(20),
                     [&] { return stop_ || flush_now_ || queue_.size() >= BatchFrames(); });
      }
      worker_idle_ = false;
      if (queue_.empty()) {
        if (stop_) return;
        continue;
      }
      batch.swap(queue_);
    }
    try {
      WriteJobs(batch);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      worker_error_ = std::current_exception();
      queue_.clear();
      pending_ = 0;
      cv_.notify_all();
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ -= batch.size();
      for (auto& job : batch) {
        if (spare_images_.size() < static_cast<std::size_t>(params_.queue_frames)) {
          spare_images_.push_back(std::move(job.image));
        }
      }
    }
    batch.clear();
    cv_.notify_all();  // room for Append, or Finish() may go on
  }
}

void DatasetWriter::RethrowWorkerError() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (worker_error_) std::rethrow_exception(worker_error_);
}

std::int64_t DatasetWriter::Finish(bool complete, const std::map<std::string, std::string>& provenance) {
  if (finished_) return written_;
  if (params_.background) {
    std::unique_lock<std::mutex> lock(mutex_);
    flush_now_ = true;
    cv_.notify_all();
    cv_.wait(lock, [&] { return pending_ == 0 || worker_error_; });
  }
  finished_ = true;
  RethrowWorkerError();
  if (raw_) raw_->Close();
  manifest_.frame_count = written_;
  manifest_.complete = complete;
  for (const auto& [key, value] : provenance) manifest_.provenance[key] = value;
  WriteFileAtomic((fs::path(folder_) / kManifestFile).string(), manifest_.ToYaml());
  return written_;
}

}  // namespace beamguide::data
