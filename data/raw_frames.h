// The raw frame container of a dataset (data/FORMAT.md, "frames.raw"): one
// append-only binary file of fixed-size frames, so recording a frame costs a
// memcpy and a write instead of a PNG encode.
//
//   offset 0   32-byte header: magic "BGRAWFR2", then little-endian uint32
//              width_px, height_px, bytes_per_px (1 or 2), bit_depth,
//              trailer_bytes (4), and 4 zero bytes
//   offset 32  frame 0: height_px rows of width_px pixels, row-major, little-endian,
//              then its CRC-32 (zlib's, of the frame's bytes as stored; uint32)
//   ...        frame k at 32 + k * (F + 4), F = width_px * height_px * bytes_per_px
//
// Version 1 ("BGRAWFR1", trailer_bytes 0: frames back to back, no checksum) is
// still read, and written where the bytes must not change (a frozen
// benchmark). A frame whose checksum disagrees is reported by its number.
//
// A frames.csv row names a frame as "frames.raw#k". The writer appends frame
// k's bytes and flushes them before the row naming it is written, so a row
// never points past the data; a frame cut short by a crash is a torn tail
// that no row names (RawFrameReader::whole_frames() ignores it).
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace beamguide::data {

inline constexpr const char* kRawFramesFile = "frames.raw";
inline constexpr std::int64_t kRawHeaderBytes = 32;
inline constexpr int kRawContainerVersion = 2;  // what RawFrameWriter writes by default

// Bytes per pixel of frames with `bit_depth` significant bits: 1 up to 8, else 2.
inline int RawBytesPerPixel(int bit_depth) { return bit_depth > 8 ? 2 : 1; }

// Appends frames to a new container (truncating any old file at `path`).
class RawFrameWriter {
 public:
  // `version` 2 (a CRC-32 after each frame) or 1 (none; the old layout).
  RawFrameWriter(std::string path, int width_px, int height_px, int bit_depth, int version = kRawContainerVersion);
  ~RawFrameWriter();
  RawFrameWriter(const RawFrameWriter&) = delete;
  RawFrameWriter& operator=(const RawFrameWriter&) = delete;

  // Appends one CV_8UC1 / CV_16UC1 frame of the container's size (buffered,
  // 1 MiB); returns its slot. Throws InputError on a failed write.
  std::int64_t Append(const cv::Mat& image);
  // Hands every appended byte to the operating system: call it before writing
  // the frames.csv rows that name the frames.
  void Flush();
  // Closes the file (Append afterwards is an error). Throws InputError if closing fails.
  void Close();
  std::int64_t frames() const { return frames_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int width_px_, height_px_, bytes_per_px_;
  bool checksums_;
  std::FILE* file_ = nullptr;
  std::int64_t frames_ = 0;
  std::vector<unsigned char> scratch_;  // byte-swapped copy on a big-endian host
  std::vector<char> buffer_;            // stdio buffer: one write call per MiB
};

// Random access to the frames of a container, checked against the manifest.
class RawFrameReader {
 public:
  // Opens `path` and checks its header against the expected size and depth;
  // errors are InputError naming the file.
  RawFrameReader(std::string path, int width_px, int height_px, int bit_depth);
  ~RawFrameReader();
  RawFrameReader(const RawFrameReader&) = delete;
  RawFrameReader& operator=(const RawFrameReader&) = delete;

  // Frames wholly present in the file now (a torn last frame does not count).
  std::int64_t whole_frames() const;
  // Reads frame `slot` into a new image; false (and `reason`) if the slot is
  // negative, not wholly in the file, or (version 2) its checksum disagrees.
  bool Read(std::int64_t slot, cv::Mat& image, std::string& reason) const;
  const std::string& path() const { return path_; }
  int version() const { return version_; }

 private:
  std::string path_;
  int width_px_, height_px_, bit_depth_, bytes_per_px_;
  std::int64_t frame_bytes_;
  int version_ = 1;
  std::int64_t trailer_bytes_ = 0;  // after each frame: its CRC-32 in version 2
  int fd_ = -1;
};

}  // namespace beamguide::data
