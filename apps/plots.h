// Figures. The libraries write data (run folders, tables); the tool draws
// them by running the Python scripts in share/beamguide/scripts. Nothing here
// is part of a library: a library user plots the files however they like.
#pragma once

#include <string>

namespace beamguide::apps {

// The Python interpreter that draws figures: BEAMGUIDE_PYTHON in the
// environment, else the one found at configure time (empty if none).
std::string PythonInterpreter();

// Runs share/beamguide/scripts/<script> with the given (shell-quoted) arguments
// through PythonInterpreter(). Returns false, with a one-line warning on stderr,
// when the interpreter or the script is missing or the script fails.
bool RunShareScript(const std::string& script, const std::string& quoted_args);

// The same, returning the script's exit code (127, after the warning, when
// the interpreter or the script is missing; 1 when it did not exit normally).
int ShareScriptExitCode(const std::string& script, const std::string& quoted_args);

// True when the interpreter and share/beamguide/scripts/<script> are there.
bool ShareScriptAvailable(const std::string& script);

// Runs scripts/<script> on the folder `dir` (e.g. plot_frf.py, plot_paper.py).
bool PlotFolder(const std::string& script, const std::string& dir);

// The figures of one run folder (scripts/plot_run.py).
bool PlotRunFolder(const std::string& dir);

}  // namespace beamguide::apps
