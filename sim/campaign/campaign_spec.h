// A campaign file: what a sweep of scenarios varies (docs/campaigns.md).
//
//   scenario: impulse_endpoint.yaml   # beside this file, else a shipped scenario
//   seed: 1                           # every run's seed derives from it
//   seeds_per_point: 2
//   set: [duration_s=1.0]             # overrides of every run (--set syntax)
//   variants:                         # at least one; a variant may name its own scenario
//     - {name: endpoint, scenario: impulse_endpoint.yaml, set: []}
//     - {name: joint, scenario: impulse_joint.yaml}
//   grid:                             # full factorial, the first axis slowest
//     - {key: arm.link2.first_mode_hz, values: [4, 6, 8]}
//   heatmaps:                         # optional; default: y = grid[0], x = grid[1]
//     - {x: arm.initial_q2_deg, y: arm.link2.first_mode_hz, over_others: worst}
//   samples:                          # random points, each crossed with every grid point
//     count: 20
//     seed: 7
//     keys:
//       - {key: arm.link2.damping_ratio, distribution: uniform, low: 0.01, high: 0.05}
//       - {key: x, distribution: normal, mean: 0, sigma: 1}
//       - {key: y, distribution: log-uniform, low: 1e-4, high: 1e-2}
//       - {key: z, distribution: choice, values: [a, b]}
//
// Keys are read strictly (an unknown key is a ConfigError naming the file and
// the key); whether a varied key exists in the scenario is checked by
// LoadCampaign (sim/campaign/run_list.h).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

namespace beamguide::sim::campaign {

struct VariantSpec {
  std::string name;
  std::string scenario;           // empty: the campaign's
  std::vector<std::string> set;   // key.path=value overrides

  template <class V>
  void VisitFields(V& v) {
    v("name", name);
    v("scenario", scenario);
    v("set", set);
  }
  void Validate() const;
};

struct GridAxisSpec {
  std::string key;
  YAML::Node values{YAML::NodeType::Sequence};  // any YAML values, each set as `key=value`

  template <class V>
  void VisitFields(V& v) {
    v("key", key);
    v("values", values);
  }
  void Validate() const;
};

struct SampleKeySpec {
  std::string key;
  std::string distribution = "uniform";  // uniform | normal | log-uniform | choice
  double low = 0.0;                      // uniform, log-uniform
  double high = 1.0;
  double mean = 0.0;                     // normal
  double sigma = 1.0;
  YAML::Node values{YAML::NodeType::Sequence};  // choice

  template <class V>
  void VisitFields(V& v) {
    v("key", key);
    v("distribution", distribution);
    v("low", low);
    v("high", high);
    v("mean", mean);
    v("sigma", sigma);
    v("values", values);
  }
  void Validate() const;
};

// One heatmap figure per metric over two grid axes; a cell reduces the runs
// of the other axes, seeds and samples by `over_others`: worst (the largest
// value: an envelope's corners), mean, or best (the smallest).
struct HeatmapSpec {
  std::string x;
  std::string y;
  std::string over_others = "worst";

  template <class V>
  void VisitFields(V& v) {
    v("x", x);
    v("y", y);
    v("over_others", over_others);
  }
  void Validate() const;
};

struct SamplesSpec {
  int count = 0;
  std::uint64_t seed = 1;
  std::vector<SampleKeySpec> keys;

  template <class V>
  void VisitFields(V& v) {
    v("count", count);
    v("seed", seed);
    v.List("keys", keys);
  }
  void Validate() const;
};

struct CampaignSpec {
  std::string name = "campaign";
  std::string scenario;
  std::uint64_t seed = 1;
  int seeds_per_point = 1;
  std::vector<std::string> set;
  std::vector<VariantSpec> variants;
  std::vector<GridAxisSpec> grid;
  SamplesSpec samples;
  std::vector<HeatmapSpec> heatmaps;

  template <class V>
  void VisitFields(V& v) {
    v("name", name);
    v("scenario", scenario);
    v("seed", seed);
    v("seeds_per_point", seeds_per_point);
    v("set", set);
    v.List("variants", variants);
    v.List("grid", grid);
    v.Child("samples", samples);
    v.List("heatmaps", heatmaps);
  }
  // Throws ConfigError naming the key.
  void Validate() const;
};

// Reads and validates a campaign file (ConfigError naming the file and the key;
// InputError when it cannot be read). No variants: one named "base".
CampaignSpec LoadCampaignSpec(const std::string& path);

}  // namespace beamguide::sim::campaign
