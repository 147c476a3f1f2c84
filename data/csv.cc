#include "beamguide/data/csv.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace beamguide::data {

std::string FormatDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[32];
  // the shortest of %.15g .. %.17g that round-trips; std::to_chars with a
  // precision prints exactly what printf("%.*g") prints, about 10x faster
  // (a recorded frame's row holds a dozen doubles)
  std::to_chars_result r{buf, std::errc()};
  for (int precision = 15; precision <= 17; ++precision) {
    r = std::to_chars(buf, buf + sizeof(buf), value, std::chars_format::general, precision);
    double back = 0.0;
    std::from_chars(buf, r.ptr, back);
    if (back == value) break;
  }
  return std::string(buf, r.ptr);
}

bool ParseDouble(const std::string& cell, double& value) {
  if (cell.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (end != cell.c_str() + cell.size() || errno == ERANGE) return false;
  value = v;
  return true;
}

bool ParseInt64(const std::string& cell, std::int64_t& value) {
  if (cell.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(cell.c_str(), &end, 10);
  if (end != cell.c_str() + cell.size() || errno == ERANGE) return false;
  value = v;
  return true;
}

bool ParseFlag(const std::string& cell, bool& value) {
  if (cell == "1") {
    value = true;
    return true;
  }
  if (cell == "0") {
    value = false;
    return true;
  }
  return false;
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string::size_type start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    if (comma == std::string::npos) {
      cells.push_back(line.substr(start));
      return cells;
    }
    cells.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

bool IsPlainCell(const std::string& cell) {
  return cell.find_first_of(",\"\r\n") == std::string::npos;
}

}  // namespace beamguide::data
