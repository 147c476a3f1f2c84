#include "beamguide/common/revision.h"

#include "beamguide_revision.h"  // generated into the build tree

namespace beamguide {

const char* BuildVersion() { return BEAMGUIDE_VERSION; }
const char* BuildRevision() { return BEAMGUIDE_REVISION; }

}  // namespace beamguide
