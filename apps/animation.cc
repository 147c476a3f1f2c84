#include "apps/animation.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>

#include "apps/plots.h"
#include "beamguide/common/errors.h"
#include "beamguide/common/shell_quote.h"

namespace beamguide::apps {

namespace fs = std::filesystem;

void CheckAnimation(const std::string& run_dir, const std::string& out, const AnimationOptions& o) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec)) throw InputError(run_dir + ": no such folder (a run folder is needed)");
  for (const char* file : {"timeseries.csv", "config.yaml"}) {
    if (!fs::is_regular_file(fs::path(run_dir) / file, ec)) {
      throw InputError(run_dir + ": not a run folder (no " + file + ")");
    }
  }
  std::string ext = fs::path(out).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".mp4" && ext != ".gif") {
    throw ConfigError("--out " + out + ": unknown video type '" + fs::path(out).extension().string() +
                      "' (use .mp4 or .gif)");
  }
  if (!(o.speed > 0.0)) throw ConfigError("--speed must be > 0 (got " + FormatValue(o.speed) + ")");
  if (o.fps < 1 || o.fps > 120) throw ConfigError("--fps must be in 1..120 (got " + std::to_string(o.fps) + ")");
  if (!o.dataset.empty() && !fs::is_regular_file(fs::path(o.dataset) / "manifest.yaml", ec)) {
    throw InputError(o.dataset + ": not a dataset (no manifest.yaml)");
  }
}

int Animate(const std::string& run_dir, const std::string& out, const AnimationOptions& o) {
  CheckAnimation(run_dir, out, o);
  std::ostringstream args;
  args << ShellQuote(run_dir) << " --out " << ShellQuote(out) << " --speed " << FormatValue(o.speed) << " --fps "
       << o.fps;
  if (!o.dataset.empty()) args << " --dataset " << ShellQuote(o.dataset);
  const int rc = ShareScriptExitCode("animate_run.py", args.str());
  if (rc == 2 || rc == 3 || rc == 4) return rc;  // the script said why
  return rc == 0 ? 0 : 1;
}

}  // namespace beamguide::apps
