// Our libpng reader gives what cv::imread(IMREAD_UNCHANGED) gives, bit for bit, over
// every PNG colour type, bit depth, interlacing and transparency; a damaged PNG or
// another bad image gets one error of ours that carries the library's reason, and the
// library prints nothing.
#include <gtest/gtest.h>

#include <png.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <iostream>
#include <thread>
#include <utility>
#include <random>
#include <string>
#include <vector>

#include "beamguide/common/errors.h"
#include "beamguide/data/frame_source.h"
#include "beamguide/data/library_messages.h"
#include "beamguide/data/png_file.h"
#include "tests/data/test_frames.h"

namespace beamguide::data {
namespace {

using testing::FreshDir;
using testing::ReadText;
using testing::WriteText;

struct PngVariant {
  const char* name;
  int color_type;
  int bit_depth;
  bool interlaced;
  bool transparency;
};

int SamplesPerPixel(int color_type) {
  switch (color_type) {
    case PNG_COLOR_TYPE_GRAY_ALPHA: return 2;
    case PNG_COLOR_TYPE_RGB: return 3;
    case PNG_COLOR_TYPE_RGB_ALPHA: return 4;
    default: return 1;  // grey, palette index
  }
}

// Writes a 37 x 23 PNG of random samples with libpng's own writer (a size that is not a
// multiple of 8, so packed rows end mid-byte).
void WritePng(const std::string& path, const PngVariant& v, unsigned seed) {
  constexpr int kW = 37, kH = 23;
  std::mt19937 rng(seed);
  const int bits_per_pixel = SamplesPerPixel(v.color_type) * v.bit_depth;
  const std::size_t row_bytes = (static_cast<std::size_t>(kW) * bits_per_pixel + 7) / 8;
  std::vector<std::vector<png_byte>> rows(kH, std::vector<png_byte>(row_bytes));
  const int max_index = (1 << std::min(v.bit_depth, 8)) - 1;
  for (auto& row : rows) {
    for (auto& b : row) b = static_cast<png_byte>(rng());
  }
  if (v.color_type == PNG_COLOR_TYPE_PALETTE && v.bit_depth == 8) {
    for (auto& row : rows) {
      for (auto& b : row) b = static_cast<png_byte>(b % 200);  // indices within the palette
    }
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_IHDR(png, info, kW, kH, v.bit_depth, v.color_type, v.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  std::vector<png_color> palette(200);
  std::vector<png_byte> alpha(200);
  if (v.color_type == PNG_COLOR_TYPE_PALETTE) {
    const int entries = std::min(200, max_index + 1);
    for (int i = 0; i < entries; ++i) {
      palette[i] = {static_cast<png_byte>(rng()), static_cast<png_byte>(rng()), static_cast<png_byte>(rng())};
      alpha[i] = static_cast<png_byte>(rng());
    }
    png_set_PLTE(png, info, palette.data(), entries);
    if (v.transparency) png_set_tRNS(png, info, alpha.data(), entries, nullptr);
  } else if (v.transparency) {
    png_color_16 key{};
    key.gray = key.red = static_cast<png_uint_16>(1 & max_index);
    png_set_tRNS(png, info, nullptr, 0, &key);
  }
  png_write_info(png, info);
  std::vector<png_bytep> pointers;
  for (auto& row : rows) pointers.push_back(row.data());
  png_write_image(png, pointers.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

TEST(PngFile, EveryLayoutDecodesAsOpenCvDecodesIt) {
  const PngVariant variants[] = {
      {"grey1", PNG_COLOR_TYPE_GRAY, 1, false, false},
      {"grey2", PNG_COLOR_TYPE_GRAY, 2, false, false},
      {"grey4", PNG_COLOR_TYPE_GRAY, 4, false, false},
      {"grey8", PNG_COLOR_TYPE_GRAY, 8, false, false},
      {"grey8_interlaced", PNG_COLOR_TYPE_GRAY, 8, true, false},
      {"grey8_trns", PNG_COLOR_TYPE_GRAY, 8, false, true},
      {"grey16", PNG_COLOR_TYPE_GRAY, 16, false, false},
      {"grey16_interlaced", PNG_COLOR_TYPE_GRAY, 16, true, false},
      {"grey16_trns", PNG_COLOR_TYPE_GRAY, 16, false, true},
      {"grey_alpha8", PNG_COLOR_TYPE_GRAY_ALPHA, 8, false, false},
      {"grey_alpha16", PNG_COLOR_TYPE_GRAY_ALPHA, 16, false, false},
      {"rgb8", PNG_COLOR_TYPE_RGB, 8, false, false},
      {"rgb8_interlaced", PNG_COLOR_TYPE_RGB, 8, true, false},
      {"rgb8_trns", PNG_COLOR_TYPE_RGB, 8, false, true},
      {"rgb16", PNG_COLOR_TYPE_RGB, 16, false, false},
      {"rgb16_trns", PNG_COLOR_TYPE_RGB, 16, false, true},
      {"rgba8", PNG_COLOR_TYPE_RGB_ALPHA, 8, false, false},
      {"rgba16", PNG_COLOR_TYPE_RGB_ALPHA, 16, false, false},
      {"palette1", PNG_COLOR_TYPE_PALETTE, 1, false, false},
      {"palette4", PNG_COLOR_TYPE_PALETTE, 4, false, false},
      {"palette8", PNG_COLOR_TYPE_PALETTE, 8, false, false},
      {"palette8_trns", PNG_COLOR_TYPE_PALETTE, 8, false, true},
  };
  const std::string dir = FreshDir("png_layouts");
  unsigned seed = 1;
  for (const auto& v : variants) {
    const std::string path = dir + "/" + v.name + ".png";
    WritePng(path, v, seed++);
    const cv::Mat opencv = cv::imread(path, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(opencv.empty()) << v.name;
    std::string reason;
    const cv::Mat ours = DecodePngFile(path, reason);
    ASSERT_FALSE(ours.empty()) << v.name << ": " << reason;
    EXPECT_EQ(ours.type(), opencv.type()) << v.name;
    ASSERT_EQ(ours.size(), opencv.size()) << v.name;
    ASSERT_EQ(ours.type(), opencv.type()) << v.name;
    EXPECT_EQ(cv::norm(ours, opencv, cv::NORM_INF), 0.0) << v.name;
    // the samples are random: an all-equal image would make the comparison empty
    double lo = 0, hi = 0;
    cv::minMaxLoc(ours.reshape(1), &lo, &hi);
    EXPECT_LT(lo, hi) << v.name;
  }
}

// what a reader prints on stderr while it fails, and the error it throws
std::string ErrorAndStderr(const std::string& path, std::string& printed) {
  ::testing::internal::CaptureStderr();
  std::string error;
  try {
    auto src = OpenFrameSource(path);
    FrameRecord rec;
    while (src->Next(rec)) {
    }
  } catch (const InputError& e) {
    error = e.what();
  }
  printed = ::testing::internal::GetCapturedStderr();
  return error;
}

TEST(LibraryMessages, DamagedImagesGiveOneErrorWithTheLibrarysReason) {
  const std::string dir = FreshDir("png_damaged");
  WritePng(dir + "/good.png", {"grey8", PNG_COLOR_TYPE_GRAY, 8, false, false}, 7);
  const std::string good = ReadText(dir + "/good.png");
  WriteText(dir + "/truncated.png", good.substr(0, good.size() / 2));
  std::string flipped = good;
  // the signature (8 bytes) and IHDR (25) come first: byte 50 is inside the IDAT's data,
  // whose CRC then no longer holds
  flipped[50] = static_cast<char>(flipped[50] ^ 0x5a);
  WriteText(dir + "/flipped.png", flipped);
  // a TIFF and a BMP cut short: OpenCV's reader prints "imread_(...): can't read ..." itself
  const cv::Mat img(20, 30, CV_8UC1, cv::Scalar(9));
  ASSERT_TRUE(cv::imwrite(dir + "/good.tif", img));
  ASSERT_TRUE(cv::imwrite(dir + "/good.bmp", img));
  WriteText(dir + "/cut.tif", ReadText(dir + "/good.tif").substr(0, 200));
  WriteText(dir + "/cut.bmp", ReadText(dir + "/good.bmp").substr(0, 100));
  WriteText(dir + "/broken.mp4", std::string("\0\0\0\x18" "ftypmp42", 12) + std::string(500, '\0'));

  const struct {
    std::string file, library_says;
  } cases[] = {
      {"truncated.png", "(libpng: "},
      {"flipped.png", "(libpng: "},
      {"cut.tif", "cannot decode the image ("},  // OpenCV writes the TIFF directory last: no reason given
      {"cut.bmp", "can't read"},
      {"broken.mp4", "moov atom not found"},
  };
  for (const auto& c : cases) {
    std::string printed;
    const std::string error = ErrorAndStderr(dir + "/" + c.file, printed);
    EXPECT_NE(error.find(c.file), std::string::npos) << error;
    EXPECT_NE(error.find(c.library_says), std::string::npos) << c.file << ": " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    EXPECT_EQ(error.find("OpenCV("), std::string::npos) << error;
    EXPECT_EQ(printed, "") << c.file << " made the library print";
  }
}

// A file that announces none of the formats we read is refused before any decoder
// sees it. cv::imread picks a decoder by content: this input (found by fuzz_image) is
// named .tif, but DICM at byte 128 sends it to GDCM, which aborted the process on it.
TEST(LibraryMessages, AFormatWeDoNotReadReachesNoDecoder) {
  const std::string dir = FreshDir("png_dicom");
  static const char kBytes[] =
      "\x49\x49\x2a\xbe\xdc\x0f\x2d\x4b\x00\x01\x86\xa0\x69\x87\xa5\xc3\xe1\x14\x32\x50\x6e\x8c\xaa\xc8"
      "\xe6\x19\x37\x55\x73\x91\xaf\xcd\xeb\x09\x00\x00\x01\x03\x00\x01\x00\x00\x00\x5d\x00\x14\x32\x50"
      "\x6e\x8c\xaa\xc8\xe6\x19\x36\x55\x73\x91\xaf\xcd\xeb\x09\x00\x00\x01\x03\x00\x01\x00\x00\x00\x5d"
      "\x00\x00\x00\x01\x01\x03\x00\x01\x00\x00\x00\x06\x00\x00\x00\x02\x01\x03\x00\x01\x00\x00\x00\x08"
      "\x00\x00\x00\x03\x01\x03\x00\x01\x00\x00\x00\x01\x76\x00\x00\x06\x01\x03\x00\x01\x00\x00\x00\x01"
      "\x00\x00\x00\x11\x01\x04\x00\x01\x44\x49\x43\x4d\x00\x01\x49\x44\x41\x54\x00\x00\x00\x00\x00\x00"
      "\x00";
  const std::string bytes(kBytes, sizeof(kBytes) - 1);
  // the same behind "P5" and a byte that is not white space: OpenCV's PNM reader
  // passes such a file on to the next decoder
  const std::string behind_pnm = "P5" + std::string(1, '\0') + bytes.substr(3);
  for (const auto& [name, content] : {std::pair{"dicom.tif", bytes}, std::pair{"dicom.pgm", behind_pnm}}) {
    WriteText(dir + "/" + name, content);
    std::string printed;
    const std::string error = ErrorAndStderr(dir + "/" + name, printed);
    EXPECT_NE(error.find(std::string(name) + ": not a PNG, TIFF, BMP, PGM/PPM or JPEG file"), std::string::npos)
        << error;
    EXPECT_EQ(printed, "");
  }
}

TEST(LibraryMessages, OtherThreadsAndLaterWritesStillPrint) {
  RouteLibraryMessages();
  ::testing::internal::CaptureStderr();
  {
    LibraryMessageCapture capture;
    std::cerr << "kept";
    std::thread other([] { std::cerr << "other thread\n"; });
    other.join();
    EXPECT_EQ(capture.Summary(), "kept");
  }
  std::cerr << "printed\n";
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "other thread\nprinted\n");
}

TEST(LibraryMessages, OpenCvExceptionTextIsShortened) {
  EXPECT_EQ(ShortenOpenCvMessage("imread_('a b.tif'): can't read data: OpenCV(4.6.0) ./modules/x.cpp:110: error: "
                                 "(-2:Unspecified error) Unexpected end of input stream in function 'readBlock'"),
            "can't read data: Unexpected end of input stream");
  EXPECT_EQ(ShortenOpenCvMessage("moov atom not found"), "moov atom not found");
}

}  // namespace
}  // namespace beamguide::data
