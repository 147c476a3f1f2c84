// Small CSV helpers shared by the dataset writer and readers. Our CSV files
// never quote: cells may not hold commas, quotes or line breaks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace beamguide::data {

// Shortest text that reads back to exactly the same double ("%.17g"; nan, inf).
std::string FormatDouble(double value);
// Parses a whole cell as a double / int64 / 0-1 flag; false if it is not one.
bool ParseDouble(const std::string& cell, double& value);
bool ParseInt64(const std::string& cell, std::int64_t& value);
bool ParseFlag(const std::string& cell, bool& value);
// Splits one line (without its line break) at commas.
std::vector<std::string> SplitCsvLine(const std::string& line);
// True if `cell` can be written without quoting.
bool IsPlainCell(const std::string& cell);

}  // namespace beamguide::data
