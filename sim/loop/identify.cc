#include "beamguide/sim/loop/identify.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "beamguide/common/atomic_file.h"
#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"
#include "beamguide/common/revision.h"
#include "beamguide/control/encoder.h"
#include "beamguide/control/endpoint_follower.h"
#include "beamguide/control/kinematics.h"
#include "beamguide/sim/arm/arm_plant.h"
#include "beamguide/sim/optics/camera_renderer.h"
#include "beamguide/sim/loop/json_number.h"

namespace beamguide::sim {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// Complex amplitude X of x(t) = a + b t + Re(X exp(j w t)), least squares.
std::complex<double> FitSinusoid(const std::vector<double>& t, const std::vector<double>& x, double w) {
  Eigen::MatrixXd A(static_cast<Eigen::Index>(t.size()), 4);
  Eigen::VectorXd b(static_cast<Eigen::Index>(t.size()));
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    A(r, 0) = 1.0;
    A(r, 1) = t[i] - t.front();
    A(r, 2) = std::cos(w * t[i]);
    A(r, 3) = std::sin(w * t[i]);
    b(r) = x[i];
  }
  const Eigen::Vector4d c = A.colPivHouseholderQr().solve(b);
  // Re(X e^{jwt}) = Xr cos - Xi sin
  return {c(2), -c(3)};
}

// One stepped sine: the tip velocity per commanded velocity at f.
std::complex<double> MeasureOneFrequency(const Scenario& s, const FrequencyResponseParams& p, double f_hz) {
  ArmPlant plant(s.arm.plant);
  const control::NominalModel model = s.NominalModel();
  const control::Encoder encoder2(model.encoder2);
  const ArmState initial = plant.State();
  const Eigen::Vector2d axis_T = p.axis == 0 ? Eigen::Vector2d::UnitX() : Eigen::Vector2d::UnitY();
  const Eigen::Vector2d axis_W = control::ToolToWorld(initial.q_rad.sum(), axis_T);
  const Eigen::Vector2d p0 = initial.X_WT.translation().head<2>();

  const double w = kTwoPi * f_hz;
  const double dt = s.control_period_s;
  const double measure_s = std::max(p.min_measure_s, p.measure_periods / f_hz);
  const double fit_s = std::ceil(measure_s * f_hz) / f_hz;  // whole periods
  const auto settle_ticks = static_cast<long>(std::ceil(p.settle_s / dt));
  const auto fit_ticks = static_cast<long>(std::ceil(fit_s / dt));
  std::vector<double> t, x;
  t.reserve(static_cast<std::size_t>(fit_ticks));
  x.reserve(static_cast<std::size_t>(fit_ticks));
  for (long k = 0; k < settle_ticks + fit_ticks; ++k) {
    const ArmState st = plant.State();
    const double time_s = static_cast<double>(k) * dt;
    if (k >= settle_ticks) {
      t.push_back(time_s);
      x.push_back((st.X_WT.translation().head<2>() - p0).dot(axis_W));
    }
    // what EndpointFollower sends: Eq. (1) with theta2 from the coarse encoder
    const double theta2 = encoder2.Angle(st.encoder2_counts);
    const Eigen::Vector2d v_T = (p.bias_speed_m_s + p.amplitude_m_s * std::sin(w * time_s)) * axis_T;
    const Eigen::Vector2d qd =
        control::Eq1ToolRateToJointRate(model.geometry, std::sin(theta2), std::cos(theta2), v_T);
    plant.SetJointSpeedReference(qd.x(), qd.y());
    plant.Advance(dt);
  }
  const std::complex<double> X = FitSinusoid(t, x, w);
  const std::complex<double> V(0.0, -p.amplitude_m_s);  // A sin(wt) = Re(-jA e^{jwt})
  return std::complex<double>(0.0, w) * X / V;
}


}  // namespace

void FrequencyResponseParams::Validate() const {
  if (axis != 0 && axis != 1) throw ConfigError("identify: axis must be x or y");
  RequirePositive(amplitude_m_s, "identify.amplitude_m_s");
  RequireNonNegative(bias_speed_m_s, "identify.bias_speed_m_s");
  RequirePositive(min_frequency_hz, "identify.min_frequency_hz");
  if (!(max_frequency_hz > min_frequency_hz)) throw ConfigError("identify: max_frequency_hz must exceed min_frequency_hz");
  if (points < 2) throw ConfigError("identify: points must be at least 2");
  RequireNonNegative(settle_s, "identify.settle_s");
  if (measure_periods < 1) throw ConfigError("identify: measure_periods must be at least 1");
  RequirePositive(min_measure_s, "identify.min_measure_s");
}

