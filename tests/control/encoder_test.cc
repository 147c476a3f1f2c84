#include "beamguide/control/encoder.h"

#include <gtest/gtest.h>

#include <cmath>

namespace beamguide::control {
namespace {

constexpr double kDt = 0.0008;

// A shaft turning at a speed the reader knows only roughly (a lagging drive:
// the true speed is 10% lower than the reference it is given): read between
// the edges, the 512-count encoder errs by a small fraction of a count;
// read at the count centre, by up to half a count.
TEST(EncoderInterpolator, ReadsBetweenTheEdgesToAFractionOfACount) {
  const Encoder encoder(Encoder::Params{});
  const double count_rad = encoder.rad_per_count();
  EncoderInterpolator reader(encoder);
  double angle = 1.5;  // rad
  reader.Reset(encoder.Count(angle));
  const double speed_ref = 0.05, speed_true = 0.045;  // rad/s: ~3.7 counts a second
  double worst_interp = 0.0, worst_centre = 0.0;
  for (int k = 0; k < 5000; ++k) {
    angle += speed_true * kDt;
    const std::int64_t count = encoder.Count(angle);
    const double read = reader.Update(count, speed_ref, kDt);
    if (k > 1000) {  // after the first edges
      worst_interp = std::max(worst_interp, std::fabs(read - angle));
      worst_centre = std::max(worst_centre, std::fabs(encoder.Angle(count) - angle));
    }
  }
  EXPECT_NEAR(worst_centre, 0.5 * count_rad, 0.02 * count_rad);
  EXPECT_LT(worst_interp, 0.12 * count_rad);  // the 10% speed error over one count
  // it stays inside the current count whatever the speed says
  reader.Reset(10);
  for (int k = 0; k < 1000; ++k) reader.Update(10, 5.0, kDt);
  EXPECT_DOUBLE_EQ(reader.angle_rad(), encoder.LowerEdge(11));
  // a skipped count enters from the side it came from
  reader.Update(8, 0.0, kDt);
  EXPECT_DOUBLE_EQ(reader.angle_rad(), encoder.LowerEdge(9));
}

}  // namespace
}  // namespace beamguide::control
