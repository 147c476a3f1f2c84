// Checks of option values given on the command line, as one-line ConfigErrors
// naming the command and the option. An option that was not given keeps its
// default, which may lie outside these ranges on purpose ("from the scenario").
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <sstream>
#include <string>

#include "beamguide/common/errors.h"

namespace beamguide::apps {

// `value` of `option`, if given, must be >= `min`.
inline void RequireAtLeast(const CLI::Option* option, long long value, long long min, const std::string& command) {
  if (option->count() == 0 || value >= min) return;
  throw ConfigError(command + ": " + option->get_name() + " must be >= " + std::to_string(min) + " (got " +
                    std::to_string(value) + ")");
}

// `value` of `option`, if given, must be a finite number (and >= 0 if `non_negative`).
inline void RequireFiniteOption(const CLI::Option* option, double value, const std::string& command,
                                bool non_negative = false) {
  if (option->count() == 0 || (std::isfinite(value) && (!non_negative || value >= 0.0))) return;
  std::ostringstream got;
  got << value;
  throw ConfigError(command + ": " + option->get_name() + " must be a finite number" + (non_negative ? " >= 0" : "") +
                    " (got " + got.str() + ")");
}

// `value` of `option`, if given, must be a finite number > 0.
inline void RequirePositiveFiniteOption(const CLI::Option* option, double value, const std::string& command) {
  if (option->count() == 0 || (std::isfinite(value) && value > 0.0)) return;
  std::ostringstream got;
  got << value;
  throw ConfigError(command + ": " + option->get_name() + " must be a finite number > 0 (got " + got.str() + ")");
}

}  // namespace beamguide::apps
