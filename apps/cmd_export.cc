// `beamguide export SOURCE --out DATASET [--format png|raw]`: copies every
// frame of a dataset (either storage), image folder / glob or video into a new
// dataset, by default with one 16-bit (or 8-bit) PNG per frame so that other
// tools can read the frames of a raw dataset (`run --record` writes raw). The
// manifest, truth, conditions, extra columns, frame indices and times come
// along unchanged (bit for bit); provenance gains exported_from.
#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>

#include "apps/command.h"
#include "beamguide/common/errors.h"
#include "beamguide/data/dataset_writer.h"
#include "beamguide/data/frame_source.h"
#include "beamguide/data/prefetch_source.h"

namespace beamguide::apps {
namespace {

namespace fs = std::filesystem;

struct ExportArgs {
  std::string source;
  std::string out;
  std::string format = "png";
  int png_compression = 1;
  bool overwrite = false;
  bool skip_bad_frames = false;
};

int RunExport(const ExportArgs& args) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  data::ReadOptions read;
  read.skip_bad_frames = args.skip_bad_frames;
  auto source = data::Prefetch(data::OpenFrameSource(args.source, read), 32);
  const data::SourceInfo info = source->info();
  // never write over the source
  std::error_code ec;
  const fs::path src_dir = fs::is_directory(args.source, ec) ? fs::path(args.source) : fs::path(args.source).parent_path();
  if (fs::exists(args.out, ec) && fs::equivalent(fs::weakly_canonical(src_dir, ec), fs::weakly_canonical(args.out, ec), ec)) {
    throw ConfigError("export: --out " + args.out + " is the source folder");
  }
  data::DatasetManifest m = info.manifest;
  m.frame_storage = data::ParseFrameStorage(args.format, "export --format");
  m.provenance["exported_from"] = info.kind + " " + info.path;
  m.provenance["exported_by"] = std::string("beamguide export ") + BEAMGUIDE_VERSION;
  data::DatasetWriter::Params wp;
  wp.overwrite = args.overwrite;
  wp.png_compression = args.png_compression;
  data::DatasetWriter writer(args.out, m, wp);

  const auto t0 = std::chrono::steady_clock::now();
  data::FrameRecord rec;
  std::int64_t n = 0;
  try {
    while (source->Next(rec)) {
      writer.Append(rec.frame, rec.has_truth ? &rec.truth : nullptr, rec.extras, rec.condition);
      ++n;
    }
  } catch (const InputError& e) {
    // the frames copied so far stay a valid dataset, marked as a partial copy
    writer.Finish(false, {{"export_stopped", "after " + std::to_string(n) + " frames: " + e.what()}});
    throw InputError(std::string(e.what()) + " [the " + std::to_string(n) + " frames before it are in " + args.out +
                     "]");
  }
  // a source whose writer never closed (an interrupted recording) gives a copy
  // that says so: complete: false, and where the source stopped
  const bool source_cut = info.kind == "dataset" && !info.manifest.complete;
  std::map<std::string, std::string> note;
  if (source_cut) {
    note["source_incomplete"] = info.path + " was not finished by its writer; it stopped after " +
                                std::to_string(n) + " readable frames";
    std::cerr << "export: warning: " << note["source_incomplete"] << " (the copy keeps complete: false)\n";
  }
  const std::int64_t written = writer.Finish(!source_cut, note);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "export: " << written << " frames from " << info.kind << " " << info.path << " into " << args.out
            << " (" << data::ToString(m.frame_storage) << ", " << s << " s";
  if (source->skipped() > 0) std::cout << ", " << source->skipped() << " bad frames skipped";
  std::cout << ")\n";
  return 0;
}

const CommandRegistrar kExport(
    "export", "Copy a dataset, image folder or video into a dataset of PNG (or raw) frames", [](CLI::App& sub) {
      auto args = std::make_shared<ExportArgs>();
      sub.add_option("source", args->source, "dataset folder (png or raw frames), image folder, glob or video")
          ->required();
      sub.add_option("--out", args->out, "dataset folder to create")->required();
      sub.add_option("--format", args->format, "frame storage of the copy: png or raw")->capture_default_str();
      sub.add_option("--png-compression", args->png_compression, "PNG level 0..9")->capture_default_str();
      sub.add_flag("--overwrite", args->overwrite, "replace an existing dataset in --out");
      sub.add_flag("--skip-bad-frames", args->skip_bad_frames, "warn about and skip bad frames of the source");
      return [args]() { return RunExport(*args); };
    });

}  // namespace
}  // namespace beamguide::apps
