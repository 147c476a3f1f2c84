// `beamguide replay SOURCE --detector NAME [--out DIR]`: runs one spot detector
// over every frame of a dataset, image folder / glob, or video, and writes
// detections.csv (frame, file, found, u_px, v_px, sigma_u_px, sigma_v_px,
// signal, status, scale_px, binning, d_major_px, d_minor_px, orientation_rad;
// data/FORMAT.md), stats.json (with ground truth also the accuracy,
// vision/accuracy_stats.h) and detector.yaml (the detector's name, its keys as
// given, and the scale and binning it resolved on the first frame it found).
// Without --out the detections go to stdout and the summary to stderr.
// With --follower the detections also drive control::EndpointFollower (Eq. 1)
// frame by frame, and follower.csv logs the joint speed references it would
// have sent (theta2 from a dataset's theta2_rad column, else --theta2-deg).
// Frame times come from the source (a dataset's time_s, a video's timestamps;
// an image folder has none: 0) or, with --fps / --frame-period-s, from the
// frame index; the summary and stats.json say which ("time base").
#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/detector_names.h"
#include "apps/option_checks.h"
#include "apps/plugin_option.h"
#include "apps/yaml_option.h"
#include "beamguide/common/atomic_file.h"
#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"
#include "beamguide/control/encoder.h"
#include "beamguide/control/endpoint_follower.h"
#include "beamguide/data/bench_runner.h"
#include "beamguide/data/csv.h"
#include "beamguide/data/frame_source.h"
#include "beamguide/data/prefetch_source.h"
#include "beamguide/vision/accuracy_stats.h"
#include "beamguide/vision/spot_detector.h"

