// A results table written as Markdown (for people) or CSV (for tools) from the
// same rows, so the two never disagree: the bench tables use it.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace beamguide::data {

class ResultTable {
 public:
  ResultTable(std::vector<std::string> header, bool markdown);
  // A number: %.{precision}g in Markdown, shortest round-trip in CSV; NaN or
  // infinite is "-" in Markdown and empty in CSV.
  std::string Number(double value, int precision) const;
  // What a missing value reads as ("-" or empty).
  std::string Missing() const { return markdown_ ? "-" : ""; }
  void Row(const std::vector<std::string>& cells);
  std::string str() const { return out_.str(); }

 private:
  bool markdown_;
  std::ostringstream out_;
};

}  // namespace beamguide::data
