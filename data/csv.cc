#include "beamguide/data/csv.h"

#include <algorithm>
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
  // precision prints exactly what printf("%.*g") prints, and faster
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

namespace {

// Reads the quoted cell that starts at line[at] == '"' into `cell`; returns the
// index after its closing quote, or npos if the quote is never closed.
std::string::size_type ReadQuotedCell(const std::string& line, std::string::size_type at, std::string& cell) {
  for (++at; at < line.size(); ++at) {
    if (line[at] != '"') {
      cell += line[at];
    } else if (at + 1 < line.size() && line[at + 1] == '"') {
      cell += '"';  // a doubled quote
      ++at;
    } else {
      return at + 1;
    }
  }
  return std::string::npos;
}

}  // namespace

bool SplitCsvLine(const std::string& line, std::vector<std::string>& cells) {
  cells.clear();
  std::string::size_type start = 0;
  for (;;) {
    std::string cell;
    std::string::size_type end;
    if (start < line.size() && line[start] == '"') {
      end = ReadQuotedCell(line, start, cell);
      if (end == std::string::npos || (end < line.size() && line[end] != ',')) return false;
    } else {
      end = std::min(line.find(',', start), line.size());
      cell = line.substr(start, end - start);
    }
    cells.push_back(std::move(cell));
    if (end >= line.size()) return true;
    start = end + 1;
  }
}

bool IsPlainCell(const std::string& cell) { return !CsvCellNeedsQuotes(cell); }

bool HasLineBreak(const std::string& cell) { return cell.find_first_of("\r\n") != std::string::npos; }

}  // namespace beamguide::data
