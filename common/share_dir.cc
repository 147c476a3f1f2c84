#include "beamguide/common/share_dir.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "beamguide/common/shell_quote.h"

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

std::string PythonInterpreter() {
  if (const char* env = std::getenv("BEAMGUIDE_PYTHON"); env != nullptr && *env != '\0') return env;
  return BEAMGUIDE_PYTHON;
}

bool RunShareScript(const std::string& script, const std::string& quoted_args) {
  const std::string python = PythonInterpreter();
  const std::string share = ShareDir();
  const std::string path = share + "/scripts/" + script;
  std::error_code ec;
  if (python.empty() || share.empty() || !fs::exists(path, ec)) {
    std::cerr << "beamguide: warning: plots skipped (no python with matplotlib, or "
              << (share.empty() ? std::string("no share/beamguide folder") : path + " missing") << ")\n";
    return false;
  }
  const std::string cmd = ShellQuote(python) + " " + ShellQuote(path) + " " + quoted_args;
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "beamguide: warning: " << script << " failed\n";
    return false;
  }
  return true;
}

}  // namespace beamguide