namespace beamguide::apps {
namespace {

namespace fs = std::filesystem;

struct ReplayArgs {
  std::string source;
  std::string detector = "cog";
  std::string detector_config;
  std::string camera;
  std::string out;
  bool skip_bad_frames = false;
  bool quiet = false;
  bool follower = false;
  std::string follower_config;
  double theta2_deg = 90.0;
  bool exact_crlb = false;
  double fps = 0.0;             // > 0: frame k at k / fps
  double frame_period_s = 0.0;  // > 0: frame k at k * frame_period_s
  std::vector<std::string> detector_plugins;
};

// Where each frame's time_s comes from: the source's own timestamps, or the
// frame index times a period given on the command line.
struct TimeBase {
  double period_s = 0.0;  // > 0: time_s = index * period_s, replacing the source's
  std::string text;       // as reported: "file timestamps", "--fps 100", "none (time_s = 0)"
};

std::string NumberText(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

TimeBase ResolveTimeBase(const ReplayArgs& args, const data::SourceInfo& info) {
  if (args.fps > 0.0) return {1.0 / args.fps, "--fps " + NumberText(args.fps)};
  if (args.frame_period_s > 0.0) return {args.frame_period_s, "--frame-period-s " + NumberText(args.frame_period_s)};
  // datasets keep a time_s per frame, videos their decoder's; an image folder has none
  if (info.kind == "images") return {0.0, "none (time_s = 0)"};
  return {0.0, "file timestamps"};
}

// The endpoint follower fed with the replayed detections (--follower).
class FollowerLog {
 public:
  FollowerLog(const ReplayArgs& args, const data::SourceInfo& info, const std::string& path) : path_(path) {
    control::EndpointFollower::Params p;
    if (!args.follower_config.empty()) {
      LoadParams(LoadYamlFile(args.follower_config), args.follower_config, p);
    } else {
      p.Validate();
    }
    // the paper's arm as its controller knows it (links, 512-count encoder, 0.8 ms)
    const control::NominalModel model;
    follower_ = std::make_unique<control::EndpointFollower>(p, model);
    encoder_ = std::make_unique<control::Encoder>(model.encoder2);
    const auto& cols = info.manifest.extra_columns;
    for (std::size_t i = 0; i < cols.size(); ++i) {
      if (cols[i] == "theta2_rad") theta2_column_ = static_cast<int>(i);
    }
    theta2_rad_ = args.theta2_deg * 3.14159265358979323846 / 180.0;
    file_ = std::fopen((path_ + ".part").c_str(), "wb");
    if (!file_) throw OutputError("cannot open " + path_ + ".part for writing");
    std::fputs("frame,time_s,offset_valid,offset_x_m,offset_y_m,theta2_rad,encoder2_count,qd1_ref_rad_s,"
               "qd2_ref_rad_s,v_x_m_s,v_y_m_s,near_singular,speed_limited\n", file_);
  }
  ~FollowerLog() {
    if (file_) std::fclose(file_);
  }

  void Step(const data::FrameRecord& rec, const vision::SpotMeasurement& m) {
    double theta2 = theta2_rad_;
    if (theta2_column_ >= 0 && !data::ParseDouble(rec.extras[static_cast<std::size_t>(theta2_column_)], theta2)) {
      throw InputError(rec.file + ": theta2_rad '" + rec.extras[static_cast<std::size_t>(theta2_column_)] +
                       "' is not a number");
    }
    control::EndpointFollower::Input in;
    in.offset_valid = m.found();
    if (m.found()) in.offset_T_m = Eigen::Vector2d(m.x_m, m.y_m);  // D's axes are T's (X_TD = identity)
    in.encoder2_count = encoder_->Count(theta2);
    const control::EndpointFollower::Output out = follower_->Step(in);
    const Eigen::Vector2d drive = out.qd_motion_rad_s + out.dither_rad_s;  // what the drives would get
    const std::string row = std::to_string(rec.frame.index) + "," + data::FormatDouble(rec.frame.time_s) + "," +
                            (in.offset_valid ? "1" : "0") + "," + data::FormatDouble(in.offset_T_m.x()) + "," +
                            data::FormatDouble(in.offset_T_m.y()) + "," + data::FormatDouble(theta2) + "," +
                            std::to_string(in.encoder2_count) + "," + data::FormatDouble(drive.x()) +
                            "," + data::FormatDouble(drive.y()) + "," +
                            data::FormatDouble(out.v_T_m_s.x()) + "," + data::FormatDouble(out.v_T_m_s.y()) + "," +
                            (out.near_singular ? "1" : "0") + "," + (out.speed_limited ? "1" : "0") + "\n";
    std::fputs(row.c_str(), file_);
  }

  void Finish() {
    const bool ok = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!ok || std::rename((path_ + ".part").c_str(), path_.c_str()) != 0) throw OutputError("cannot finish " + path_);
  }

 private:
  std::string path_;
  std::unique_ptr<control::EndpointFollower> follower_;
  std::unique_ptr<control::Encoder> encoder_;
  int theta2_column_ = -1;
  double theta2_rad_ = 0.0;
  std::FILE* file_ = nullptr;
};

const char* kDetectionsHeader =
    "frame,file,found,u_px,v_px,sigma_u_px,sigma_v_px,signal,status,scale_px,binning,d_major_px,d_minor_px,"
    "orientation_rad\n";

std::string DetectionRow(const data::FrameRecord& rec, const vision::SpotMeasurement& m) {
  return std::to_string(rec.frame.index) + "," + CsvCell(rec.file) + "," + (m.found() ? "1" : "0") + "," +
         data::FormatDouble(m.u_px) + "," + data::FormatDouble(m.v_px) + "," +
         data::FormatDouble(std::sqrt(std::max(0.0, m.cov_uu_px2))) + "," +
         data::FormatDouble(std::sqrt(std::max(0.0, m.cov_vv_px2))) + "," + data::FormatDouble(m.signal) + "," +
         vision::ToString(m.status) + "," + data::FormatDouble(m.scale_px) + "," + std::to_string(m.binning) + "," +
         data::FormatDouble(m.d_major_px) + "," + data::FormatDouble(m.d_minor_px) + "," +
         data::FormatDouble(m.orientation_rad) + "\n";
}

// detector.yaml: the detector's name, the keys given with --detector-config,
// those the dataset's manifest supplied, and what the detector resolved on the
// first frame it found (null when it found none).
struct DetectorRecord {
  std::string name;
  YAML::Node given_keys;
  YAML::Node manifest_keys;
  bool resolved = false;
  std::int64_t frame = 0;
  double scale_px = 0.0;
  int binning = 1;

