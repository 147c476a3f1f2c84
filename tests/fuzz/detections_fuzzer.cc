// The detections file of `beamguide score`, matched to a dataset of three
// frames (indices 0..2, files frames/00000k.png).
#include <cstdio>
#include <string>
#include <vector>

#include "beamguide/data/detections_file.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beamguide;
  static const std::vector<data::FrameRecord> frames = [] {
    std::vector<data::FrameRecord> f(3);
    for (int i = 0; i < 3; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "frames/%06d.png", i);
      f[i].frame.index = i;
      f[i].file = name;
      f[i].has_truth = true;
      f[i].line = i + 2;
    }
    return f;
  }();
  const std::string path = fuzz::ScratchDir() + "/detections.csv";
  fuzz::WriteFile(path, std::string(reinterpret_cast<const char*>(data), size));
  fuzz::ExpectOnlyOurErrors([&] {
    const data::Detections d = data::ReadDetections(path, frames);
    fuzz::Require(d.answers.size() == frames.size(), "one answer per dataset frame");
  });
  return 0;
}
