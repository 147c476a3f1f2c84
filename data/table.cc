#include "beamguide/data/table.h"

#include <cmath>
#include <cstdio>

#include "beamguide/common/csv_cell.h"
#include "beamguide/data/csv.h"

namespace beamguide::data {

ResultTable::ResultTable(std::vector<std::string> header, bool markdown) : markdown_(markdown) {
  const std::size_t columns = header.size();
  Row(header);
  if (markdown_) Row(std::vector<std::string>(columns, "---"));
}

std::string ResultTable::Number(double value, int precision) const {
  if (!std::isfinite(value)) return Missing();
  if (!markdown_) return FormatDouble(value);
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*g", precision, value);
  return buf;
}

void ResultTable::Row(const std::vector<std::string>& cells) {
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (markdown_) out_ << "| " << cells[i] << " ";
    else out_ << CsvCell(cells[i]) << (i + 1 < cells.size() ? "," : "");
  }
  out_ << (markdown_ ? "|\n" : "\n");
}

}  // namespace beamguide::data
