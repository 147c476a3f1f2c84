#include "beamguide/sim/loop/paper_facts.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "beamguide/common/config_reader.h"
#include "beamguide/guidance/beam_manipulator.h"
#include "beamguide/sim/optics/camera_renderer.h"

namespace beamguide::sim {

namespace {

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// "1" when both values agree, else "1 / 2"
std::string OneOrBoth(double a, double b) { return a == b ? Num(a) : Num(a) + " / " + Num(b); }

double LoadForceN(const Scenario& s) {
  for (const auto& d : s.disturbances) {
    if (d.type == "step") return std::hypot(d.force_n[0], d.force_n[1]);
  }
  return NAN;
}

}  // namespace

PaperFacts CollectPaperFacts(const std::vector<PaperRun>& runs) {
  const Scenario& endpoint = FindPaperRun(runs, PaperRunId::kImpulseEndpoint).loaded;
  const Scenario& joint = FindPaperRun(runs, PaperRunId::kImpulseJoint).loaded;
  const Scenario& load = FindPaperRun(runs, PaperRunId::kLoadJoint).loaded;
  const Scenario& tolerance = FindPaperRun(runs, PaperRunId::kToleranceJoint).loaded;
  PaperFacts f;
  f["first_mode_hz"] = Num(endpoint.arm.plant.link2.first_mode_hz);
  f["mirror_tau_s"] = Num(endpoint.guidance.manipulator.tau_s);
  const CameraRenderer::Params& camera = endpoint.sensor.camera;
  f["sensor"] = endpoint.sensor.type;
  f["camera_width_px"] = std::to_string(camera.camera.width_px);
  f["camera_height_px"] = std::to_string(camera.camera.height_px);
  f["frame_period_ms"] = Num(camera.frame_period_s * 1e3);
  f["detector"] = endpoint.detector_name();
  f["encoder2_counts"] = std::to_string(endpoint.arm.plant.joint2.encoder.counts_per_rev);
  f["joint_encoder_counts"] =
      OneOrBoth(joint.arm.plant.joint1.encoder.counts_per_rev, joint.arm.plant.joint2.encoder.counts_per_rev);
  f["settle_band_mm"] = Num(joint.metrics.settle_band_m * 1e3);
  f["notch_hz"] = Num(endpoint.controller.follower.Scheduled().mode_hz);
  f["notch_q"] = Num(endpoint.controller.follower.bandpass_q);
  f["dither_hz"] = Num(endpoint.controller.follower.dither_hz);
  f["load_n"] = Num(LoadForceN(load));
  f["link_error_mm"] =
      OneOrBoth(tolerance.arm.plant.geometry.link1_length_error_m * 1e3, tolerance.arm.plant.geometry.link2_length_error_m * 1e3);
  f["joint2_zero_deg"] = Num(tolerance.arm.plant.geometry.joint2_zero_offset_rad * 180.0 / M_PI);
  return f;
}

std::string FillFacts(const std::string& text, const PaperFacts& facts) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t open = text.find('{', i);
    if (open == std::string::npos) {
      out += text.substr(i);
      break;
    }
    const std::size_t close = text.find('}', open);
    if (close == std::string::npos) throw std::logic_error("paper: unclosed { in \"" + text + "\"");
    const std::string name = text.substr(open + 1, close - open - 1);
    const auto it = facts.find(name);
    if (it == facts.end()) throw std::logic_error("paper: no fact {" + name + "} for \"" + text + "\"");
    out += text.substr(i, open - i) + it->second;
    i = close + 1;
  }
  return out;
}

}  // namespace beamguide::sim
