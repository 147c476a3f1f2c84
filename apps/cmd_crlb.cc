// `beamguide crlb`: the Cramér-Rao bound for locating a Gaussian spot on a
// pixel sensor (vision/crlb.h), for a camera a user describes on the command line.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "beamguide/common/errors.h"
#include "beamguide/vision/crlb.h"

namespace beamguide::apps {
namespace {

struct CrlbOptions {
  vision::CrlbSpot spot;
  std::string noise = "exact";
  bool json = false;
};

int RunCrlb(const CrlbOptions& o) {
  vision::CrlbNoise noise = vision::CrlbNoise::kExact;
  if (o.noise == "shifted-poisson") noise = vision::CrlbNoise::kShiftedPoisson;
  else if (o.noise == "poisson") noise = vision::CrlbNoise::kPoissonOnly;
  else if (o.noise != "exact") throw ConfigError("--noise: '" + o.noise + "' is not one of exact, shifted-poisson, poisson");
  const vision::CrlbResult r = vision::PixelGaussianCrlb(o.spot, noise);
  if (o.json) {
    const nlohmann::json j = {{"sd_u_px", r.sd_u_px},       {"sd_v_px", r.sd_v_px},
                              {"cov_uv_px2", r.cov_uv_px2}, {"sd_signal_e", r.sd_signal_e},
                              {"sd_background_e", r.sd_background_e}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("CRLB (%s noise): sd_u %.6g px, sd_v %.6g px, sd_signal %.6g e-, sd_background %.6g e-\n",
                o.noise.c_str(), r.sd_u_px, r.sd_v_px, r.sd_signal_e, r.sd_background_e);
  }
  return 0;
}

const CommandRegistrar kCrlb("crlb", "Cramér-Rao bound of a Gaussian spot's centre on a pixel sensor",
                             [](CLI::App& app) {
                               auto o = std::make_shared<CrlbOptions>();
                               app.add_option("--sigma-px", o->spot.sigma_px, "Spot Gaussian sigma");
                               app.add_option("--signal-e", o->spot.signal_e, "Photo-electrons in the spot");
                               app.add_option("--background-e", o->spot.background_e, "Background e- per pixel");
                               app.add_option("--read-noise-e", o->spot.read_noise_e, "Read noise, e- rms");
                               app.add_option("--u-px", o->spot.u_px, "Spot centre u (its sub-pixel phase matters)");
                               app.add_option("--v-px", o->spot.v_px, "Spot centre v");
                               app.add_option("--half-window-px", o->spot.half_window_px, "Window half-width");
                               app.add_option("--noise", o->noise, "exact, shifted-poisson or poisson");
                               app.add_flag("--json", o->json, "Print JSON");
                               return [o]() { return RunCrlb(*o); };
                             });

}  // namespace
}  // namespace beamguide::apps
