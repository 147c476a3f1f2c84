// Image decoding through our FrameSource: a single image file (PNG, TIFF,
// BMP, PGM) opened as a source. The first byte picks the file's extension
// (the reader's choice of what is an image), the rest is the file.
#include <string>

#include "beamguide/data/frame_source.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beamguide;
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".png", ".tif", ".bmp", ".pgm"};
  const std::string path = fuzz::ScratchDir() + "/image" + kExtensions[data[0] % 4];
  fuzz::WriteFile(path, std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  data::ReadOptions options;
  options.warn = [](const std::string&) {};
  fuzz::ExpectOnlyOurErrors([&] {
    auto source = data::OpenFrameSource(path, options);
    data::FrameRecord rec;
    while (source->Next(rec)) {
    }
  });
  return 0;
}
