#include "apps/plots.h"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "beamguide/common/share_dir.h"
#include "beamguide/common/shell_quote.h"

namespace beamguide::apps {

namespace fs = std::filesystem;

std::string PythonInterpreter() {
  if (const char* env = std::getenv("BEAMGUIDE_PYTHON"); env != nullptr && *env != '\0') return env;
  return BEAMGUIDE_PYTHON;
}

int ShareScriptExitCode(const std::string& script, const std::string& quoted_args) {
  const std::string python = PythonInterpreter();
  const std::string share = ShareDir();
  const std::string path = share + "/scripts/" + script;
  std::error_code ec;
  if (python.empty() || share.empty() || !fs::exists(path, ec)) {
    std::cerr << "beamguide: warning: plots skipped (no python with matplotlib, or "
              << (share.empty() ? std::string("no share/beamguide folder") : path + " missing") << ")\n";
    return 127;
  }
  const std::string cmd = ShellQuote(python) + " " + ShellQuote(path) + " " + quoted_args;
  const int status = std::system(cmd.c_str());
  return status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

bool RunShareScript(const std::string& script, const std::string& quoted_args) {
  const int rc = ShareScriptExitCode(script, quoted_args);
  if (rc != 0 && rc != 127) std::cerr << "beamguide: warning: " << script << " failed\n";
  return rc == 0;
}

bool ShareScriptAvailable(const std::string& script) {
  std::error_code ec;
  return !PythonInterpreter().empty() && !ShareDir().empty() && fs::exists(ShareDir() + "/scripts/" + script, ec);
}

bool PlotFolder(const std::string& script, const std::string& dir) { return RunShareScript(script, ShellQuote(dir)); }

bool PlotRunFolder(const std::string& dir) { return PlotFolder("plot_run.py", dir); }

}  // namespace beamguide::apps
