#pragma once
// PNG decoding through libpng with its messages kept: OpenCV's PNG reader lets libpng
// print "libpng error: ..." on stderr and then returns an empty image, so the user saw
// the library's line before ours and ours did not say what was wrong.

#include <opencv2/core/mat.hpp>

#include <string>

namespace beamguide::data {

// Decodes a PNG file to what cv::imread(path, cv::IMREAD_UNCHANGED) gives (same type,
// channel order and pixel values: grey 1, 2, 4, 8 or 16 bits, grey + alpha, RGB, RGBA,
// palette with or without transparency, interlaced or not). On failure: an empty Mat and
// `reason` holding libpng's own message; nothing is printed. Sizes beyond
// vision::kMaxImageSidePx are refused before any pixel is allocated.
cv::Mat DecodePngFile(const std::string& path, std::string& reason);

}  // namespace beamguide::data
