// Error types shared by every module (DESIGN.md section 3).
//
// Expected run-time outcomes (no spot, near singularity, ...) are statuses in
// returned structs. Exceptions are only for bad configuration and bad input
// files; `beamguide` maps them to exit codes 2 and 3.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace beamguide {

// A parameter or configuration file is wrong. The message names the key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An input data file (image, dataset, CSV) is missing, unreadable or invalid.
// The message names the file (and the line or frame where there is one).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An output (a folder or file the tool writes) cannot be created or written:
// the folder is not writable, the disk is full, a file stands where a folder
// should be. The message names it. A kind of InputError for code that only
// adds context, so that what was already written is still reported.
class OutputError : public InputError {
 public:
  using InputError::InputError;
};

// A number for a message: 6 significant digits, more only where they are
// needed to read back exactly (1e-12, not std::to_string's 0.000000).
inline std::string FormatValue(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

// A piece of input quoted in a message: 'text', or its start and its length
// when it is long (an error line must stay a line, whatever the file holds).
inline std::string QuoteInput(const std::string& text, std::size_t max_chars = 60) {
  if (text.size() <= max_chars) return "'" + text + "'";
  return "'" + text.substr(0, max_chars) + "...' (" + std::to_string(text.size()) + " characters)";
}

// Runs `check`; a ConfigError it throws gets `prefix` (a file, a key path)
// in front of its message.
template <class F>
void WithKeyPrefix(const std::string& prefix, F&& check) {
  try {
    check();
  } catch (const ConfigError& e) {
    throw ConfigError(prefix + e.what());
  }
}

// Validation helpers for Params::Validate(): each throws ConfigError naming `key`.
inline void RequireFinite(double value, const std::string& key) {
  if (!std::isfinite(value)) throw ConfigError(key + " must be finite (got " + FormatValue(value) + ")");
}
inline void RequirePositive(double value, const std::string& key) {
  RequireFinite(value, key);
  if (!(value > 0.0)) throw ConfigError(key + " must be > 0 (got " + FormatValue(value) + ")");
}
inline void RequireNonNegative(double value, const std::string& key) {
  RequireFinite(value, key);
  if (!(value >= 0.0)) throw ConfigError(key + " must be >= 0 (got " + FormatValue(value) + ")");
}
inline void RequireInRange(double value, double lo, double hi, const std::string& key) {
  RequireFinite(value, key);
  if (!(value >= lo && value <= hi)) {
    throw ConfigError(key + " must be in [" + FormatValue(lo) + ", " + FormatValue(hi) +
                      "] (got " + FormatValue(value) + ")");
  }
}

}  // namespace beamguide
