// `beamguide info`: what this build is and links.
#include <CLI/CLI.hpp>
#include <opencv2/core/version.hpp>
#include <visp3/core/vpConfig.h>

#include <iostream>

#include "apps/command.h"
#include "beamguide/common/revision.h"
#include "beamguide/common/share_dir.h"

namespace beamguide::apps {
namespace {

const CommandRegistrar kInfo("info", "Print the build's version and library versions", [](CLI::App&) {
  return []() {
    std::cout << "beamguide " << BuildVersion() << " (revision " << BuildRevision() << ")\n"
              << "OpenCV " << CV_VERSION << "\n"
              << "ViSP " << VISP_VERSION_MAJOR << "." << VISP_VERSION_MINOR << "." << VISP_VERSION_PATCH << "\n"
              << "share " << ShareDir() << "\n";
    return 0;
  };
});

}  // namespace
}  // namespace beamguide::apps
