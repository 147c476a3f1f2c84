#include "beamguide/data/frame_source.h"

#include <fnmatch.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "beamguide/common/errors.h"
#include "beamguide/data/csv.h"
#include "beamguide/data/library_messages.h"
#include "beamguide/data/png_file.h"
#include "beamguide/data/raw_frames.h"

namespace beamguide::data {

namespace fs = std::filesystem;

void FrameSource::Warn(const std::string& message) const {
  if (options_.warn) {
    options_.warn(message);
  } else {
    std::cerr << "beamguide: warning: " << message << "\n";
  }
}

void FrameSource::Bad(const std::string& message) {
  if (!options_.skip_bad_frames) throw InputError(message);
  ++skipped_;
  Warn(message + " (skipped)");
}

namespace {

// A pixel above what bit_depth can hold means the manifest or the frame is
// wrong: "" when every pixel fits, else what is wrong.
std::string PixelsAboveBitDepth(const cv::Mat& img, int bit_depth) {
  const int container_bits = img.depth() == CV_16U ? 16 : 8;
  if (bit_depth >= container_bits) return "";
  double max_value = 0.0;
  cv::minMaxLoc(img, nullptr, &max_value);
  const double limit = std::ldexp(1.0, bit_depth) - 1.0;
  if (max_value <= limit) return "";
  return "pixel value " + std::to_string(static_cast<long long>(max_value)) + " is above the " +
         std::to_string(static_cast<long long>(limit)) + " that bit_depth " + std::to_string(bit_depth) + " can hold";
}

}  // namespace

bool IsImageFileName(const std::string& name) {
  std::string ext = fs::path(name).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".bmp" || ext == ".pgm";
}

bool NaturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i]));
    const bool db = std::isdigit(static_cast<unsigned char>(b[j]));
    if (da && db) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      // compare the digit runs as numbers: strip leading zeros, then length, then text
      std::size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  if (a.size() - i != b.size() - j) return a.size() - i < b.size() - j;
  return a < b;
}

namespace {

std::string SizeText(long long w, long long h) { return std::to_string(w) + "x" + std::to_string(h); }

// A made-up manifest for sources without one: size and depth of the first frame.
DatasetManifest ManifestFor(const cv::Mat& first) {
  DatasetManifest m;
  m.width_px = first.cols;
  m.height_px = first.rows;
  m.bit_depth = first.depth() == CV_16U ? 16 : 8;
  m.camera.width_px = first.cols;
  m.camera.height_px = first.rows;
  m.has_truth = false;
  m.complete = true;
  return m;
}

std::string SupportedSizeText() {
  return std::to_string(vision::kMaxImageSidePx) + " px a side and " + std::to_string(vision::kMaxImagePixels) +
         " pixels";
}

// A file's first bytes, read once for every check on them below.
struct FileHead {
  unsigned char b[24] = {0};
  std::size_t n = 0;  // bytes read (fewer in a short file)
};

// false (with errno set) if the file cannot be opened
bool ReadHead(const std::string& path, FileHead& head) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  head.n = std::fread(head.b, 1, sizeof(head.b), f);
  std::fclose(f);
  return true;
}

bool IsPng(const FileHead& h) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return h.n >= 8 && std::memcmp(h.b, kSignature, 8) == 0;
}

// The size a PNG file's header claims, from its first 24 bytes; false if it is not a PNG.
bool PngHeaderSize(const FileHead& h, std::uint32_t& w, std::uint32_t& height) {
  if (h.n < 24 || !IsPng(h) || std::memcmp(h.b + 12, "IHDR", 4) != 0) return false;
  auto be32 = [&](int at) {
    return static_cast<std::uint32_t>(h.b[at]) << 24 | static_cast<std::uint32_t>(h.b[at + 1]) << 16 |
           static_cast<std::uint32_t>(h.b[at + 2]) << 8 | static_cast<std::uint32_t>(h.b[at + 3]);
  };
  w = be32(16);
  height = be32(20);
  return true;
}

