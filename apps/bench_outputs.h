// The files of a benchmark folder, written the same way by `bench` (built-in
// detectors) and `score` (detections made elsewhere, beside built-ins):
// bench.md, bench.csv, bench.json, errors.csv, timings.csv (data/FORMAT.md
// "Bench output"); the plots are scripts/plot_bench.py's.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "beamguide/data/bench_agreement.h"
#include "beamguide/data/bench_runner.h"

namespace beamguide::apps {

// A JSON number, or null when not finite.
nlohmann::json JsonNumber(double v);

// `meta` with "results": one object per row (FORMAT.md's bench.json).
nlohmann::json BenchJson(const std::vector<data::BenchResult>& results, const nlohmann::json& meta);

// Writes bench.md ("# TITLE", then `markdown`), bench.csv, bench.json (`json`),
// errors.csv and timings.csv into `out` (created), each atomically.
void WriteBenchFolder(const std::filesystem::path& out, const std::vector<data::BenchResult>& results,
                      const std::string& title, const std::string& markdown, const nlohmann::json& json);

// Frames without truth: agreement.md / .csv / _frames.csv in `out` (each
// detector's distance to the reference centre, data/bench_agreement.h).
// Returns bench.json's "without_truth" object; `table` gets the Markdown table.
nlohmann::json WriteAgreementFiles(const std::filesystem::path& out, const std::vector<data::AgreementResult>& rows,
                                   const std::vector<data::FrameRecord>& frames, const std::string& reference,
                                   const std::string& source, std::string& table);

// Creates `out` (InputError naming it if that fails).
void CreateOutputFolder(const std::filesystem::path& out);

}  // namespace beamguide::apps
