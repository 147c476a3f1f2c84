// Text cells of the CSV files beamguide writes, quoted per RFC 4180: a cell
// holding a comma, a double quote or a line break goes between double quotes,
// its quotes doubled; any other cell is written as it is. The readers
// (data/csv.h) undo the quoting.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace beamguide {

// A number cell of a run's CSV files: 9 significant digits, "nan" for any
// non-finite value.
inline std::string CsvNumber(double x) {
  if (!std::isfinite(x)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

inline bool CsvCellNeedsQuotes(const std::string& cell) { return cell.find_first_of(",\"\r\n") != std::string::npos; }

// `cell` between double quotes, with every quote doubled.
inline std::string QuotedCsvCell(const std::string& cell) {
  std::string out = "\"";
  for (const char c : cell) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// `cell` as a CSV cell: quoted only if it must be.
inline std::string CsvCell(const std::string& cell) {
  return CsvCellNeedsQuotes(cell) ? QuotedCsvCell(cell) : cell;
}

}  // namespace beamguide
