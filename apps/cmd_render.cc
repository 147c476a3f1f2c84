// `beamguide render --scenario FILE --out DIR`: runs the light path of the
// paper open loop (path program -> beam manipulator -> beam ray -> detector at
// a given tip pose) and writes what the end-effector detector sees:
//   camera:    frame_NNNNNN.png (16-bit, raw ADU), preview_NNNNNN.png (8-bit,
//              contrast-stretched, with --preview), truth.csv
//   psd, quad: samples.csv (four electrode currents and the truth)
// plus resolved.yaml, the scenario with every default written out.
// Bad scenario keys or values: exit 2; unreadable files or folders: exit 3.
#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/option_checks.h"
#include "beamguide/common/atomic_file.h"
#include "beamguide/common/config_reader.h"
#include "beamguide/common/rng.h"
#include "beamguide/guidance/beam_manipulator.h"
#include "beamguide/guidance/path_program.h"
#include "beamguide/sim/optics/beam_hit.h"
#include "beamguide/sim/optics/camera_renderer.h"
#include "beamguide/sim/optics/electrode_renderers.h"

namespace beamguide::apps {
namespace {

constexpr double kPi = 3.14159265358979323846;

// the true tip pose over time: a fixed pose, a drift and a vibration along y_T
struct TipSpec {
  std::array<double, 3> position_m{0.6, 0.3, 0.0};
  std::array<double, 3> velocity_m_per_s{0.0, 0.0, 0.0};
  double yaw_rad = 0.0;    // x_T direction in the work plane
  double roll_rad = 0.0;   // small tilts of the detector (link bending)
  double pitch_rad = 0.0;
  double vibration_amplitude_m = 0.0;  // along y_T (the flexible axis)
  double vibration_frequency_hz = 6.0;

  template <class V>
  void VisitFields(V& v) {
    v("position_m", position_m);
    v("velocity_m_per_s", velocity_m_per_s);
    v.Angle("yaw_deg", yaw_rad);
    v.Angle("roll_deg", roll_rad);
    v.Angle("pitch_deg", pitch_rad);
    v("vibration_amplitude_m", vibration_amplitude_m);
    v("vibration_frequency_hz", vibration_frequency_hz);
  }
  void Validate() const {
    for (int i = 0; i < 3; ++i) {
      RequireFinite(position_m[i], "tip.position_m");
      RequireFinite(velocity_m_per_s[i], "tip.velocity_m_per_s");
    }
    RequireNonNegative(vibration_amplitude_m, "tip.vibration_amplitude_m");
    RequireNonNegative(vibration_frequency_hz, "tip.vibration_frequency_hz");
  }
  Eigen::Isometry3d Pose(double t) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()) *
                  Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()))
                     .toRotationMatrix();
    const Eigen::Vector3d p(position_m[0], position_m[1], position_m[2]);
    const Eigen::Vector3d v(velocity_m_per_s[0], velocity_m_per_s[1], velocity_m_per_s[2]);
    const double wobble = vibration_amplitude_m * std::sin(2.0 * kPi * vibration_frequency_hz * t);
    X.translation() = p + v * t + wobble * X.linear().col(1);
    return X;
  }
};

struct Scenario {
  std::uint64_t seed = 1;
  std::string detector = "camera";  // camera, psd or quad_cell
  int frames = 8;
  double step_s = 1e-4;             // beam manipulator integration step
  std::array<double, 2> beam_offset_m{0.0, 0.0};  // without a program: beam held here from the tip
  TipSpec tip;
  guidance::BeamManipulator::Params beam_manipulator;
  sim::CameraRenderer::Params camera_renderer;
  sim::PsdRenderer::Params psd;
  sim::QuadCellRenderer::Params quad_cell;
  YAML::Node program;

  template <class V>
  void VisitFields(V& v) {
    v("seed", seed);
    v("detector", detector);
    v("frames", frames);
    v("step_s", step_s);
    v("beam_offset_m", beam_offset_m);
    v.Child("tip", tip);
    v.Child("beam_manipulator", beam_manipulator);
    v.Child("camera_renderer", camera_renderer);
    v.Child("psd", psd);
    v.Child("quad_cell", quad_cell);
    v("program", program);
  }
  void Validate() const {
    if (detector != "camera" && detector != "psd" && detector != "quad_cell") {
      throw ConfigError("detector must be camera, psd or quad_cell (got '" + detector + "')");
    }
    if (frames < 1 || frames > 100000) throw ConfigError("frames must be in [1, 100000]");
    RequireInRange(step_s, 1e-7, 1e-2, "step_s");
    tip.Validate();
    beam_manipulator.Validate();
    camera_renderer.Validate();
    psd.Validate();
    quad_cell.Validate();
  }
};