enum class ImageFormat { kNone, kPng, kTiff, kBmp, kPnm, kJpeg };

// The format a file's first bytes announce, of those we read. cv::imread picks its
// decoder by content, not by name, so without this check a file named .tif could
// reach any decoder this OpenCV has (a DICOM header reaches GDCM, which aborts on a
// malformed one); the decoders we do not read through are not called at all.
ImageFormat ImageFormatOf(const FileHead& h) {
  const unsigned char* b = h.b;
  if (IsPng(h)) return ImageFormat::kPng;
  if (h.n >= 4 && ((b[0] == 'I' && b[1] == 'I' && (b[2] == 42 || b[2] == 43) && b[3] == 0) ||
                   (b[0] == 'M' && b[1] == 'M' && b[2] == 0 && (b[3] == 42 || b[3] == 43)))) {
    return ImageFormat::kTiff;  // classic (42) or BigTIFF (43), either byte order
  }
  if (h.n >= 2 && b[0] == 'B' && b[1] == 'M') return ImageFormat::kBmp;
  // as OpenCV's PNM reader: white space after the magic, else it passes the file on
  if (h.n >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' && std::isspace(b[2])) return ImageFormat::kPnm;
  if (h.n >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return ImageFormat::kJpeg;
  return ImageFormat::kNone;
}

// Decodes an image file as stored; an empty Mat and `reason` if it cannot or
// if it is larger than any frame we read. A PNG's size is checked in its header
// before decoding (its pixels could be gigabytes), and PNG goes through our libpng
// reader, which keeps libpng's messages; OpenCV refuses other huge files by throwing.
cv::Mat ReadImage(const std::string& path, std::string& reason) {
  // a file that cannot be opened (permissions, a folder) is not a corrupt image
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    reason = "is a folder, not an image file";
    return {};
  }
  FileHead head;
  if (!ReadHead(path, head)) {
    reason = std::string("cannot open the file (") + std::strerror(errno) + ")";
    return {};
  }
  std::uint32_t w = 0, h = 0;
  if (PngHeaderSize(head, w, h) && !vision::ImageSizeIsSupported(w, h)) {
    reason = "the PNG header claims " + SizeText(static_cast<long long>(w), static_cast<long long>(h)) +
             " pixels, beyond the supported " + SupportedSizeText();
    return {};
  }
  const ImageFormat format = ImageFormatOf(head);
  if (format == ImageFormat::kPng) return DecodePngFile(path, reason);  // refuses what ImageSizeIsSupported refuses
  if (format == ImageFormat::kNone) {
    reason = "not a PNG, TIFF, BMP, PGM/PPM or JPEG file (its first bytes are none of theirs)";
    return {};
  }
  cv::Mat img;
  LibraryMessageCapture messages;  // OpenCV prints what a bad file does; we say it once
  try {
    img = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    reason = "cannot decode the image (" + ShortenOpenCvMessage(e.what()) + ")";
    return {};
  }
  if (img.empty()) {
    const std::string said = messages.Summary();
    reason = "cannot decode the image (" + (said.empty() ? std::string("corrupt or not an image") : said) + ")";
  } else if (!vision::ImageSizeIsSupported(img.cols, img.rows)) {
    reason = "image is " + SizeText(img.cols, img.rows) + ", beyond the supported " + SupportedSizeText();
    img.release();
  }
  return img;
}

// Converts a decoded image to one grey channel of 8 or 16 bits; empty Mat + reason if it cannot.
cv::Mat ToGrey(const cv::Mat& img, std::string& reason) {
  if (img.depth() != CV_8U && img.depth() != CV_16U) {
    reason = "pixel type is neither 8- nor 16-bit unsigned";
    return {};
  }
  if (img.channels() == 1) return img;
  cv::Mat grey;
  if (img.channels() == 3) {
    cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  } else if (img.channels() == 4) {
    cv::cvtColor(img, grey, cv::COLOR_BGRA2GRAY);
  } else {
    reason = std::to_string(img.channels()) + " channels";
    return {};
  }
  return grey;
}

// ---------------------------------------------------------------------------
// our datasets
class DatasetSource final : public FrameSource {
 public:
  DatasetSource(const fs::path& folder, const std::string& path, const ReadOptions& options) : folder_(folder) {
    options_ = options;
    info_.kind = "dataset";
    info_.path = path;
    const fs::path manifest_path = folder_ / kManifestFile;
    manifest_name_ = manifest_path.string();
    std::ifstream mf(manifest_path, std::ios::binary);
    if (!mf) throw InputError(manifest_name_ + ": cannot read");
    std::stringstream text;
    text << mf.rdbuf();
    info_.manifest = DatasetManifest::FromYaml(text.str(), manifest_name_);
    const DatasetManifest& m = info_.manifest;
    info_.frames = m.complete ? m.frame_count : -1;

    csv_name_ = (folder_ / kFramesCsv).string();
    csv_.open(folder_ / kFramesCsv, std::ios::binary);
    if (!csv_) throw InputError(csv_name_ + ": missing or unreadable");
    std::string header;
    if (!std::getline(csv_, header)) throw InputError(csv_name_ + " line 1: no header");
    line_ = 1;
    std::vector<std::string> expected = CoreColumns();
    expected.insert(expected.end(), m.extra_columns.begin(), m.extra_columns.end());
    std::vector<std::string> got;
    if (!SplitCsvLine(StripCr(header), got) || got != expected) {
      std::string want;
      for (const auto& c : expected) want += (want.empty() ? "" : ",") + c;
      throw InputError(csv_name_ + " line 1: header does not match the manifest; expected '" + want + "'");
    }
    columns_ = expected.size();
    std::error_code ec;
    canonical_folder_ = fs::weakly_canonical(folder_, ec);
    if (!m.complete) {
      Warn(manifest_name_ + ": the dataset is incomplete (its writer did not finish); reading the rows present");
    }
  }

  bool Next(FrameRecord& out) override {
    const DatasetManifest& m = info_.manifest;
    for (;;) {
      std::string line;
      if (!std::getline(csv_, line)) {
        CheckCount();
        return false;
      }
      ++line_;
      const bool cut = csv_.eof();  // the last line had no line break
      line = StripCr(line);
      const std::string where = csv_name_ + " line " + std::to_string(line_);
      if (cut && !m.complete) {
        // the row a crash interrupted: never a whole frame
        if (!line.empty()) Warn(where + ": row cut short by an unfinished write (dropped)");
        CheckCount();
        return false;
      }
      ++rows_;
      if (line.empty()) {
        Bad(where + ": empty row");
        continue;
      }
      if (ParseRow(line, where, out)) return true;
    }
  }

 private:
  static std::string StripCr(std::string s) {
    if (!s.empty() && s.back() == '\r') s.pop_back();
    return s;
  }

  void CheckCount() {
    if (checked_) return;
    checked_ = true;
    const DatasetManifest& m = info_.manifest;
    if (m.complete && rows_ != m.frame_count) {
      Bad(manifest_name_ + ": frame_count is " + std::to_string(m.frame_count) + " but " + csv_name_ + " has " +
          std::to_string(rows_) + " rows");
    }
  }

  bool ParseRow(const std::string& line, const std::string& where, FrameRecord& out) {
    const DatasetManifest& m = info_.manifest;
    std::vector<std::string> cells;
    if (!SplitCsvLine(line, cells)) {
      Bad(where + ": a quoted cell is not closed, or its closing quote is not followed by a comma");
      return false;
    }
    if (cells.size() != columns_) {
      Bad(where + ": expected " + std::to_string(columns_) + " cells, found " + std::to_string(cells.size()));
      return false;
    }
    FrameRecord rec;
    rec.line = line_;
    auto bad_cell = [&](std::size_t i) {
      Bad(where + ": column '" + CoreColumns()[i] + "' cannot be read (" + QuoteInput(cells[i]) + ")");
      return false;
    };
    // time and truth are measured quantities: nan or inf would poison every statistic
    auto read_finite = [&](std::size_t i, double& value) {
      if (!ParseDouble(cells[i], value)) return bad_cell(i);
      if (std::isfinite(value)) return true;
      Bad(where + ": column '" + CoreColumns()[i] + "' is not a finite number (" + QuoteInput(cells[i]) + ")");
      return false;
    };
    if (!ParseInt64(cells[0], rec.frame.index)) return bad_cell(0);
    if (!read_finite(1, rec.frame.time_s)) return false;
    rec.file = cells[2];
    rec.condition = cells[3];
    if (!rec.condition.empty() && !m.FindCondition(rec.condition)) {
      Bad(where + ": condition '" + rec.condition + "' is not in the manifest");
      return false;
    }
    if (m.has_truth) {
      vision::SpotTruth& t = rec.truth;
      if (!ParseFlag(cells[4], t.beam_on)) return bad_cell(4);
      if (!ParseFlag(cells[5], t.on_active_area)) return bad_cell(5);
      double* fields[] = {&t.u_px, &t.v_px, &t.x_m, &t.y_m, &t.signal_e, &t.sigma_u_px, &t.sigma_v_px, &t.incidence_rad};
      for (std::size_t k = 0; k < 8; ++k) {
        if (!read_finite(6 + k, *fields[k])) return false;
      }
      rec.has_truth = true;
    }
    rec.extras.assign(cells.begin() + static_cast<std::ptrdiff_t>(CoreColumns().size()), cells.end());

    // the pixels, from a PNG file or a slot of the raw container
    const bool ok = m.frame_storage == FrameStorage::kRaw ? LoadRaw(rec, where) : LoadPng(rec, where);
    if (!ok) return false;
    rec.frame.bit_depth = m.bit_depth;
    out = std::move(rec);
    return true;
  }

  // `rel` (a frames.csv file cell) as a path inside the dataset folder; false
  // (after Bad) if it is empty, absolute, has "..", or is a symlink leading out
  bool Inside(const std::string& rel_text, const std::string& where, fs::path& full) {
    const fs::path rel(rel_text);
    bool escapes = rel_text.empty() || rel.is_absolute() || rel.has_root_name();
    for (const auto& part : rel) escapes = escapes || part == "..";
    full = folder_ / rel;
    std::error_code ec;
    if (!escapes && fs::exists(full, ec)) {
      const fs::path canon = fs::weakly_canonical(full, ec);
      const auto mismatch = std::mismatch(canonical_folder_.begin(), canonical_folder_.end(), canon.begin(), canon.end());
      escapes = mismatch.first != canonical_folder_.end();
    }
    if (escapes) {
      Bad(where + ": file '" + rel_text + "' points outside the dataset folder");
      return false;
    }
    if (!fs::is_regular_file(full, ec)) {
      Bad(where + ": frame file " + full.string() + " is missing");
      return false;
    }
    return true;
  }

  bool LoadPng(FrameRecord& rec, const std::string& where) {
    const DatasetManifest& m = info_.manifest;
    fs::path full;
    if (!Inside(rec.file, where, full)) return false;
    std::string reason;
    const cv::Mat img = ReadImage(full.string(), reason);
    const std::string fwhere = full.string() + " (" + where + ")";
    if (img.empty()) {
      Bad(fwhere + ": " + reason);
      return false;
    }
    if (img.channels() != 1) {
      Bad(fwhere + ": image has " + std::to_string(img.channels()) + " channels, expected 1");
      return false;
    }
    const int want_depth = m.bit_depth > 8 ? CV_16U : CV_8U;
    if (img.depth() != want_depth) {
      Bad(fwhere + ": pixel type does not match bit_depth " + std::to_string(m.bit_depth));
      return false;
    }
    if (img.cols != m.width_px || img.rows != m.height_px) {
      Bad(fwhere + ": image is " + SizeText(img.cols, img.rows) + ", the manifest says " +
          SizeText(m.width_px, m.height_px));
      return false;
    }
    if (const std::string why = PixelsAboveBitDepth(img, m.bit_depth); !why.empty()) {
      Bad(fwhere + ": " + why);
      return false;
    }
    rec.frame.image = img;
    return true;
  }

  // "frames.raw#17": slot 17 of the container frames.raw
  bool LoadRaw(FrameRecord& rec, const std::string& where) {
    const DatasetManifest& m = info_.manifest;
    const std::size_t hash = rec.file.rfind('#');
    std::int64_t slot = -1;
    if (hash == std::string::npos || !ParseInt64(rec.file.substr(hash + 1), slot) || slot < 0) {
      Bad(where + ": file '" + rec.file + "' does not name a frame of a raw container ('" + kRawFramesFile +
          "#N', N >= 0)");
      return false;
    }
    const std::string container = rec.file.substr(0, hash);
    auto it = raw_.find(container);
    if (it == raw_.end()) {  // checked and opened once per container
      fs::path full;
      if (!Inside(container, where, full)) return false;
      try {
        it = raw_.emplace(container, std::make_unique<RawFrameReader>(full.string(), m.width_px, m.height_px,
                                                                       m.bit_depth)).first;
      } catch (const InputError& e) {
        Bad(std::string(e.what()) + " (" + where + ")");
        return false;
      }
    }
    std::string reason;
    if (!it->second->Read(slot, rec.frame.image, reason)) {
      Bad(it->second->path() + " (" + where + "): " + reason);
      return false;
    }
    if (const std::string why = PixelsAboveBitDepth(rec.frame.image, m.bit_depth); !why.empty()) {
      Bad(it->second->path() + " (" + where + "): " + why);
      return false;
    }
    return true;
  }

  fs::path folder_;
  fs::path canonical_folder_;
  std::string manifest_name_;
  std::string csv_name_;
  std::ifstream csv_;
  std::size_t columns_ = 0;
  std::int64_t line_ = 0;
  std::int64_t rows_ = 0;
  bool checked_ = false;
  std::map<std::string, std::unique_ptr<RawFrameReader>> raw_;  // open containers by file cell
};

// ---------------------------------------------------------------------------
// a list of image files (folder, glob or one file)
class ImageListSource final : public FrameSource {
 public:
  ImageListSource(std::vector<fs::path> files, const std::string& path, const ReadOptions& options)
      : files_(std::move(files)) {
    options_ = options;
    info_.kind = "images";
    info_.path = path;
    info_.frames = static_cast<std::int64_t>(files_.size());
    // the first readable frame fixes the size
    while (next_ < files_.size()) {
      if (Load(next_, first_)) break;
      ++next_;
    }
    if (first_.frame.image.empty()) throw InputError(path + ": no readable image");
    info_.manifest = ManifestFor(first_.frame.image);
    info_.manifest.frame_count = info_.frames;
    have_first_ = true;
    sized_ = true;
  }

  bool Next(FrameRecord& out) override {
    if (have_first_) {
      have_first_ = false;
      ++next_;
      out = std::move(first_);
      return true;
    }
    while (next_ < files_.size()) {
      const std::size_t i = next_++;
      if (Load(i, out)) return true;
    }
    return false;
  }

 private:
  bool Load(std::size_t i, FrameRecord& out) {
    const std::string name = files_[i].string();
    std::string reason;
    const cv::Mat raw = ReadImage(name, reason);
    if (raw.empty()) {
      Bad(name + ": " + reason);
      return false;
    }
    cv::Mat img = ToGrey(raw, reason);
    if (img.empty()) {
      Bad(name + ": unsupported image (" + reason + ")");
      return false;
    }
    if (raw.channels() != 1 && !warned_colour_) {
      warned_colour_ = true;
      Warn(name + ": colour image converted to grey (and any further ones)");
    }
    if (sized_) {
      const DatasetManifest& m = info_.manifest;
      if (img.cols != m.width_px || img.rows != m.height_px) {
        Bad(name + ": image is " + SizeText(img.cols, img.rows) + ", the first frame was " +
            SizeText(m.width_px, m.height_px));
        return false;
      }
      if ((img.depth() == CV_16U) != (m.bit_depth == 16)) {
        Bad(name + ": bit depth differs from the first frame");
        return false;
      }
    }
    FrameRecord rec;
    rec.frame.image = img;
    rec.frame.index = static_cast<std::int64_t>(i);
    rec.frame.time_s = 0.0;
    rec.frame.bit_depth = img.depth() == CV_16U ? 16 : 8;
    rec.file = name;
    out = std::move(rec);
    return true;
  }

  std::vector<fs::path> files_;
  std::size_t next_ = 0;
  FrameRecord first_;
  bool have_first_ = false;
  bool sized_ = false;
  bool warned_colour_ = false;
};

// ---------------------------------------------------------------------------
// a video file
class VideoSource final : public FrameSource {
 public:
  VideoSource(const std::string& path, const ReadOptions& options) {
    options_ = options;
    std::string said;
    {
      LibraryMessageCapture messages;  // what FFmpeg says about a bad file goes into our error
      // FFmpeg when this OpenCV has it (the other backends print noise on bad files)
      if (cv::videoio_registry::hasBackend(cv::CAP_FFMPEG)) {
        capture_.open(path, cv::CAP_FFMPEG);
      } else {
        capture_.open(path, cv::CAP_ANY);
      }
      said = messages.Summary();
    }
    info_.kind = "video";
    info_.path = path;
    if (!capture_.isOpened()) {
      throw InputError(path + ": cannot open as a video (nor is it an image or dataset)" +
                       (said.empty() ? "" : ": " + said));
    }
    const double count = capture_.get(cv::CAP_PROP_FRAME_COUNT);
    info_.frames = count > 0 ? static_cast<std::int64_t>(count) : -1;
    if (!Read(first_)) throw InputError(path + ": the video has no readable frame");
    info_.manifest = ManifestFor(first_.frame.image);
    info_.manifest.frame_count = info_.frames;
    have_first_ = true;
  }

  bool Next(FrameRecord& out) override {
    if (have_first_) {
      have_first_ = false;
      out = std::move(first_);
      return true;
    }
    while (Read(out)) {
      const DatasetManifest& m = info_.manifest;
      if (out.frame.image.cols == m.width_px && out.frame.image.rows == m.height_px) return true;
      Bad(out.file + ": frame is " + SizeText(out.frame.image.cols, out.frame.image.rows) +
          ", the first frame was " + SizeText(m.width_px, m.height_px));
    }
    return false;
  }

 private:
  bool Read(FrameRecord& out) {
    for (;;) {
      cv::Mat raw;
      std::string said;
      bool read = false;
      {
        LibraryMessageCapture messages;
        read = capture_.read(raw) && !raw.empty();
        said = messages.Summary();
      }
      if (!read) {
        // the end, or a video cut short: then what the decoder said is the reason
        if (!said.empty()) Warn(info_.path + ": no frame after frame " + std::to_string(index_ - 1) + ": " + said);
        return false;
      }
      const std::int64_t index = index_++;
      // FFmpeg conceals a damaged frame and says so: the frame is still read
      if (!said.empty()) Warn(info_.path + " frame " + std::to_string(index) + ": the decoder reported: " + said);
      const double time_s = TimeOfFrameRead(index);
      std::string reason;
      cv::Mat img = ToGrey(raw, reason);
      const std::string name = info_.path + " frame " + std::to_string(index);
      if (img.empty()) {
        Bad(name + ": unsupported pixels (" + reason + ")");
        continue;
      }
      if (!vision::ImageSizeIsSupported(img.cols, img.rows)) {
        Bad(name + ": frame is " + SizeText(img.cols, img.rows) + ", beyond the supported " + SupportedSizeText());
        continue;
      }
      FrameRecord rec;
      rec.frame.image = img.isContinuous() ? img : img.clone();
      rec.frame.index = index;
      rec.frame.time_s = time_s;
      rec.frame.bit_depth = img.depth() == CV_16U ? 16 : 8;
      rec.file = name;
      out = std::move(rec);
      return true;
    }
  }

  // The decoder's timestamp of the frame just read (asked after read(): before
  // it, the position is that of the previous frame); index / fps when the
  // decoder gives none or one that does not increase.
  double TimeOfFrameRead(std::int64_t index) {
    const double t_s = capture_.get(cv::CAP_PROP_POS_MSEC) / 1000.0;
    const bool usable = std::isfinite(t_s) && t_s >= 0.0 && (index == 0 || t_s > last_time_s_);
    const double fps = capture_.get(cv::CAP_PROP_FPS);
    double time_s = t_s;
    if (!usable) time_s = std::isfinite(fps) && fps > 0.0 ? static_cast<double>(index) / fps : 0.0;
    last_time_s_ = time_s;
    return time_s;
  }

  cv::VideoCapture capture_;
  std::int64_t index_ = 0;
  double last_time_s_ = 0.0;
  FrameRecord first_;
  bool have_first_ = false;
};

std::vector<fs::path> SortedImages(const fs::path& dir, const std::string& pattern) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file(ec)) continue;
    const std::string name = entry.path().filename().string();
    if (pattern.empty() ? !IsImageFileName(name) : fnmatch(pattern.c_str(), name.c_str(), 0) != 0) continue;
    files.push_back(entry.path());
  }
  if (ec) throw InputError(dir.string() + ": cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    return NaturalLess(a.filename().string(), b.filename().string());
  });
  return files;
}

}  // namespace

