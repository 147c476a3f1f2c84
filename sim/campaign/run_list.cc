#include "beamguide/sim/campaign/run_list.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

#include "beamguide/common/errors.h"
#include "beamguide/common/rng.h"
#include "beamguide/common/share_dir.h"
#include "beamguide/sim/loop/scenario.h"

namespace beamguide::sim::campaign {
namespace {

namespace fs = std::filesystem;

// A value as `--set` takes it: a scalar as written, anything else as flow YAML.
std::string ValueText(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

// `name` beside the campaign file, else a shipped scenario; absolute, so
// that a run's error messages do not depend on where the campaign ran from
// (a Slurm task gets the campaign file's absolute path).
std::string ResolveScenario(const std::string& name, const std::string& source, const std::string& key) {
  const fs::path given(name);
  if (given.is_absolute()) return name;
  const fs::path beside = fs::path(source).parent_path() / given;
  std::error_code ec;
  if (fs::is_regular_file(beside, ec)) return fs::absolute(beside).lexically_normal().string();
  const std::string shipped = SharePath("scenarios/" + name);
  if (!ShareDir().empty() && fs::is_regular_file(shipped, ec)) return fs::absolute(shipped).lexically_normal().string();
  throw ConfigError(source + ": " + key + ": '" + name + "' is neither beside the campaign file nor a shipped scenario");
}

std::string SampleValue(const SampleKeySpec& k, std::uint64_t samples_seed, int index) {
  Rng rng = Rng(samples_seed).Split("sample/" + std::to_string(index) + "/" + k.key);
  if (k.distribution == "uniform") return FormatValue(rng.Uniform(k.low, k.high));
  if (k.distribution == "normal") return FormatValue(rng.Normal(k.mean, k.sigma));
  if (k.distribution == "log-uniform") return FormatValue(std::exp(rng.Uniform(std::log(k.low), std::log(k.high))));
  const std::size_t n = k.values.size();
  const std::size_t i = std::min(n - 1, static_cast<std::size_t>(rng.Uniform() * static_cast<double>(n)));
  return ValueText(k.values[i]);
}

std::string Padded(int value, int width) {
  std::string digits = std::to_string(value);
  if (static_cast<int>(digits.size()) < width) digits.insert(0, static_cast<std::size_t>(width) - digits.size(), '0');
  return digits;
}

int Digits(int n) {
  int d = 1;
  while (n >= 10) n /= 10, ++d;
  return d;
}

// The scenario of `variant` with the campaign's and the variant's overrides and `extra`.
void TryLoad(const std::string& scenario, std::vector<std::string> overrides, const std::string& extra,
             const std::string& where) {
  if (!extra.empty()) overrides.push_back(extra);
  try {
    LoadScenario(scenario, overrides);
  } catch (const ConfigError& e) {
    throw ConfigError(where + ": " + e.what());
  } catch (const InputError& e) {
    throw ConfigError(where + ": " + e.what());
  }
}

}  // namespace

std::vector<std::string> Campaign::varied_keys() const {
  std::vector<std::string> keys = grid_keys;
  keys.insert(keys.end(), sample_keys.begin(), sample_keys.end());
  return keys;
}

std::uint64_t RunSeed(std::uint64_t campaign_seed, int point, int seed_index) {
  // below 2^53 so that it reads back exactly wherever it is written as a number
  Rng rng = Rng(campaign_seed).Split("run/p" + std::to_string(point) + "/s" + std::to_string(seed_index));
  return rng() >> 11;
}

Campaign ExpandCampaign(const CampaignSpec& spec, const std::string& source) {
  Campaign c;
  c.source = source;
  c.absolute_source = fs::absolute(source).lexically_normal().string();
  c.spec = spec;
  for (const GridAxisSpec& a : spec.grid) c.grid_keys.push_back(a.key);
  for (const SampleKeySpec& k : spec.samples.keys) c.sample_keys.push_back(k.key);

  // grid points as value lists, the first axis slowest
  std::vector<std::vector<std::string>> grid_points{{}};
  for (const GridAxisSpec& a : spec.grid) {
    std::vector<std::vector<std::string>> next;
    for (const auto& p : grid_points) {
      for (std::size_t i = 0; i < a.values.size(); ++i) {
        auto q = p;
        q.push_back(ValueText(a.values[i]));
        next.push_back(std::move(q));
      }
    }
    grid_points = std::move(next);
  }
  const int samples = spec.samples.count > 0 ? spec.samples.count : 1;
  std::vector<std::vector<std::string>> sample_points(static_cast<std::size_t>(samples));
  if (spec.samples.count > 0) {
    for (int s = 0; s < samples; ++s) {
      for (const SampleKeySpec& k : spec.samples.keys) sample_points[s].push_back(SampleValue(k, spec.samples.seed, s));
    }
  }
  c.points = static_cast<int>(grid_points.size()) * samples;
  const int point_width = std::max(3, Digits(c.points - 1));
  const int seed_width = std::max(2, Digits(spec.seeds_per_point - 1));

  for (std::size_t vi = 0; vi < spec.variants.size(); ++vi) {
    const VariantSpec& v = spec.variants[vi];
    const std::string scenario_name = v.scenario.empty() ? spec.scenario : v.scenario;
    const std::string key = v.scenario.empty() ? std::string("scenario") : "variants[" + std::to_string(vi) + "].scenario";
    const std::string scenario = ResolveScenario(scenario_name, source, key);
    for (int p = 0; p < c.points; ++p) {
      const auto& g = grid_points[static_cast<std::size_t>(p / samples)];
      const auto& s = sample_points[static_cast<std::size_t>(p % samples)];
      for (int si = 0; si < spec.seeds_per_point; ++si) {
        RunSpec r;
        r.id = v.name + "-p" + Padded(p, point_width) + "-s" + Padded(si, seed_width);
        r.variant = v.name;
        r.point = p;
        r.seed_index = si;
        r.seed = RunSeed(spec.seed, p, si);
        r.scenario = scenario;
        for (std::size_t i = 0; i < g.size(); ++i) r.values.emplace_back(c.grid_keys[i], g[i]);
        for (std::size_t i = 0; i < s.size(); ++i) r.values.emplace_back(c.sample_keys[i], s[i]);
        r.overrides = spec.set;
        r.overrides.insert(r.overrides.end(), v.set.begin(), v.set.end());
        for (const auto& [k, value] : r.values) r.overrides.push_back(k + "=" + value);
        r.overrides.push_back("seed=" + std::to_string(r.seed));
        c.runs.push_back(std::move(r));
      }
    }
  }
  return c;
}

void CheckKeys(const Campaign& c) {
  const CampaignSpec& spec = c.spec;
  const int per_variant = c.points * spec.seeds_per_point;
  for (std::size_t vi = 0; vi < spec.variants.size(); ++vi) {
    const RunSpec& first = c.runs[vi * static_cast<std::size_t>(per_variant)];
    std::vector<std::string> base = spec.set;
    TryLoad(first.scenario, base, "", c.source + ": set (variant " + spec.variants[vi].name + ")");
    base.insert(base.end(), spec.variants[vi].set.begin(), spec.variants[vi].set.end());
    TryLoad(first.scenario, base, "", c.source + ": variants[" + std::to_string(vi) + "].set");
    // each varied key with the value of the first run
    for (std::size_t i = 0; i < first.values.size(); ++i) {
      const bool grid = i < c.grid_keys.size();
      const std::string where = grid ? "grid[" + std::to_string(i) + "].key "
                                     : "samples.keys[" + std::to_string(i - c.grid_keys.size()) + "].key ";
      TryLoad(first.scenario, base, first.values[i].first + "=" + first.values[i].second,
              c.source + ": " + where + first.values[i].first);
    }
  }
}

Campaign LoadCampaign(const std::string& path) {
  Campaign c = ExpandCampaign(LoadCampaignSpec(path), path);
  CheckKeys(c);
  return c;
}

nlohmann::json RunListJson(const Campaign& c) {
  nlohmann::json runs = nlohmann::json::array();
  for (const RunSpec& r : c.runs) {
    nlohmann::json values = nlohmann::json::object();
    for (const auto& [k, v] : r.values) values[k] = v;
    runs.push_back({{"id", r.id},
                    {"variant", r.variant},
                    {"point", r.point},
                    {"seed_index", r.seed_index},
                    {"seed", r.seed},
                    {"scenario", r.scenario},
                    {"values", values},
                    {"overrides", r.overrides}});
  }
  nlohmann::json variants = nlohmann::json::array();
  for (const VariantSpec& v : c.spec.variants) variants.push_back(v.name);
  // the heatmaps to draw: as given, else the first two grid axes (the worst
  // over any other axes, an envelope's corners; else the mean over seeds)
  nlohmann::json heatmaps = nlohmann::json::array();
  for (const HeatmapSpec& h : c.spec.heatmaps) {
    heatmaps.push_back({{"x", h.x}, {"y", h.y}, {"over_others", h.over_others}});
  }
  if (c.spec.heatmaps.empty() && c.grid_keys.size() >= 2) {
    heatmaps.push_back({{"x", c.grid_keys[1]}, {"y", c.grid_keys[0]}, {"over_others", c.grid_keys.size() > 2 ? "worst" : "mean"}});
  }
  // absolute, so that `campaign gather DIR` finds the file from any folder
  return {{"campaign", c.absolute_source}, {"name", c.spec.name},     {"seed", c.spec.seed},
          {"grid_keys", c.grid_keys}, {"sample_keys", c.sample_keys}, {"variants", variants},
          {"points", c.points},   {"seeds_per_point", c.spec.seeds_per_point}, {"heatmaps", heatmaps}, {"runs", runs}};
}

}  // namespace beamguide::sim::campaign
