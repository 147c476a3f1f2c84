// Small CSV helpers shared by the dataset writer and readers. Cells holding
// a comma or a double quote are quoted per RFC 4180 (common/csv_cell.h); the
// readers read one line per row, so no cell they read holds a line break.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "beamguide/common/csv_cell.h"

namespace beamguide::data {

// Shortest text that reads back to exactly the same double ("%.17g"; nan, inf).
std::string FormatDouble(double value);
// Parses a whole cell as a double / int64 / 0-1 flag; false if it is not one.
bool ParseDouble(const std::string& cell, double& value);
bool ParseInt64(const std::string& cell, std::int64_t& value);
bool ParseFlag(const std::string& cell, bool& value);
// Splits one line (without its line break) at the commas outside quotes and
// unquotes its cells ("a ""b"", c" is the cell a "b", c). False if a quote is
// never closed on the line or a closing quote is not followed by a comma.
bool SplitCsvLine(const std::string& line, std::vector<std::string>& cells);
// True if `cell` can be written without quoting.
bool IsPlainCell(const std::string& cell);
// True if `cell` holds a line break (no one-line-per-row reader can read it).
bool HasLineBreak(const std::string& cell);

}  // namespace beamguide::data