std::unique_ptr<FrameSource> OpenFrameSource(const std::string& path, const ReadOptions& options) {
  RouteLibraryMessages();  // before a prefetch thread starts reading
  const fs::path p(path);
  std::error_code ec;
  const std::string last = p.filename().string();
  // a glob in the last component
  if (last.find_first_of("*?[") != std::string::npos && !fs::exists(p, ec)) {
    const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    if (!fs::is_directory(dir, ec)) throw InputError(path + ": folder " + dir.string() + " does not exist");
    auto files = SortedImages(dir, last);
    if (files.empty()) throw InputError(path + ": no file matches");
    return std::make_unique<ImageListSource>(std::move(files), path, options);
  }
  if (!fs::exists(p, ec)) throw InputError(path + ": no such file or folder");
  if (fs::is_directory(p, ec)) {
    if (fs::exists(p / kManifestFile, ec)) return std::make_unique<DatasetSource>(p, path, options);
    if (fs::exists(p / kFramesCsv, ec)) {
      throw InputError(path + ": has " + std::string(kFramesCsv) + " but no " + kManifestFile +
                       " (an unfinished or damaged dataset)");
    }
    auto files = SortedImages(p, "");
    if (files.empty()) throw InputError(path + ": holds no images (png, tif, tiff, bmp, pgm) and no manifest.yaml");
    return std::make_unique<ImageListSource>(std::move(files), path, options);
  }
  if (p.filename() == kManifestFile) {
    const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    return std::make_unique<DatasetSource>(dir, path, options);
  }
  if (IsImageFileName(last)) return std::make_unique<ImageListSource>(std::vector<fs::path>{p}, path, options);
  return std::make_unique<VideoSource>(path, options);
}

std::vector<FrameRecord> ReadAll(FrameSource& source) {
  std::vector<FrameRecord> all;
  if (source.info().frames > 0) all.reserve(static_cast<std::size_t>(source.info().frames));
  FrameRecord rec;
  while (source.Next(rec)) all.push_back(std::move(rec));
  return all;
}

}  // namespace beamguide::data
