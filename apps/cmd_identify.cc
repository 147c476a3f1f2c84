// `beamguide identify SCENARIO --out DIR`: the frequency response of one tool
// axis of the scenario's arm (stepped sines in the Bullet plant), the loop it
// makes with the scenario's follower gains, and its margins
// (sim/loop/identify.h). For designing the flexible-axis compensator.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "apps/command.h"
#include "apps/plots.h"
#include "apps/option_checks.h"
#include "beamguide/common/atomic_file.h"
#include "beamguide/sim/loop/identify.h"
#include "beamguide/sim/loop/run_folder.h"
#include "beamguide/sim/loop/scenario.h"

namespace beamguide::apps {
namespace {

struct IdentifyOptions {
  std::string scenario;
  std::string out;
  std::vector<std::string> overrides;
  std::string axis = "y";
  sim::FrequencyResponseParams p;
  bool no_plots = false;
};

int Identify(IdentifyOptions o) {
  const sim::Scenario scenario = sim::LoadScenario(o.scenario, o.overrides);
  PrepareOutputFolder(o.out, "output folder");  // before the measurement, not after
  o.p.axis = o.axis == "x" ? 0 : 1;
  std::fprintf(stderr, "%s: %d stepped sines on tool axis %s ...\n", scenario.name.c_str(), o.p.points,
               o.axis.c_str());
  const sim::FrequencyResponse r = sim::MeasureFrequencyResponse(scenario, o.p);
  sim::WriteFrequencyResponse(o.out, scenario, r);
  if (!o.no_plots) PlotFolder("plot_frf.py", o.out);
  const sim::LoopMargins& m = r.margins;
  std::printf("%s, tool axis %s (amplitude %.4g m/s, bias %.4g m/s, delay %.2f ms)\n", scenario.name.c_str(),
              o.axis.c_str(), o.p.amplitude_m_s, o.p.bias_speed_m_s, 1e3 * r.delay_s);
  std::printf("  arm resonance (peak |H|)   %8.3f Hz  (|H| = %.2f)\n", m.resonance_hz, m.resonance_gain);
  std::printf("  2nd-order fit              %8.3f Hz  damping %.3f  (RMS residual %.3f)\n", r.fit.frequency_hz,
              r.fit.damping_ratio, r.fit.rms_residual);
  if (m.crossover_hz > 0) std::printf("  gain crossover             %8.3f Hz\n", m.crossover_hz);
  if (std::isfinite(m.phase_margin_deg)) std::printf("  phase margin               %8.1f deg\n", m.phase_margin_deg);
  if (std::isfinite(m.gain_margin_db))
    std::printf("  gain margin                %8.1f dB at %.3f Hz\n", m.gain_margin_db, m.phase_crossover_hz);
  std::printf("  peak sensitivity |S|       %8.2f at %.3f Hz\n", m.peak_sensitivity, m.peak_sensitivity_hz);
  if (m.loop_gain_at_top > 1.0) {
    std::printf("  warning: |L| = %.2f at %.3g Hz, the top of the sweep: the crossover lies above it; raise --max-hz\n",
                m.loop_gain_at_top, r.points.back().frequency_hz);
  }
  std::printf("folder: %s\n", o.out.c_str());
  return 0;
}

const CommandRegistrar kIdentify(
    "identify", "Measure a tool axis' frequency response and the follower's loop margins", [](CLI::App& app) {
      auto o = std::make_shared<IdentifyOptions>();
      app.add_option("scenario", o->scenario, "Scenario YAML file (arm block and follower gains)")
          ->required()
          ->check(CLI::ExistingFile);
      app.add_option("--out", o->out, "Folder for frf.csv, loop.json and bode.png")->required();
      app.add_option("--set", o->overrides, "Override a scenario key: key.path=value (repeatable)");
      app.add_option("--axis", o->axis, "Tool axis: x (along link 2) or y (the flexible axis)")
          ->check(CLI::IsMember({"x", "y"}));
      app.add_option("--amplitude-m-s", o->p.amplitude_m_s, "Sine amplitude of the tool speed command");
      app.add_option("--bias-speed-m-s", o->p.bias_speed_m_s,
                     "Constant tool speed under the sine (above the amplitude: the drive slides one way)");
      app.add_option("--min-hz", o->p.min_frequency_hz, "Lowest frequency");
      app.add_option("--max-hz", o->p.max_frequency_hz, "Highest frequency");
      app.add_option("--points", o->p.points, "Frequencies, log-spaced");
      const auto* delay = app.add_option("--delay-s", o->p.delay_s, "Measurement delay in the loop (default: from the sensor)");
      app.add_flag("--no-plots", o->no_plots, "Do not make bode.png");
      return [o, delay]() {
        RequireFiniteOption(delay, o->p.delay_s, "identify", /*non_negative=*/true);
        return Identify(*o);
      };
    });

}  // namespace
}  // namespace beamguide::apps
