#include "beamguide/control/trig_table.h"

#include <gtest/gtest.h>

#include <cmath>

#include "beamguide/common/errors.h"
#include "beamguide/control/encoder.h"

namespace beamguide::control {
namespace {

// Against the true joint angle, the 512-count table errs by the encoder's
// quantisation: at most sin(pi / 512) = 0.006136, reached at the worst angles.
TEST(TrigTable, WorstErrorAt512CountsIsTheQuantisationBound) {
  const Encoder encoder(Encoder::Params{});
  const TrigTable table(512);
  double worst_sin = 0.0, worst_cos = 0.0;
  for (int i = -200000; i <= 200000; ++i) {
    const double angle = i * 1e-4;  // -20 .. 20 rad, several turns both ways
    const auto count = encoder.Count(angle);
    worst_sin = std::fmax(worst_sin, std::fabs(table.Sin(count) - std::sin(angle)));
    worst_cos = std::fmax(worst_cos, std::fabs(table.Cos(count) - std::cos(angle)));
  }
  const double bound = std::sin(M_PI / 512);
  EXPECT_LE(worst_sin, bound + 1e-12);
  EXPECT_LE(worst_cos, bound + 1e-12);
  EXPECT_GT(worst_sin, 0.99 * bound);  // the bound is reached: it is the real figure
  EXPECT_GT(worst_cos, 0.99 * bound);
}

TEST(TrigTable, EntriesAreExactAtTheCountCentres) {
  const TrigTable table(512);
  const Encoder encoder(Encoder::Params{});
  for (int k = -600; k < 600; ++k) {
    EXPECT_NEAR(table.Sin(k), std::sin(encoder.Angle(k)), 1e-12);
    EXPECT_NEAR(table.Cos(k), std::cos(encoder.Angle(k)), 1e-12);
  }
}

TEST(Encoder, QuantisesOntoCountsAndReportsTheCentre) {
  const Encoder encoder(Encoder::Params{});
  EXPECT_NEAR(encoder.rad_per_count(), 2 * M_PI / 512, 1e-15);
  EXPECT_EQ(encoder.Count(0.0), 0);
  EXPECT_EQ(encoder.Count(encoder.rad_per_count() * 0.999), 0);
  EXPECT_EQ(encoder.Count(-1e-9), -1);
  for (double a = -7.0; a < 7.0; a += 0.0137) {
    EXPECT_LE(std::fabs(encoder.Angle(encoder.Count(a)) - a), 0.5 * encoder.rad_per_count() + 1e-12);
  }
}

TEST(Encoder, ZeroCountsIsAConfigErrorNamingTheField) {
  Encoder::Params p;
  p.counts_per_rev = 0;
  try {
    Encoder e(p);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("counts_per_rev"), std::string::npos);
  }
  p = Encoder::Params{};
  p.zero_offset_rad = std::nan("");
  EXPECT_THROW(Encoder e(p), ConfigError);
  EXPECT_THROW(TrigTable t(0), ConfigError);
}

}  // namespace
}  // namespace beamguide::control
