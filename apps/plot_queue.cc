#include "apps/plot_queue.h"

#include <csignal>
#include <filesystem>
#include <iostream>

#include "apps/plots.h"
#include "beamguide/common/share_dir.h"
#include "beamguide/common/shell_quote.h"

namespace beamguide::apps {

PlotQueue::~PlotQueue() { Finish(); }

bool PlotQueue::Start() {
  started_ = true;
  const std::string python = PythonInterpreter();
  const std::string share = ShareDir();
  const std::string path = share + "/scripts/plot_jobs.py";
  std::error_code ec;
  if (python.empty() || share.empty() || !std::filesystem::exists(path, ec)) {
    std::cerr << "beamguide: warning: plots skipped (no python with matplotlib, or "
              << (share.empty() ? std::string("no share/beamguide folder") : path + " missing") << ")\n";
    return ok_ = false;
  }
  // an interpreter that dies must not kill the tool with SIGPIPE: writes then fail
  std::signal(SIGPIPE, SIG_IGN);
  const std::string cmd = ShellQuote(python) + " " + ShellQuote(path);
  pipe_ = popen(cmd.c_str(), "w");
  if (pipe_ == nullptr) {
    std::cerr << "beamguide: warning: plots skipped (cannot start " << python << ")\n";
    return ok_ = false;
  }
  return true;
}

void PlotQueue::Add(const std::string& script, const std::string& folder) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!started_ && !Start()) return;
  if (pipe_ == nullptr) return;
  if (folder.find_first_of("\t\n") != std::string::npos) {
    std::cerr << "beamguide: warning: no figures for a folder with a tab or a newline in its name\n";
    ok_ = false;
    return;
  }
  const std::string line = script + "\t" + folder + "\n";
  if (std::fputs(line.c_str(), pipe_) < 0 || std::fflush(pipe_) != 0) ok_ = false;
}

bool PlotQueue::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (pipe_ != nullptr) {
    const int status = pclose(pipe_);
    pipe_ = nullptr;
    if (status != 0) {
      std::cerr << "beamguide: warning: some figures failed (see the plot_jobs.py messages above)\n";
      ok_ = false;
    }
  }
  return ok_;
}

}  // namespace beamguide::apps
