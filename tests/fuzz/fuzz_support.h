// Shared by the fuzz targets: a scratch folder per process, writing an input
// to files, splitting one input into several files, and the rule that only
// the project's own errors are expected outcomes.
//
// An input holding several files separates them with a line "--8<--": the
// newline before it belongs to the file before, so packing is plain `cat`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "beamguide/common/errors.h"

namespace beamguide::fuzz {

inline constexpr const char* kPartSeparator = "\n--8<--\n";

// A folder of its own for this process, removed at exit.
const std::string& ScratchDir();

// Writes `bytes` to `path` (truncating); aborts when it cannot (not the input's fault).
void WriteFile(const std::string& path, const std::string& bytes);

// The input cut at each separator, at most `max_parts` pieces (the last one
// keeps any further separators).
std::vector<std::string> SplitParts(const std::uint8_t* data, std::size_t size, std::size_t max_parts);

// The lines of `text`, without their line ends, empty lines dropped.
std::vector<std::string> Lines(const std::string& text);

// Symbolic links in `dir` to every file of `source_dir` (shipped scenarios a
// fuzzed file may name as its base).
void LinkFilesOf(const std::string& source_dir, const std::string& dir);

// Runs `body`: a ConfigError or InputError (OutputError too) is the reader
// refusing bad input, which is the expected outcome; any other exception
// escapes, and libFuzzer reports it as a crash.
template <class F>
void ExpectOnlyOurErrors(F&& body) {
  try {
    body();
  } catch (const ConfigError&) {
  } catch (const InputError&) {
  }
}

// A property that must hold (e.g. what was written reads back): aborts with
// `what` otherwise, so libFuzzer keeps the input.
inline void Require(bool ok, const std::string& what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz: property violated: %s\n", what.c_str());
  std::abort();
}

}  // namespace beamguide::fuzz