double MeasurementDelay(const Scenario& s) {
  if (s.sensor.type == "camera") {
    const CameraRenderer::Params& cam = s.sensor.camera;
    return 0.5 * cam.exposure_s + cam.readout_latency_s + s.control_period_s;
  }
  return s.control_period_s;
}

LoopMargins ComputeMargins(const std::vector<FrequencyResponsePoint>& pts) {
  LoopMargins m;
  m.gain_margin_db = std::numeric_limits<double>::infinity();
  m.phase_margin_deg = std::numeric_limits<double>::infinity();
  for (const auto& p : pts) {
    if (p.frequency_hz >= 1.0 && std::abs(p.h) > m.resonance_gain) {
      m.resonance_gain = std::abs(p.h);
      m.resonance_hz = p.frequency_hz;
    }
    if (std::abs(p.sensitivity) > m.peak_sensitivity) {
      m.peak_sensitivity = std::abs(p.sensitivity);
      m.peak_sensitivity_hz = p.frequency_hz;
    }
  }
  // crossings between neighbouring points, interpolated in log frequency
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const auto& a = pts[i - 1];
    const auto& b = pts[i];
    const double la = std::log(std::abs(a.loop)), lb = std::log(std::abs(b.loop));
    if ((la > 0.0) != (lb > 0.0)) {  // |L| = 1
      const double u = la / (la - lb);
      const double f = std::exp(std::log(a.frequency_hz) + u * std::log(b.frequency_hz / a.frequency_hz));
      const std::complex<double> l = a.loop + u * (b.loop - a.loop);
      const double margin = 180.0 + std::arg(l) * 180.0 / M_PI;
      ++m.crossovers;
      if (margin < m.phase_margin_deg) {
        m.phase_margin_deg = margin;
        m.crossover_hz = f;
      }
    }
    // arg L = -180 deg: L crosses the negative real axis
    if (a.loop.imag() * b.loop.imag() < 0.0) {
      const double u = a.loop.imag() / (a.loop.imag() - b.loop.imag());
      const double re = a.loop.real() + u * (b.loop.real() - a.loop.real());
      if (re < 0.0) {
        const double f = std::exp(std::log(a.frequency_hz) + u * std::log(b.frequency_hz / a.frequency_hz));
        const double gm = -20.0 * std::log10(-re);
        if (gm < m.gain_margin_db) {
          m.gain_margin_db = gm;
          m.phase_crossover_hz = f;
        }
      }
    }
  }
  if (!pts.empty()) m.loop_gain_at_top = std::abs(pts.back().loop);
  return m;
}

ResonanceFit FitResonance(const std::vector<FrequencyResponsePoint>& pts, double resonance_hz) {
  ResonanceFit best;
  if (resonance_hz <= 0.0) return best;
  std::vector<const FrequencyResponsePoint*> used;
  for (const auto& p : pts) {
    if (p.frequency_hz <= 3.0 * resonance_hz) used.push_back(&p);
  }
  const auto cost = [&](double f0, double z) {
    const double w = 2 * M_PI * f0;
    double sum = 0.0;
    for (const auto* p : used) {
      const std::complex<double> s(0.0, 2 * M_PI * p->frequency_hz);
      sum += std::norm(p->h - w * w / (s * s + 2.0 * z * w * s + w * w));
    }
    return sum;
  };
  // a grid around the peak, then two finer grids around the best point
  double f0 = resonance_hz, z = 0.5, span_f = 0.5 * resonance_hz, span_z = 0.49;
  double best_cost = cost(f0, z);
  for (int level = 0; level < 3; ++level) {
    const double cf = f0, cz = z;
    for (int i = -40; i <= 40; ++i) {
      for (int k = -40; k <= 40; ++k) {
        const double fi = cf + span_f * i / 40.0, zk = cz + span_z * k / 40.0;
        if (fi <= 0.0 || zk <= 0.0) continue;
        const double c = cost(fi, zk);
        if (c < best_cost) best_cost = c, f0 = fi, z = zk;
      }
    }
    span_f /= 20.0;
    span_z /= 20.0;
  }
  best.frequency_hz = f0;
  best.damping_ratio = z;
  best.rms_residual = used.empty() ? 0.0 : std::sqrt(best_cost / static_cast<double>(used.size()));
  return best;
}

