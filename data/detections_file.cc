#include "beamguide/data/detections_file.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>

#include "beamguide/common/errors.h"
#include "beamguide/data/csv.h"

namespace beamguide::data {

const std::vector<std::string>& DetectionColumns() {
  // replay's columns (status and the shape columns are read as text and not scored),
  // and the full covariance for tools that have one
  static const std::vector<std::string> columns = {
      "frame",    "file",       "found",   "u_px",      "v_px",       "sigma_u_px",  "sigma_v_px",
      "signal",   "status",     "scale_px", "binning",  "d_major_px", "d_minor_px",  "orientation_rad",
      "cov_uu_px2", "cov_uv_px2", "cov_vv_px2"};
  return columns;
}

namespace {

std::string Joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

class Reader {
 public:
  Reader(const std::string& path, const std::vector<FrameRecord>& frames) : path_(path), frames_(frames) {}

  Detections Read() {
    std::ifstream in(path_, std::ios::binary);
    if (!in) throw InputError(path_ + ": cannot open the detections file");
    std::string line;
    if (!NextLine(in, line)) throw InputError(path_ + ": empty file (expected a header line: " + Joined(Required()) + ")");
    if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // the UTF-8 mark spreadsheets write
    Header(line);
    Index();
    Detections d;
    d.key = by_frame_ ? "frame" : "file";
    d.answers.assign(frames_.size(), vision::SpotMeasurement{});
    std::vector<std::int64_t> row_of(frames_.size(), 0);  // line that gave each frame, 0: none yet
    while (NextLine(in, line)) {
      if (line.empty()) continue;
      ++d.rows;
      std::vector<std::string> cells;
      if (!SplitCsvLine(line, cells)) Fail("unbalanced quotes");
      if (cells.size() != column_.size()) {
        Fail(std::to_string(cells.size()) + " cells, the header has " + std::to_string(column_.size()));
      }
      const std::size_t at = FrameOf(cells);
      if (row_of[at] != 0) {
        Fail("frame " + std::to_string(frames_[at].frame.index) + " (" + frames_[at].file + ") is given twice (first on line " +
             std::to_string(row_of[at]) + ")");
      }
      row_of[at] = line_;
      d.answers[at] = Answer(cells);
    }
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      if (row_of[i] == 0) d.missing.push_back(frames_[i].frame.index);
    }
    return d;
  }

 private:
  static std::vector<std::string> Required() { return {"frame or file", "found", "u_px", "v_px"}; }

  bool NextLine(std::istream& in, std::string& line) {
    if (!std::getline(in, line)) return false;
    ++line_;
    if (!line.empty() && line.back() == '\r') line.pop_back();  // written on Windows
    return true;
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(path_ + " line " + std::to_string(line_) + ": " + what);
  }

  void Header(const std::string& line) {
    std::vector<std::string> names;
    if (!SplitCsvLine(line, names)) Fail("unbalanced quotes in the header");
    const auto& known = DetectionColumns();
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string& n = names[i];
      if (std::find(known.begin(), known.end(), n) == known.end()) {
        Fail("unknown column " + QuoteInput(n) + " (the columns are " + Joined(known) + ")");
      }
      if (!column_.emplace(n, i).second) Fail("column '" + n + "' appears twice");
    }
    for (const char* need : {"found", "u_px", "v_px"}) {
      if (!column_.count(need)) Fail(std::string("no column '") + need + "' (needed: " + Joined(Required()) + ")");
    }
    if (!column_.count("frame") && !column_.count("file")) Fail("no column 'frame' or 'file' to name the frame");
    by_frame_ = column_.count("frame") > 0;
  }

  // where each dataset frame is, by its index or its file
  void Index() {
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      if (by_frame_) {
        if (!by_index_.emplace(frames_[i].frame.index, i).second) {
          throw InputError(path_ + ": the dataset holds frame index " + std::to_string(frames_[i].frame.index) +
                           " twice; match by file instead (leave out the frame column)");
        }
      } else {
        by_file_.emplace(frames_[i].file, i);
      }
    }
  }

  const std::string* Cell(const std::vector<std::string>& cells, const char* name) const {
    const auto it = column_.find(name);
    return it == column_.end() ? nullptr : &cells[it->second];
  }

  std::size_t FrameOf(const std::vector<std::string>& cells) const {
    const std::string* file = Cell(cells, "file");
    if (!by_frame_) {
      const auto it = by_file_.find(*file);
      if (it == by_file_.end()) Fail("file " + QuoteInput(*file) + " is not a frame of the dataset");
      return it->second;
    }
    std::int64_t index = 0;
    const std::string& text = *Cell(cells, "frame");
    if (!ParseInt64(text, index)) Fail("frame " + QuoteInput(text) + " is not an integer");
    const auto it = by_index_.find(index);
    if (it == by_index_.end()) Fail("frame " + text + " is not in the dataset");
    if (file && !file->empty() && *file != frames_[it->second].file) {
      Fail("frame " + text + " is '" + frames_[it->second].file + "' in the dataset, not '" + *file + "'");
    }
    return it->second;
  }

  // a number cell: nothing when empty or absent; present, it must parse (and be finite if `finite`)
  std::optional<double> Number(const std::vector<std::string>& cells, const char* name, bool finite) const {
    const std::string* cell = Cell(cells, name);
    if (!cell || cell->empty()) return std::nullopt;
    double v = 0.0;
    if (!ParseDouble(*cell, v)) Fail(std::string(name) + " " + QuoteInput(*cell) + " is not a number");
    if (finite && !std::isfinite(v)) Fail(std::string(name) + " is " + *cell + " on a found frame (must be finite)");
    return v;
  }

  vision::SpotMeasurement Answer(const std::vector<std::string>& cells) const {
    bool found = false;
    const std::string& flag = *Cell(cells, "found");
    if (!ParseFlag(flag, found)) Fail("found " + QuoteInput(flag) + " is not 0 or 1");
    vision::SpotMeasurement m;
    m.status = found ? vision::SpotStatus::kFound : vision::SpotStatus::kNoSpot;
    // a frame without a spot may leave its numbers empty or NaN; they must still be numbers
    const auto u = Number(cells, "u_px", found), v = Number(cells, "v_px", found);
    if (found && (!u || !v)) Fail(std::string(u ? "v_px" : "u_px") + " is empty on a found frame");
    m.u_px = u.value_or(0.0);
    m.v_px = v.value_or(0.0);
    // uncertainty and signal: numbers, where nan or inf says unknown (as detectors may report it)
    const auto su = Number(cells, "sigma_u_px", false), sv = Number(cells, "sigma_v_px", false);
    if (su) m.cov_uu_px2 = *su * *su;
    if (sv) m.cov_vv_px2 = *sv * *sv;
    for (auto [name, field] : {std::pair{"cov_uu_px2", &m.cov_uu_px2}, std::pair{"cov_uv_px2", &m.cov_uv_px2},
                               std::pair{"cov_vv_px2", &m.cov_vv_px2}}) {
      if (const auto c = Number(cells, name, false)) *field = *c;
    }
    if (const auto s = Number(cells, "signal", false)) m.signal = *s;
    return m;
  }

  std::string path_;
  const std::vector<FrameRecord>& frames_;
  std::map<std::string, std::size_t> column_;
  std::map<std::int64_t, std::size_t> by_index_;
  std::map<std::string, std::size_t> by_file_;
  bool by_frame_ = true;
  std::int64_t line_ = 0;
};

}  // namespace

Detections ReadDetections(const std::string& path, const std::vector<FrameRecord>& frames) {
  return Reader(path, frames).Read();
}

}  // namespace beamguide::data