  void Note(const data::FrameRecord& rec, const vision::SpotMeasurement& m) {
    if (resolved || !m.found()) return;
    resolved = true;
    frame = rec.frame.index;
    scale_px = m.scale_px;
    binning = m.binning;
  }

  std::string Yaml() const {
    YAML::Node root(YAML::NodeType::Map);
    root["detector"] = name;
    const std::string plugin = PluginOfDetector(name);
    if (!plugin.empty()) root["plugin"] = plugin;
    root["keys"] = given_keys;
    root["keys_from_manifest"] = manifest_keys;
    if (resolved) {
      YAML::Node first(YAML::NodeType::Map);
      first["frame"] = frame;
      first["scale_px"] = ShortestDouble(scale_px);
      first["binning"] = binning;
      root["first_found"] = first;
    } else {
      root["first_found"] = YAML::Node(YAML::NodeType::Null);
    }
    YAML::Emitter out;
    out << root;
    return "# resolved by beamguide replay; scale_px 0: fixed parameters, binning 1: none\n" +
           std::string(out.c_str()) + "\n";
  }
};

int RunReplay(const ReplayArgs& args) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  LoadDetectorPlugins(args.detector_plugins);
  // source, camera, detector
  data::ReadOptions read;
  read.skip_bad_frames = args.skip_bad_frames;
  auto source = data::Prefetch(data::OpenFrameSource(args.source, read), 32);
  const data::SourceInfo info = source->info();
  vision::CameraModel::Params cam = info.manifest.camera;
  if (!args.camera.empty()) {
    LoadParams(LoadYamlFile(args.camera), args.camera, cam);
    if (cam.width_px != info.manifest.width_px || cam.height_px != info.manifest.height_px) {
      throw ConfigError(args.camera + ": camera is " + std::to_string(cam.width_px) + "x" +
                        std::to_string(cam.height_px) + " but the frames are " +
                        std::to_string(info.manifest.width_px) + "x" + std::to_string(info.manifest.height_px));
    }
  }
  const vision::CameraModel camera(cam);
  YAML::Node config = args.detector_config.empty() ? YAML::Node(YAML::NodeType::Map)
                                                   : YamlMapOption(args.detector_config, "--detector-config", "replay");
  DetectorRecord record{args.detector, YAML::Clone(config), YAML::Node(YAML::NodeType::Map)};
  // what a calibrated system knows about its sensor (a dataset's manifest says it)
  if (info.kind == "dataset") {
    YAML::Node& from = record.manifest_keys;
    if (!config["gain_e_per_adu"]) from["gain_e_per_adu"] = ShortestDouble(info.manifest.gain_e_per_adu);
    if (!config["offset_adu"]) from["offset_adu"] = ShortestDouble(info.manifest.black_level_adu);
    if (!config["read_noise_e"] && info.manifest.read_noise_e > 0.0) {
      from["read_noise_e"] = ShortestDouble(info.manifest.read_noise_e);
    }
    for (const auto& kv : from) config[kv.first.as<std::string>()] = kv.second;
  }
  auto detector = vision::MakeSpotDetector(args.detector, config, camera);
  const TimeBase time_base = ResolveTimeBase(args, info);
  if (args.follower && args.out.empty()) throw ConfigError("replay: --follower needs --out (it writes follower.csv)");

