#include "beamguide/sim/campaign/campaign_spec.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>

#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"
#include "beamguide/common/utf8.h"

namespace beamguide::sim::campaign {
namespace {

void RequireKey(const std::string& key, const std::string& field) {
  if (key == "seed") throw ConfigError(field + " 'seed': each run's seed derives from the campaign's (vary seeds_per_point)");
  if (key.empty()) throw ConfigError(field + ": missing (a scenario key path such as arm.link2.first_mode_hz)");
  if (key.find('=') != std::string::npos) throw ConfigError(field + " '" + key + "': a key path, without '=value'");
}

void RequireValueList(const YAML::Node& values, const std::string& field, const std::string& key) {
  if (!values.IsSequence()) throw ConfigError(field + " (key " + key + "): expected a list of values");
  if (values.size() == 0) throw ConfigError(field + " (key " + key + "): empty axis, give at least one value");
}

// A campaign's names, keys and values go into runs.json, and JSON holds only
// UTF-8: a file that is not UTF-8 is refused at load, naming the line (the
// JSON writer would otherwise fail after the campaign started).
void RequireUtf8(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t i = Utf8ErrorAt(text);
  if (i != std::string::npos) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(i), '\n');
    throw ConfigError(path + ":" + std::to_string(line) + ": not UTF-8 text (byte " + std::to_string(i) + ")");
  }
}

}  // namespace

void VariantSpec::Validate() const {
  if (name.empty()) throw ConfigError("name: missing");
  if (name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") != std::string::npos) {
    throw ConfigError("name '" + name + "': letters, digits and '_' only (it names run folders)");
  }
}

void GridAxisSpec::Validate() const {
  RequireKey(key, "key");
  RequireValueList(values, "values", key);
}

void SampleKeySpec::Validate() const {
  RequireKey(key, "key");
  const std::string of = " (key " + key + ")";
  if (distribution == "uniform" || distribution == "log-uniform") {
    RequireFinite(low, "low" + of);
    RequireFinite(high, "high" + of);
    if (!(high > low)) throw ConfigError("high" + of + ": must be > low (got " + FormatValue(low) + ", " + FormatValue(high) + ")");
    if (distribution == "log-uniform" && !(low > 0.0)) throw ConfigError("low" + of + ": log-uniform needs low > 0 (got " + FormatValue(low) + ")");
  } else if (distribution == "normal") {
    RequireFinite(mean, "mean" + of);
    RequirePositive(sigma, "sigma" + of);
  } else if (distribution == "choice") {
    RequireValueList(values, "values", key);
  } else {
    throw ConfigError("distribution" + of + ": unknown '" + distribution + "' (uniform, normal, log-uniform, choice)");
  }
}

void HeatmapSpec::Validate() const {
  if (x.empty()) throw ConfigError("x: missing (a grid key)");
  if (y.empty()) throw ConfigError("y: missing (a grid key)");
  if (x == y) throw ConfigError("y: " + y + " is x as well; a heatmap needs two different grid keys");
  if (over_others != "worst" && over_others != "mean" && over_others != "best") {
    throw ConfigError("over_others: unknown '" + over_others + "' (worst, mean, best)");
  }
}

void SamplesSpec::Validate() const {
  if (count < 0) throw ConfigError("samples.count: must be >= 0 (got " + std::to_string(count) + ")");
  if (count > 0 && keys.empty()) throw ConfigError("samples.keys: empty, give at least one key to sample");
  if (count == 0 && !keys.empty()) throw ConfigError("samples.count: 0 with samples.keys given (empty axis)");
}

void CampaignSpec::Validate() const {
  if (seeds_per_point < 1) throw ConfigError("seeds_per_point: must be >= 1 (got " + std::to_string(seeds_per_point) + ")");
  if (scenario.empty()) {
    for (const VariantSpec& v : variants) {
      if (v.scenario.empty()) throw ConfigError("scenario: missing (and variant '" + v.name + "' names none)");
    }
    if (variants.empty()) throw ConfigError("scenario: missing");
  }
  std::set<std::string> names;
  for (const VariantSpec& v : variants) {
    if (!names.insert(v.name).second) throw ConfigError("variants: name '" + v.name + "' given twice");
  }
  std::set<std::string> keys;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (!keys.insert(grid[i].key).second) throw ConfigError("grid[" + std::to_string(i) + "].key: " + grid[i].key + " varied twice");
  }
  for (std::size_t i = 0; i < samples.keys.size(); ++i) {
    if (!keys.insert(samples.keys[i].key).second) {
      throw ConfigError("samples.keys[" + std::to_string(i) + "].key: " + samples.keys[i].key + " varied twice");
    }
  }
  samples.Validate();
  std::set<std::string> grid_keys;
  for (const GridAxisSpec& a : grid) grid_keys.insert(a.key);
  for (std::size_t i = 0; i < heatmaps.size(); ++i) {
    for (const std::string* k : {&heatmaps[i].x, &heatmaps[i].y}) {
      if (!grid_keys.count(*k)) {
        throw ConfigError("heatmaps[" + std::to_string(i) + "]." + (k == &heatmaps[i].x ? "x" : "y") + ": " + *k +
                          " is not a grid key (a heatmap spans two grid axes)");
      }
    }
  }
}

CampaignSpec LoadCampaignSpec(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  RequireUtf8(path);
  CampaignSpec spec;
  LoadParamsFromFile(root, path, spec);
  if (spec.variants.empty()) spec.variants.push_back(VariantSpec{"base", "", {}});
  return spec;
}

}  // namespace beamguide::sim::campaign
