// One file of a dataset folder, the others taken from a small recorded
// dataset (the template, made by make_seeds.sh with `beamguide record`, so
// the target follows the current layout), read through OpenFrameSource
// strictly and with skip_bad_frames. Built once per file:
//   BEAMGUIDE_FUZZ_FILE "frames.csv"  the frame table (template: raw storage)
//   BEAMGUIDE_FUZZ_FILE "frames.raw"  the raw container (template: raw storage)
//   BEAMGUIDE_FUZZ_FILE "frames/000000.png"  a PNG frame (template: png storage)
#include <filesystem>
#include <string>

#include "beamguide/data/frame_source.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

namespace fs = std::filesystem;

const std::string& Dir() {
  static const std::string dir = [] {
    const std::string d = beamguide::fuzz::ScratchDir() + "/dataset";
    std::error_code ec;
    fs::copy(BEAMGUIDE_FUZZ_TEMPLATE, d, fs::copy_options::recursive, ec);
    if (ec || !fs::exists(fs::path(d) / BEAMGUIDE_FUZZ_FILE)) {
      std::fprintf(stderr, "fuzz: no template dataset at %s (run make_seeds.sh): %s\n", BEAMGUIDE_FUZZ_TEMPLATE,
                   ec.message().c_str());
      std::abort();
    }
    return d;
  }();
  return dir;
}

void ReadThrough(const std::string& dir, bool skip_bad_frames) {
  using namespace beamguide;
  data::ReadOptions options;
  options.skip_bad_frames = skip_bad_frames;
  options.warn = [](const std::string&) {};
  fuzz::ExpectOnlyOurErrors([&] {
    auto source = data::OpenFrameSource(dir, options);
    data::FrameRecord rec;
    while (source->Next(rec)) {
    }
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beamguide;
  fuzz::WriteFile(Dir() + "/" + BEAMGUIDE_FUZZ_FILE, std::string(reinterpret_cast<const char*>(data), size));
  ReadThrough(Dir(), false);
  ReadThrough(Dir(), true);
  return 0;
}
