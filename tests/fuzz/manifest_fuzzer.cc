// A dataset's manifest.yaml. A manifest that parses must parse again from the
// text it writes (export and the writers rely on it), written as the writers
// write it: at the current format version.
#include <string>

#include "beamguide/data/dataset.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beamguide;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::ExpectOnlyOurErrors([&] {
    data::DatasetManifest m = data::DatasetManifest::FromYaml(text, "manifest.yaml");
    m.format_version = data::kFormatVersion;
    const std::string written = m.ToYaml();
    try {
      const data::DatasetManifest again = data::DatasetManifest::FromYaml(written, "written");
      fuzz::Require(again.ToYaml() == written,
                    "the written manifest reads back the same:\n" + written + "---- read back and written again:\n" +
                        again.ToYaml());
    } catch (const InputError& e) {
      fuzz::Require(false, std::string("the written manifest does not read back: ") + e.what() + "\n" + written);
    }
  });
  return 0;
}
