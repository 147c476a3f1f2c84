// Ctrl-C and `kill` (SIGINT, SIGTERM) as a request to stop: the first sets a
// flag that long loops read (sim::RunScenario's `interrupt`), so that they
// end early and their outputs are written; the handler then resets itself,
// so a second signal ends the process at once.
#pragma once

#include <atomic>

namespace beamguide::apps {

// Installs the handlers (once; later calls return the same flag).
const std::atomic<bool>& StopOnInterruptSignals();

// The signal that set the flag (0: none), for the 128 + signal exit status.
int InterruptSignal();

}  // namespace beamguide::apps
