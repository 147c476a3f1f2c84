#include "beamguide/data/raw_frames.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <zlib.h>

#include <cerrno>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>

#include "beamguide/common/errors.h"
#include "beamguide/vision/camera_model.h"

namespace beamguide::data {

namespace {

constexpr char kMagicV1[8] = {'B', 'G', 'R', 'A', 'W', 'F', 'R', '1'};
constexpr char kMagicV2[8] = {'B', 'G', 'R', 'A', 'W', 'F', 'R', '2'};
constexpr std::int64_t kChecksumBytes = 4;
constexpr bool kBigEndianHost = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

void PutU32(unsigned char* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}
std::uint32_t GetU32(const unsigned char* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}

// swaps the bytes of every 16-bit pixel in place (only on a big-endian host)
void SwapPixels16(unsigned char* p, std::size_t bytes) {
  for (std::size_t i = 0; i + 1 < bytes; i += 2) std::swap(p[i], p[i + 1]);
}

// zlib's CRC-32, fed in pieces below 4 GiB (its length is a uInt)
std::uint32_t Crc32(std::uint32_t crc, const unsigned char* p, std::size_t bytes) {
  while (bytes > 0) {
    const uInt n = static_cast<uInt>(std::min<std::size_t>(bytes, 1u << 30));
    crc = static_cast<std::uint32_t>(crc32(crc, p, n));
    p += n;
    bytes -= n;
  }
  return crc;
}

}  // namespace

// ---------------------------------------------------------------------------
RawFrameWriter::RawFrameWriter(std::string path, int width_px, int height_px, int bit_depth, int version)
    : path_(std::move(path)),
      width_px_(width_px),
      height_px_(height_px),
      bytes_per_px_(RawBytesPerPixel(bit_depth)),
      checksums_(version == 2) {
  if (version != 1 && version != 2) {
    throw ConfigError(path_ + ": raw container version " + std::to_string(version) + " (this build writes 1 or 2)");
  }
  if (!vision::ImageSizeIsSupported(width_px, height_px) || bit_depth < 1 || bit_depth > 16) {
    throw ConfigError(path_ + ": raw frames need a supported size (1x1 to " + std::to_string(vision::kMaxImagePixels) +
                      " pixels) and bit_depth 1..16");
  }
  file_ = std::fopen(path_.c_str(), "wb");
  if (!file_) throw InputError("cannot open " + path_ + " for writing: " + std::strerror(errno));
  buffer_.resize(1 << 20);
  std::setvbuf(file_, buffer_.data(), _IOFBF, buffer_.size());
  unsigned char header[kRawHeaderBytes] = {};
  std::memcpy(header, checksums_ ? kMagicV2 : kMagicV1, sizeof(kMagicV1));
  PutU32(header + 8, static_cast<std::uint32_t>(width_px));
  PutU32(header + 12, static_cast<std::uint32_t>(height_px));
  PutU32(header + 16, static_cast<std::uint32_t>(bytes_per_px_));
  PutU32(header + 20, static_cast<std::uint32_t>(bit_depth));
  if (checksums_) PutU32(header + 24, static_cast<std::uint32_t>(kChecksumBytes));
  if (std::fwrite(header, 1, sizeof(header), file_) != sizeof(header) || std::fflush(file_) != 0) {
    throw InputError("cannot write " + path_);
  }
}

RawFrameWriter::~RawFrameWriter() {
  if (file_) std::fclose(file_);
}

std::int64_t RawFrameWriter::Append(const cv::Mat& image) {
  if (!file_) throw InputError(path_ + ": append after close");
  const int want = bytes_per_px_ == 2 ? CV_16UC1 : CV_8UC1;
  if (image.type() != want || image.cols != width_px_ || image.rows != height_px_) {
    throw InputError(path_ + ": frame " + std::to_string(frames_) + " does not match the container's size or type");
  }
  const std::size_t row_bytes = static_cast<std::size_t>(width_px_) * static_cast<std::size_t>(bytes_per_px_);
  bool ok = true;
  std::uint32_t crc = static_cast<std::uint32_t>(crc32(0L, Z_NULL, 0));
  if (image.isContinuous() && !(kBigEndianHost && bytes_per_px_ == 2)) {
    const std::size_t bytes = row_bytes * static_cast<std::size_t>(height_px_);
    ok = std::fwrite(image.data, 1, bytes, file_) == bytes;
    if (checksums_) crc = Crc32(crc, image.data, bytes);
  } else {
    scratch_.resize(row_bytes);
    for (int r = 0; r < height_px_ && ok; ++r) {
      std::memcpy(scratch_.data(), image.ptr(r), row_bytes);
      if (kBigEndianHost && bytes_per_px_ == 2) SwapPixels16(scratch_.data(), row_bytes);
      ok = std::fwrite(scratch_.data(), 1, row_bytes, file_) == row_bytes;
      if (checksums_) crc = Crc32(crc, scratch_.data(), row_bytes);  // of the bytes as stored
    }
  }
  if (ok && checksums_) {
    unsigned char trailer[kChecksumBytes];
    PutU32(trailer, crc);
    ok = std::fwrite(trailer, 1, sizeof(trailer), file_) == sizeof(trailer);
  }
  if (!ok) throw InputError("cannot write frame " + std::to_string(frames_) + " to " + path_ + ": " + std::strerror(errno));
  return frames_++;
}

void RawFrameWriter::Flush() {
  if (file_ && std::fflush(file_) != 0) throw InputError("cannot write " + path_ + ": " + std::strerror(errno));
}

void RawFrameWriter::Close() {
  if (!file_) return;
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok) throw InputError("cannot close " + path_);
}