struct RenderOptions {
  std::string scenario;
  std::string out;
  int frames = -1;
  std::vector<std::string> sets;
  bool preview = false;
};

std::string Csv(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

void WritePng(const std::string& path, const cv::Mat& img) {
  std::vector<unsigned char> buf;
  if (!cv::imencode(".png", img, buf)) throw InputError("cannot encode " + path);
  WriteFileAtomic(path, std::string(buf.begin(), buf.end()));
}

// the frame stretched from its median to its maximum, for a person to look at
cv::Mat Preview(const cv::Mat& img16) {
  std::vector<std::uint16_t> v(img16.begin<std::uint16_t>(), img16.end<std::uint16_t>());
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  double lo = v[v.size() / 2], hi = 0;
  cv::minMaxLoc(img16, nullptr, &hi);
  if (hi <= lo) hi = lo + 1;
  cv::Mat out;
  img16.convertTo(out, CV_8U, 255.0 / (hi - lo), -lo * 255.0 / (hi - lo));
  return out;
}

int RunRender(const RenderOptions& o) {
  YAML::Node root = LoadYamlFile(o.scenario);  // missing file: InputError (exit 3)
  if (!root || !root.IsMap()) throw ConfigError(o.scenario + ": expected a map of keys");
  for (const auto& s : o.sets) ApplyOverride(root, s);
  Scenario sc;
  try {
    LoadParams(root, o.scenario, sc);
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    throw ConfigError(msg.rfind(o.scenario, 0) == 0 ? msg : o.scenario + ": " + msg);
  }
  if (o.frames > 0) sc.frames = o.frames;

  // the program: from the scenario, or a beam held at an offset from the tip
  const Eigen::Isometry3d X0 = sc.tip.Pose(0.0);
  const Eigen::Vector2d held = X0.translation().head<2>() +
                               X0.linear().topLeftCorner<2, 2>() * Eigen::Vector2d(sc.beam_offset_m[0], sc.beam_offset_m[1]);
  guidance::PathProgram program = (sc.program && !sc.program.IsNull()) ? guidance::PathProgram::FromYaml(sc.program, o.scenario + ": program")
                                             : guidance::PathProgram(held).Dwell(1e9);

  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec || !std::filesystem::is_directory(o.out)) throw OutputError("cannot create output folder " + o.out);
  {
    YAML::Emitter em;
    YAML::Node resolved = SaveParams(sc);
    resolved["frames"] = sc.frames;
    em << resolved;
    WriteFileAtomic(o.out + "/resolved.yaml", std::string(em.c_str()) + "\n");
  }

  guidance::BeamManipulator beam(sc.beam_manipulator);
  beam.Reset(program.Sample(0.0).p_W);
  Rng root_rng(sc.seed);
  Rng noise = root_rng.Split("render.noise");
  double t_now = 0.0;
  // advances the beam to time t and returns where it meets the detector
  auto beam_at = [&](double t, const sim::DetectorGeometry& g) {
    guidance::BeamRay ray = beam.ray();
    while (t_now + 0.5 * sc.step_s < t) {
      const double dt = std::min(sc.step_s, t - t_now);
      ray = beam.Step(dt, program.Sample(t_now + dt));
      t_now += dt;
    }
    return sim::IntersectBeam(ray, sc.tip.Pose(t), g);
  };

  std::ostringstream csv;
  if (sc.detector == "camera") {
    const sim::CameraRenderer cam(sc.camera_renderer, root_rng.Split("camera.fixed_pattern"));
    const sim::DetectorGeometry g = cam.geometry();
    csv << "index,time_s,file,beam_on,on_active_area,u_px,v_px,x_m,y_m,signal_e,sigma_u_px,sigma_v_px,"
           "incidence_deg,saturated_pixels,substeps\n";
    sim::CameraRender r;
    for (int k = 0; k < sc.frames; ++k) {
      const sim::FrameTiming tm = cam.Timing(k);
      const sim::BeamHit a = beam_at(tm.start_s, g);
      const sim::BeamHit b = beam_at(tm.end_s, g);
      cam.RenderInto(a, b, k, tm.mid_s, noise, r);
      char name[64];
      std::snprintf(name, sizeof name, "frame_%06d.png", k);
      WritePng(o.out + "/" + name, r.frame.image);
      if (o.preview) {
        char pname[64];
        std::snprintf(pname, sizeof pname, "preview_%06d.png", k);
        WritePng(o.out + "/" + pname, Preview(r.frame.image));
      }
      const auto& t = r.truth;
      csv << k << "," << Csv(tm.mid_s) << "," << name << "," << t.beam_on << "," << t.on_active_area << ","
          << Csv(t.u_px) << "," << Csv(t.v_px) << "," << Csv(t.x_m) << "," << Csv(t.y_m) << "," << Csv(t.signal_e)
          << "," << Csv(t.sigma_u_px) << "," << Csv(t.sigma_v_px) << "," << Csv(t.incidence_rad * 180.0 / kPi) << ","
          << r.saturated_pixels << "," << r.substeps << "\n";
    }
    WriteFileAtomic(o.out + "/truth.csv", csv.str());
    std::printf("render: %d frames %dx%d (%d-bit) -> %s/frame_*.png, truth.csv\n", sc.frames,
                sc.camera_renderer.camera.width_px, sc.camera_renderer.camera.height_px,
                sc.camera_renderer.bit_depth, o.out.c_str());
    return 0;
  }
  // PSD or quad cell: one sample per sample period
  const bool is_psd = sc.detector == "psd";
  const sim::PsdRenderer psd(sc.psd);
  const sim::QuadCellRenderer quad(sc.quad_cell);
  const sim::DetectorGeometry g = is_psd ? psd.geometry() : quad.geometry();
  const double period = is_psd ? sc.psd.diode.sample_period_s : sc.quad_cell.diode.sample_period_s;
  csv << (is_psd ? "index,time_s,x1_a,x2_a,y1_a,y2_a," : "index,time_s,a_a,b_a,c_a,d_a,")
      << "beam_on,on_active_area,x_m,y_m,signal_e,sigma_x_m,sigma_y_m,incidence_deg\n";
  for (int k = 0; k < sc.frames; ++k) {
    const double t = k * period;
    const sim::BeamHit h = beam_at(t, g);
    const sim::ElectrodeRender r = is_psd ? psd.Sample(h, k, t, noise) : quad.Sample(h, k, t, noise);
    csv << k << "," << Csv(t);
    for (double c : r.sample.current_a) csv << "," << Csv(c);
    const auto& tr = r.truth;
    csv << "," << tr.beam_on << "," << tr.on_active_area << "," << Csv(tr.x_m) << "," << Csv(tr.y_m) << ","
        << Csv(tr.signal_e) << "," << Csv(r.sigma_x_m) << "," << Csv(r.sigma_y_m) << ","
        << Csv(tr.incidence_rad * 180.0 / kPi) << "\n";
  }
  WriteFileAtomic(o.out + "/samples.csv", csv.str());
  std::printf("render: %d %s samples -> %s/samples.csv\n", sc.frames, sc.detector.c_str(), o.out.c_str());
  return 0;
}

const CommandRegistrar kRender(
    "render", "Render what the end-effector detector sees (frames or electrode samples, with ground truth)",
    [](CLI::App& sub) {
      auto opts = std::make_shared<RenderOptions>();
      sub.add_option("--scenario", opts->scenario, "render scenario YAML (see sim/optics/examples/)")->required();
      sub.add_option("--out", opts->out, "output folder (created)")->required();
      const auto* frames = sub.add_option("--frames", opts->frames, "number of frames or samples (overrides the scenario)");
      sub.add_option("--set", opts->sets, "override a scenario key, key.path=value (repeatable)");
      sub.add_flag("--preview", opts->preview, "also write 8-bit contrast-stretched previews");
      return [opts, frames]() {
        RequireAtLeast(frames, opts->frames, 1, "render");
        return RunRender(*opts);
      };
    });

}  // namespace
}  // namespace beamguide::apps