  // outputs: detections.csv.part, renamed when the whole source was read
  std::FILE* csv = stdout;
  std::string csv_path, part_path;
  if (!args.out.empty()) {
    std::error_code ec;
    fs::create_directories(args.out, ec);
    if (ec) throw OutputError(args.out + ": cannot create folder: " + ec.message());
    csv_path = (fs::path(args.out) / "detections.csv").string();
    part_path = csv_path + ".part";
    csv = std::fopen(part_path.c_str(), "wb");
    if (!csv) throw OutputError("cannot open " + part_path + " for writing");
  }
  std::ostream& report = args.out.empty() ? std::cerr : std::cout;
  std::unique_ptr<FollowerLog> follower;
  if (args.follower) follower = std::make_unique<FollowerLog>(args, info, (fs::path(args.out) / "follower.csv").string());
  std::fputs(kDetectionsHeader, csv);

  vision::AccuracyStats stats;
  data::FrameRecord rec;
  std::int64_t frames = 0, found = 0;
  double detect_s = 0.0;
  bool any_truth = false;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_progress = t0;
  try {
    while (source->Next(rec)) {
      if (time_base.period_s > 0.0) rec.frame.time_s = static_cast<double>(rec.frame.index) * time_base.period_s;
      const auto a = std::chrono::steady_clock::now();
      const vision::SpotMeasurement m = detector->Detect(rec.frame);
      const auto b = std::chrono::steady_clock::now();
      const double us = std::chrono::duration<double, std::micro>(b - a).count();
      detect_s += 1e-6 * us;
      ++frames;
      found += m.found() ? 1 : 0;
      if (rec.has_truth) {
        any_truth = true;
        const data::DatasetCondition* c = info.manifest.FindCondition(rec.condition);
        double sd_u = 0.0, sd_v = 0.0;
        if (!data::FrameCrlb(rec.truth, data::NoiseOf(info.manifest, c ? *c : data::DatasetCondition{}), sd_u, sd_v,
                             args.exact_crlb)) {
          sd_u = sd_v = 0.0;
        }
        stats.Add(m, rec.truth, us, sd_u, sd_v);
      }
      std::fputs(DetectionRow(rec, m).c_str(), csv);
      record.Note(rec, m);
      if (follower) follower->Step(rec, m);
      if (!args.quiet && std::chrono::duration<double>(b - last_progress).count() > 0.5) {
        last_progress = b;
        std::cerr << "replay: " << frames << (info.frames > 0 ? "/" + std::to_string(info.frames) : "")
                  << " frames\r" << std::flush;
      }
    }
  } catch (const InputError& e) {
    if (csv != stdout) {
      std::fclose(csv);
      throw InputError(std::string(e.what()) + " [the " + std::to_string(frames) +
                       " detections before it are in " + part_path + "]");
    }
    std::fflush(csv);
    throw;
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (csv != stdout) {
    if (std::fclose(csv) != 0 || std::rename(part_path.c_str(), csv_path.c_str()) != 0) {
      throw OutputError("cannot finish " + csv_path);
    }
  } else {
    std::fflush(stdout);
  }
  if (follower) follower->Finish();

  // summary and statistics
  nlohmann::json j;
  j["source"] = info.path;
  j["source_kind"] = info.kind;
  j["detector"] = args.detector;
  j["frames"] = frames;
  j["found"] = found;
  j["skipped_bad_frames"] = source->skipped();
  j["us_per_frame_detect"] = frames ? 1e6 * detect_s / static_cast<double>(frames) : 0.0;
  j["frames_per_s"] = wall_s > 0 ? static_cast<double>(frames) / wall_s : 0.0;
  j["time_base"] = time_base.text;
  if (any_truth) {
    const vision::AccuracyStats::Summary s = stats.summary();
    j["truth"] = true;
    j["with_spot"] = s.with_spot;
    j["detected"] = s.detected;
    j["bias_u_px"] = s.bias_u_px;
    j["bias_v_px"] = s.bias_v_px;
    j["rmse_u_px"] = s.rmse_u_px;
    j["rmse_v_px"] = s.rmse_v_px;
    j["rmse_px"] = s.rmse_px;
    j["crlb_u_px"] = s.crlb_u_px;
    j["crlb_v_px"] = s.crlb_v_px;
    j["rmse_over_crlb"] = s.rmse_over_crlb;
    j["detection_rate"] = s.detection_rate;
    j["false_detections"] = s.false_detections;
    j["wrong_spot"] = s.wrong_spot;
  } else {
    j["truth"] = false;
  }
  if (!args.out.empty()) {
    WriteFileAtomic((fs::path(args.out) / "stats.json").string(), j.dump(2) + "\n");
    WriteFileAtomic((fs::path(args.out) / "detector.yaml").string(), record.Yaml());
  }
  if (!args.quiet) std::cerr << std::string(40, ' ') << "\r";
  report << "replay: " << frames << " frames from " << info.kind << " " << info.path << ", " << found
         << " found by " << args.detector;
  if (source->skipped() > 0) report << ", " << source->skipped() << " bad frames skipped";
  report << "; " << j["us_per_frame_detect"].get<double>() << " us/frame detect, "
         << j["frames_per_s"].get<double>() << " frames/s; time base: " << time_base.text << "\n";
  if (any_truth) {
    report << "replay: rmse " << j["rmse_px"].get<double>() << " px, bias (" << j["bias_u_px"].get<double>()
           << ", " << j["bias_v_px"].get<double>() << ") px, rmse/crlb " << j["rmse_over_crlb"].get<double>()
           << ", detection rate " << j["detection_rate"].get<double>()
           << ", false detections " << j["false_detections"].get<std::int64_t>() << "\n";
  }
  return 0;
}

const CommandRegistrar kReplay(
    "replay", "Run a spot detector over a dataset, image folder/glob or video", [](CLI::App& sub) {
      auto args = std::make_shared<ReplayArgs>();
      sub.add_option("source", args->source, "dataset folder, image folder, glob ('dir/*.png') or video")
          ->required();
      sub.add_option("--detector", args->detector,
                     "detector name (" + DetectorNamesText() + ", or one a --detector-plugin registers)")
          ->capture_default_str();
      sub.add_option("--detector-config", args->detector_config, "the detector's keys: a YAML file or an inline map ('{window_half_px: 4}')");
      AddDetectorPluginOption(sub, args->detector_plugins);
      sub.add_option("--camera", args->camera, "YAML camera model (for sources without a manifest)");
      sub.add_option("--out", args->out,
                     "folder for detections.csv, stats.json and detector.yaml (default: CSV to stdout)");
      sub.add_flag("--skip-bad-frames", args->skip_bad_frames, "warn about and skip bad frames instead of failing");
      sub.add_flag("--quiet", args->quiet, "no progress on stderr");
      sub.add_flag("--follower", args->follower,
                   "feed the detections to the endpoint follower; log its joint speed references in follower.csv");
      sub.add_flag("--exact-crlb", args->exact_crlb, "exact Poisson x Gaussian CRLB (slow) instead of shifted Poisson");
      sub.add_option("--follower-config", args->follower_config, "YAML EndpointFollower params");
      const auto* theta2 =
          sub.add_option("--theta2-deg", args->theta2_deg, "joint-2 angle for the follower when the source has no theta2_rad")
              ->capture_default_str();
      auto* fps = sub.add_option("--fps", args->fps, "frame rate: frame k at k / F s (replaces the source's times)");
      const auto* period = sub.add_option("--frame-period-s", args->frame_period_s,
                                          "frame period: frame k at k * T s (replaces the source's times)")
                               ->excludes(fps);
      return [args, theta2, fps, period]() {
        RequireFiniteOption(theta2, args->theta2_deg, "replay");
        RequirePositiveFiniteOption(fps, args->fps, "replay");
        RequirePositiveFiniteOption(period, args->frame_period_s, "replay");
        return RunReplay(*args);
      };
    });

}  // namespace
}  // namespace beamguide::apps
