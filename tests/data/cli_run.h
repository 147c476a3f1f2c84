// Runs the `beamguide` executable (BEAMGUIDE_CLI) from a command-level test.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/data/test_frames.h"

namespace beamguide::data::testing {

struct Result {
  int code = -1;
  std::string out, err;
};

// runs `beamguide ARGS` and returns its exit code, stdout and stderr
// ctest runs each test in its own process, two at a time: the capture files
// carry the process id so that concurrent tests never share one.
inline Result Cli(const std::string& args) {
  static int n = 0;
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() / ("beamguide_data_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(tmp);
  const std::string o = (tmp / ("out" + std::to_string(++n))).string();
  const std::string e = o + ".err";
  const std::string cmd = std::string("'") + BEAMGUIDE_CLI + "' " + args + " >'" + o + "' 2>'" + e + "'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadText(o);
  r.err = ReadText(e);
  return r;
}

}  // namespace beamguide::data::testing
