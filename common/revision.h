// Which code made an output: the version and the source tree's git revision
// at build time ("-dirty" when it had uncommitted changes; "unknown" without git).
#pragma once

namespace beamguide {

const char* BuildVersion();
const char* BuildRevision();

}  // namespace beamguide