// ---------------------------------------------------------------------------
RawFrameReader::RawFrameReader(std::string path, int width_px, int height_px, int bit_depth)
    : path_(std::move(path)),
      width_px_(width_px),
      height_px_(height_px),
      bit_depth_(bit_depth),
      bytes_per_px_(RawBytesPerPixel(bit_depth)),
      frame_bytes_(static_cast<std::int64_t>(width_px) * height_px * bytes_per_px_) {
  // ints below 2^31: the product above fits in 64 bits; a zero size would divide by zero below
  if (!vision::ImageSizeIsSupported(width_px, height_px) || bit_depth < 1 || bit_depth > 16) {
    throw InputError(path_ + ": raw frames need a supported size (1x1 to " + std::to_string(vision::kMaxImagePixels) +
                     " pixels) and bit_depth 1..16");
  }
  fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw InputError(path_ + ": cannot open the raw frame container: " + std::strerror(errno));
  unsigned char header[kRawHeaderBytes];
  if (::pread(fd_, header, sizeof(header), 0) != static_cast<ssize_t>(sizeof(header))) {
    throw InputError(path_ + ": shorter than its 32-byte header (not a raw frame container)");
  }
  if (std::memcmp(header, kMagicV2, sizeof(kMagicV2)) == 0) {
    version_ = 2;
    trailer_bytes_ = GetU32(header + 24);
    if (trailer_bytes_ != kChecksumBytes) {
      throw InputError(path_ + ": version 2 header says " + std::to_string(trailer_bytes_) +
                       " bytes after each frame, not the 4 of its CRC-32");
    }
  } else if (std::memcmp(header, kMagicV1, sizeof(kMagicV1)) != 0) {
    const bool ours = std::memcmp(header, kMagicV1, 7) == 0;
    throw InputError(path_ + (ours ? ": a raw frame container of a version this build does not read (magic " +
                                         std::string(reinterpret_cast<const char*>(header), 8) + "; it reads 1 and 2)"
                                   : std::string(": not a raw frame container (bad magic)")));
  }
  const std::uint32_t w = GetU32(header + 8), h = GetU32(header + 12), bpp = GetU32(header + 16),
                      depth = GetU32(header + 20);
  if (static_cast<int>(w) != width_px_ || static_cast<int>(h) != height_px_ ||
      static_cast<int>(bpp) != bytes_per_px_ || static_cast<int>(depth) != bit_depth_) {
    throw InputError(path_ + ": header says " + std::to_string(w) + "x" + std::to_string(h) + ", " +
                     std::to_string(bpp) + " bytes per pixel, bit depth " + std::to_string(depth) +
                     "; the manifest says " + std::to_string(width_px_) + "x" + std::to_string(height_px_) +
                     ", bit depth " + std::to_string(bit_depth_));
  }
}

RawFrameReader::~RawFrameReader() {
  if (fd_ >= 0) ::close(fd_);
}

std::int64_t RawFrameReader::whole_frames() const {
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || st.st_size < kRawHeaderBytes) return 0;
  return (static_cast<std::int64_t>(st.st_size) - kRawHeaderBytes) / (frame_bytes_ + trailer_bytes_);
}

bool RawFrameReader::Read(std::int64_t slot, cv::Mat& image, std::string& reason) const {
  if (slot < 0) {
    reason = "frame " + std::to_string(slot) + " is negative";
    return false;
  }
  // a slot beyond any file this system can hold: slot * frame_bytes would overflow
  const std::int64_t stride = frame_bytes_ + trailer_bytes_;
  if (slot > (std::numeric_limits<std::int64_t>::max() - kRawHeaderBytes) / stride - 1) {
    reason = "frame " + std::to_string(slot) + " is past the end: the file holds " + std::to_string(whole_frames()) +
             " whole frames";
    return false;
  }
  image.create(height_px_, width_px_, bytes_per_px_ == 2 ? CV_16UC1 : CV_8UC1);
  const std::int64_t offset = kRawHeaderBytes + slot * stride;
  auto read_at = [this](unsigned char* into, std::int64_t bytes, std::int64_t at) {
    std::int64_t done = 0;
    while (done < bytes) {
      const ssize_t n = ::pread(fd_, into + done, static_cast<std::size_t>(bytes - done), at + done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      done += n;
    }
    return done;
  };
  std::int64_t done = read_at(image.data, frame_bytes_, offset);
  unsigned char trailer[kChecksumBytes] = {};
  if (done == frame_bytes_ && trailer_bytes_ > 0) {
    done += read_at(trailer, kChecksumBytes, offset + frame_bytes_);
  }
  if (done != frame_bytes_ + trailer_bytes_) {
    const std::int64_t have = whole_frames();
    reason = "frame " + std::to_string(slot) + (done > 0 ? " is cut short (a torn write)" : " is past the end") +
             ": the file holds " + std::to_string(have) + " whole frames (truncated?)";
    image.release();
    return false;
  }
  if (trailer_bytes_ > 0) {
    const std::uint32_t stored = GetU32(trailer);
    const std::uint32_t computed =
        Crc32(static_cast<std::uint32_t>(crc32(0L, Z_NULL, 0)), image.data, static_cast<std::size_t>(frame_bytes_));
    if (stored != computed) {
      char hex[64];
      std::snprintf(hex, sizeof hex, "stored CRC-32 %08x, its bytes give %08x", stored, computed);
      reason = "frame " + std::to_string(slot) + " is damaged: " + hex +
               " (its bytes changed after they were written: a flipped bit, a bad disk or copy)";
      image.release();
      return false;
    }
  }
  if (kBigEndianHost && bytes_per_px_ == 2) SwapPixels16(image.data, static_cast<std::size_t>(frame_bytes_));
  return true;
}

}  // namespace beamguide::data
