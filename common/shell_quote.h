// Quoting for the few commands beamguide hands to the shell (the matplotlib
// scripts): any path, with spaces, quotes, $ or backticks, stays one word.
#pragma once

#include <string>

namespace beamguide {

inline std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace beamguide
