#include "beamguide/sim/campaign/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace beamguide::sim::campaign {
namespace {

TEST(CampaignStats, PercentilesInterpolateBetweenRanks) {
  const std::vector<double> sorted = {1, 2, 3, 4, 5};
  EXPECT_DOUBLE_EQ(Percentile(sorted, 0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile(sorted, 5), 1.2);   // rank 0.2
  EXPECT_DOUBLE_EQ(Percentile(sorted, 50), 3.0);
  EXPECT_DOUBLE_EQ(Percentile(sorted, 95), 4.8);  // rank 3.8
  EXPECT_DOUBLE_EQ(Percentile(sorted, 100), 5.0);
  EXPECT_DOUBLE_EQ(Percentile({7.0}, 95), 7.0);
  EXPECT_DOUBLE_EQ(Percentile({10, 20}, 50), 15.0);
}

TEST(CampaignStats, StatsSkipNanAndCountIt) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Stats s = ComputeStats({5, nan, 1, 4, 2, 3});  // unsorted on purpose
  EXPECT_EQ(s.n, 5);
  EXPECT_EQ(s.n_nan, 1);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.p5, 1.2);
  EXPECT_DOUBLE_EQ(s.p50, 3.0);
  EXPECT_DOUBLE_EQ(s.p95, 4.8);
  EXPECT_DOUBLE_EQ(s.max, 5.0);
  const Stats none = ComputeStats({nan});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.mean));
}

}  // namespace
}  // namespace beamguide::sim::campaign
