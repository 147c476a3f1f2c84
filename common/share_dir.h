// Where beamguide finds what it reads at run time: the plotting scripts, the
// shipped scenarios and the sample frames. They live in <prefix>/share/beamguide
// beside <prefix>/lib, in the install tree and (as links to the sources) in the
// build tree alike, so the code looks beside the library it was loaded from and
// never at a path compiled in. BEAMGUIDE_SHARE_DIR in the environment overrides it.
#pragma once

#include <string>

namespace beamguide {

// The share folder (no trailing slash); empty when it cannot be found.
std::string ShareDir();

// ShareDir() + "/" + relative.
std::string SharePath(const std::string& relative);

}  // namespace beamguide
