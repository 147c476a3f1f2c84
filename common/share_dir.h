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

// The Python interpreter that draws figures: BEAMGUIDE_PYTHON in the
// environment, else the one found at configure time (empty if none).
std::string PythonInterpreter();

// Runs share/beamguide/scripts/<script> with the given (shell-quoted) arguments
// through PythonInterpreter(). Returns false, with a one-line warning on stderr,
// when the interpreter or the script is missing or the script fails.
bool RunShareScript(const std::string& script, const std::string& quoted_args);

}  // namespace beamguide
