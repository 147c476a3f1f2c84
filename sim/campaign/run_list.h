// The runs of a campaign: every variant x point x seed, each with a stable id
// and its own seed, so that a run's result does not depend on which backend,
// order or thread count ran it.
//
// Points are the grid's full factorial (the first axis slowest) crossed with
// the random samples (sample index fastest). A run's id is
// `<variant>-p<point>-s<seed index>`; its seed is drawn from the campaign seed
// split by point and seed index, not by variant: the variants of one point
// and seed index share their random numbers (a paired comparison).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "beamguide/sim/campaign/campaign_spec.h"

namespace beamguide::sim::campaign {

struct RunSpec {
  std::string id;
  std::string variant;
  int point = 0;
  int seed_index = 0;
  std::uint64_t seed = 0;
  std::string scenario;  // the scenario file's path
  std::vector<std::pair<std::string, std::string>> values;  // varied key -> value as set, in axis order
  std::vector<std::string> overrides;  // campaign set, variant set, the values, seed=
};

struct Campaign {
  std::string source;           // the campaign file, as given (messages name it so)
  std::string absolute_source;  // the same, absolute when the campaign was loaded
  CampaignSpec spec;
  std::vector<std::string> grid_keys;
  std::vector<std::string> sample_keys;
  int points = 1;
  std::vector<RunSpec> runs;  // variant slowest, then point, then seed index

  std::vector<std::string> varied_keys() const;  // grid keys, then sample keys
};

// The seed of the run at `point` and `seed_index` of a campaign seeded `campaign_seed`.
std::uint64_t RunSeed(std::uint64_t campaign_seed, int point, int seed_index);

// The runs of `spec` read from `source` (scenario paths resolved beside it or
// among the shipped scenarios). Does not load the scenarios.
Campaign ExpandCampaign(const CampaignSpec& spec, const std::string& source);

// Loads every variant's scenario with its overrides and each varied key with
// one of its values: a key that does not exist in the scenario, or a value it
// rejects, is a ConfigError naming the campaign file and the key.
void CheckKeys(const Campaign& campaign);

// LoadCampaignSpec, ExpandCampaign and CheckKeys: before anything runs.
Campaign LoadCampaign(const std::string& path);

// The resolved run list (runs.json): what each run sets, for the record and
// for the plotting script.
nlohmann::json RunListJson(const Campaign& campaign);

}  // namespace beamguide::sim::campaign
