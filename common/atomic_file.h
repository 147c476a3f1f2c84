// Atomic file writes (DESIGN.md section 7): write to a temporary file in the
// same folder, flush, then rename over the target, so an interrupted run never
// leaves a half file that looks whole.
#pragma once

#include <string>

namespace beamguide {

// Writes `content` to `path` atomically. Throws InputError naming the path on failure.
void WriteFileAtomic(const std::string& path, const std::string& content);

// Creates `dir` (and its parents) and checks that a file can be written in it,
// so that a long computation does not end in a folder it cannot use. Throws
// InputError naming the folder and `what` it is for.
void PrepareOutputFolder(const std::string& dir, const std::string& what);

}  // namespace beamguide
