#include "beamguide/data/png_file.h"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "beamguide/vision/camera_model.h"

namespace beamguide::data {

namespace {

// What libpng reports, kept instead of printed. libpng leaves an error by longjmp; the
// functions that call setjmp below hold no C++ object with a destructor, so the jump
// skips nothing that needs one.
struct PngMessages {
  char error[200] = {0};
};

void OnPngError(png_structp png, png_const_charp message) {
  auto* messages = static_cast<PngMessages*>(png_get_error_ptr(png));
  std::snprintf(messages->error, sizeof(messages->error), "%s", message ? message : "unknown error");
  png_longjmp(png, 1);
}

// Warnings (an ancillary chunk with a bad CRC, a known-incorrect sRGB profile) do not
// stop the decode and do not concern the pixels we read: dropped, not printed.
void OnPngWarning(png_structp, png_const_charp) {}

struct PngHeader {
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, color_type = 0;
  bool has_transparency = false;
};

bool ReadHeader(png_structp png, png_infop info, std::FILE* file, PngHeader& header) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_read_info(png, info);
  png_get_IHDR(png, info, &header.width, &header.height, &header.bit_depth, &header.color_type, nullptr, nullptr,
               nullptr);
  header.has_transparency = png_get_valid(png, info, PNG_INFO_tRNS) != 0;
  return true;
}

// The transforms that give cv::imread's IMREAD_UNCHANGED layout: 16-bit samples in
// host order, BGR(A) channel order, alpha only where the file has alpha or
// transparency, palette and low-bit grey expanded to 8 bits.
bool ReadRows(png_structp png, png_infop info, const PngHeader& header, int channels, png_bytep* rows,
              std::size_t row_bytes) {
  if (setjmp(png_jmpbuf(png))) return false;
  const std::uint16_t one = 1;
  const bool little_endian = *reinterpret_cast<const unsigned char*>(&one) == 1;
  if (header.bit_depth == 16 && little_endian) png_set_swap(png);
  if (channels < 4) {
    png_set_strip_alpha(png);
  } else {
    png_set_tRNS_to_alpha(png);
  }
  if (header.color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  const bool colour = (header.color_type & PNG_COLOR_MASK_COLOR) != 0;
  if (!colour && header.bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (colour && channels > 1) {
    png_set_bgr(png);
  } else if (channels > 1) {
    png_set_gray_to_rgb(png);
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  // the rows we hand to libpng must be exactly what it writes
  if (png_get_rowbytes(png, info) != row_bytes) png_error(png, "unexpected row layout after the transforms");
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

int ChannelsOf(const PngHeader& h) {
  switch (h.color_type) {
    case PNG_COLOR_TYPE_RGB:
    case PNG_COLOR_TYPE_PALETTE:
      return h.has_transparency ? 4 : 3;
    case PNG_COLOR_TYPE_GRAY_ALPHA:
    case PNG_COLOR_TYPE_RGB_ALPHA:
      return 4;
    default:
      return 1;
  }
}

struct PngReader {
  std::FILE* file = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngReader() {
    if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    if (file) std::fclose(file);
  }
};

}  // namespace

cv::Mat DecodePngFile(const std::string& path, std::string& reason) {
  PngMessages messages;
  PngReader r;
  r.file = std::fopen(path.c_str(), "rb");
  if (!r.file) {
    reason = std::string("cannot open the file (") + std::strerror(errno) + ")";
    return {};
  }
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &messages, OnPngError, OnPngWarning);
  if (r.png) r.info = png_create_info_struct(r.png);
  if (!r.png || !r.info) {
    reason = "cannot decode the image (libpng could not start)";
    return {};
  }
  // libpng refuses larger headers itself, before allocating anything
  png_set_user_limits(r.png, vision::kMaxImageSidePx, vision::kMaxImageSidePx);
  PngHeader header;
  if (!ReadHeader(r.png, r.info, r.file, header)) {
    reason = std::string("cannot decode the image (libpng: ") + messages.error + ")";
    return {};
  }
  if (!vision::ImageSizeIsSupported(header.width, header.height)) {
    reason = "the PNG is " + std::to_string(header.width) + " x " + std::to_string(header.height) +
             " pixels, beyond the supported size";
    return {};
  }
  const int channels = ChannelsOf(header);
  const int depth = header.bit_depth == 16 ? CV_16U : CV_8U;
  cv::Mat image(static_cast<int>(header.height), static_cast<int>(header.width), CV_MAKETYPE(depth, channels));
  std::vector<png_bytep> rows(header.height);
  for (int y = 0; y < image.rows; ++y) rows[static_cast<std::size_t>(y)] = image.ptr<png_byte>(y);
  if (!ReadRows(r.png, r.info, header, channels, rows.data(), image.cols * image.elemSize())) {
    reason = std::string("cannot decode the image (libpng: ") + messages.error + ")";
    return {};
  }
  return image;
}

}  // namespace beamguide::data