FrequencyResponse MeasureFrequencyResponse(const Scenario& s, const FrequencyResponseParams& params) {
  params.Validate();
  if (params.max_frequency_hz >= 0.25 / s.control_period_s) {
    throw ConfigError("identify: max_frequency_hz must stay below a quarter of the control rate (" +
                      std::to_string(0.25 / s.control_period_s) + " Hz for " + s.source + ")");
  }
  FrequencyResponse r;
  r.params = params;
  r.delay_s = params.delay_s >= 0.0 ? params.delay_s : MeasurementDelay(s);
  const double ratio = std::log(params.max_frequency_hz / params.min_frequency_hz);
  for (int i = 0; i < params.points; ++i) {
    FrequencyResponsePoint pt;
    pt.frequency_hz = params.min_frequency_hz * std::exp(ratio * i / (params.points - 1));
    const double w = kTwoPi * pt.frequency_hz;
    pt.h = MeasureOneFrequency(s, params, pt.frequency_hz);
    pt.plant = pt.h / std::complex<double>(0.0, w);
    pt.controller = control::FollowerFeedbackResponse(s.controller.follower, s.control_period_s, params.axis, pt.frequency_hz);
    pt.loop = pt.controller * pt.plant * std::polar(1.0, -w * r.delay_s);
    pt.sensitivity = 1.0 / (1.0 + pt.loop);
    r.points.push_back(pt);
  }
  r.margins = ComputeMargins(r.points);
  r.fit = FitResonance(r.points, r.margins.resonance_hz);
  return r;
}

void WriteFrequencyResponse(const std::string& dir, const Scenario& s, const FrequencyResponse& r) {
  std::ostringstream csv;
  csv.precision(9);
  csv << "frequency_hz,h_gain,h_phase_deg,plant_gain_m_per_m_s,plant_phase_deg,controller_gain_per_s,"
         "controller_phase_deg,loop_gain,loop_phase_deg,sensitivity_gain\n";
  const auto deg = [](std::complex<double> c) { return std::arg(c) * 180.0 / M_PI; };
  for (const auto& p : r.points) {
    csv << p.frequency_hz << ',' << std::abs(p.h) << ',' << deg(p.h) << ',' << std::abs(p.plant) << ','
        << deg(p.plant) << ',' << std::abs(p.controller) << ',' << deg(p.controller) << ',' << std::abs(p.loop)
        << ',' << deg(p.loop) << ',' << std::abs(p.sensitivity) << '\n';
  }
  const LoopMargins& m = r.margins;
  nlohmann::json j;
  j["beamguide"] = {{"version", BuildVersion()}, {"revision", BuildRevision()}};
  j["scenario"] = s.name;
  j["axis"] = r.params.axis == 0 ? "x" : "y";
  j["amplitude_m_s"] = r.params.amplitude_m_s;
  j["bias_speed_m_s"] = r.params.bias_speed_m_s;
  j["delay_s"] = r.delay_s;
  {
    // the law as it runs: after the flexible axis' frequency scaling
    const control::EndpointFollower::Params& given = s.controller.follower;
    const control::EndpointFollower::Params f = given.Scheduled();
    const bool x = r.params.axis == 0;
    j["follower"] = {{"kp_per_s", x ? f.kp_x_per_s : f.kp_y_per_s},
                     {"ki_per_s2", x ? f.ki_x_per_s2 : f.ki_y_per_s2},
                     {"damping_gain_per_s", x ? f.damping_gain_x_per_s : f.damping_gain_y_per_s},
                     {"mode_hz", f.mode_hz},
                     {"bandpass_q", f.bandpass_q},
                     {"schedule_ratio", given.ScheduleRatio()}};
  }
  j["resonance_hz"] = m.resonance_hz;
  j["resonance_gain"] = m.resonance_gain;
  j["fit"] = {{"frequency_hz", r.fit.frequency_hz},
              {"damping_ratio", r.fit.damping_ratio},
              {"rms_residual", r.fit.rms_residual}};
  j["crossover_hz"] = JsonNumber(m.crossover_hz);
  j["phase_margin_deg"] = JsonNumber(m.phase_margin_deg);
  j["crossovers"] = m.crossovers;
  j["loop_gain_at_top"] = m.loop_gain_at_top;
  j["phase_crossover_hz"] = JsonNumber(m.phase_crossover_hz);
  j["gain_margin_db"] = JsonNumber(m.gain_margin_db);
  j["peak_sensitivity"] = m.peak_sensitivity;
  j["peak_sensitivity_hz"] = m.peak_sensitivity_hz;
  WriteFileAtomic(dir + "/frf.csv", csv.str());
  WriteFileAtomic(dir + "/loop.json", j.dump(2) + "\n");
}

}  // namespace beamguide::sim
