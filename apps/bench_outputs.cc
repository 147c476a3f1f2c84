#include "apps/bench_outputs.h"

#include <cmath>
#include <system_error>

#include "beamguide/common/atomic_file.h"
#include "beamguide/common/csv_cell.h"
#include "beamguide/common/errors.h"
#include "beamguide/data/csv.h"

namespace beamguide::apps {

nlohmann::json JsonNumber(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json BenchJson(const std::vector<data::BenchResult>& results, const nlohmann::json& meta) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : results) {
    nlohmann::json cond = nlohmann::json::object();
    cond["id"] = r.condition.id;
    for (const auto& [k, v] : r.condition.values) cond[k] = v;
    for (const char* key : {"spot_sigma_px", "signal_e", "background_e_per_px", "read_noise_e"}) {
      if (!cond.contains(key)) cond[key] = nullptr;
    }
    list.push_back({{"detector", r.detector},
                    {"condition", cond},
                    {"frames", r.frames},
                    {"bias_u_px", JsonNumber(r.bias_u_px)},
                    {"bias_v_px", JsonNumber(r.bias_v_px)},
                    {"rmse_px", JsonNumber(r.rmse_px)},
                    {"crlb_px", JsonNumber(r.crlb_px)},
                    {"rmse_over_crlb", JsonNumber(r.rmse_over_crlb)},
                    {"detection_rate", r.detection_rate},
                    {"false_detections", r.false_detections < 0 ? nlohmann::json(nullptr) : nlohmann::json(r.false_detections)},
                    {"us_per_frame", JsonNumber(r.us_per_frame)},
                    {"us_per_frame_median", JsonNumber(r.us_per_frame_median)}});
  }
  nlohmann::json j = meta;
  j["results"] = list;
  return j;
}

void CreateOutputFolder(const std::filesystem::path& out) {
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw OutputError(out.string() + ": cannot create folder: " + ec.message());
}

void WriteBenchFolder(const std::filesystem::path& out, const std::vector<data::BenchResult>& results,
                      const std::string& title, const std::string& markdown, const nlohmann::json& json) {
  CreateOutputFolder(out);
  WriteFileAtomic((out / "bench.md").string(), "# " + title + "\n\n" + markdown);
  WriteFileAtomic((out / "bench.csv").string(), data::BenchTable(results, false));
  WriteFileAtomic((out / "bench.json").string(), json.dump(2) + "\n");
  std::string errors = "detector,condition,err_u_px,err_v_px\n", timings = "detector,condition,us\n";
  for (const auto& r : results) {
    for (std::size_t i = 0; i < r.err_u_px.size(); ++i) {
      errors += CsvCell(r.detector) + "," + CsvCell(r.condition.id) + "," + data::FormatDouble(r.err_u_px[i]) + "," +
                data::FormatDouble(r.err_v_px[i]) + "\n";
    }
    for (float us : r.us) timings += CsvCell(r.detector) + "," + CsvCell(r.condition.id) + "," + data::FormatDouble(us) + "\n";
  }
  WriteFileAtomic((out / "errors.csv").string(), errors);
  WriteFileAtomic((out / "timings.csv").string(), timings);
}

namespace {

nlohmann::json AgreementJson(const std::vector<data::AgreementResult>& rows, const std::string& reference) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : rows) {
    list.push_back({{"detector", r.detector},
                    {"frames", r.frames},
                    {"detection_rate", r.detection_rate},
                    {"compared", r.compared},
                    {"median_distance_px", JsonNumber(r.median_distance_px)},
                    {"max_distance_px", JsonNumber(r.max_distance_px)},
                    {"median_distance_d4sigma", JsonNumber(r.median_distance_d4sigma)},
                    {"max_distance_d4sigma", JsonNumber(r.max_distance_d4sigma)},
                    {"repeatable", r.external ? nlohmann::json() : nlohmann::json(r.repeatable)},
                    {"external", r.external},
                    {"repeat_max_diff_px", JsonNumber(r.repeat_max_diff_px)},
                    {"us_per_frame", JsonNumber(r.us_per_frame)},
                    {"us_per_frame_median", JsonNumber(r.us_per_frame_median)}});
  }
  return {{"reference", reference}, {"results", list}};
}

// agreement_frames.csv: each detector's distance to the reference on every frame.
std::string AgreementFramesCsv(const std::vector<data::AgreementResult>& rows,
                               const std::vector<data::FrameRecord>& frames) {
  std::string csv = "detector,frame,file,distance_px,distance_d4sigma\n";
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.distance_px.size(); ++i) {
      csv += CsvCell(r.detector) + "," + std::to_string(frames[i].frame.index) + "," + CsvCell(frames[i].file) + "," +
             (std::isnan(r.distance_px[i]) ? "" : data::FormatDouble(r.distance_px[i])) + "," +
             (std::isnan(r.distance_d4sigma[i]) ? "" : data::FormatDouble(r.distance_d4sigma[i])) + "\n";
    }
  }
  return csv;
}

}  // namespace

nlohmann::json WriteAgreementFiles(const std::filesystem::path& out, const std::vector<data::AgreementResult>& rows,
                                   const std::vector<data::FrameRecord>& frames, const std::string& reference,
                                   const std::string& source, std::string& table) {
  table = data::AgreementTable(rows, true);
  WriteFileAtomic((out / "agreement.md").string(), "# beamguide " + source + ", without truth\n\nDistances to the " +
                                                       reference + " centre, in px and over its D4sigma diameter.\n\n" +
                                                       table);
  WriteFileAtomic((out / "agreement.csv").string(), data::AgreementTable(rows, false));
  WriteFileAtomic((out / "agreement_frames.csv").string(), AgreementFramesCsv(rows, frames));
  return AgreementJson(rows, reference);
}

}  // namespace beamguide::apps
