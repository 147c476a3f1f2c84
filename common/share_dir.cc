#include "beamguide/common/share_dir.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

namespace beamguide {

namespace fs = std::filesystem;

std::string ShareDir() {
  if (const char* env = std::getenv("BEAMGUIDE_SHARE_DIR"); env != nullptr && *env != '\0') return env;
  // the file this function was loaded from: <prefix>/lib/libbeamguide_common.so
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&ShareDir), &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code ec;
  const fs::path lib = fs::weakly_canonical(fs::path(info.dli_fname), ec);
  if (ec) return {};
  const fs::path share = lib.parent_path().parent_path() / "share" / "beamguide";
  return fs::is_directory(share, ec) ? share.string() : std::string();
}

std::string SharePath(const std::string& relative) { return ShareDir() + "/" + relative; }

}  // namespace beamguide
