// The time-series metrics on hand-made series whose answers are known
// analytically: a decaying exponential crossing the band, a signal that
// leaves the band and re-enters it, one that never settles; means, RMS and
// peaks of sines over whole periods; window bounds inclusive.
#include "beamguide/sim/loop/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

namespace beamguide::sim {
namespace {

constexpr double kDt = 1e-3;

struct Series {
  std::vector<double> t, e;
};

// Samples f at t = i / 1000 (exact decimals for whole milliseconds), i = 0..n-1.
Series Sample(int n, const std::function<double(double)>& f) {
  Series s;
  for (int i = 0; i < n; ++i) {
    s.t.push_back(i / 1000.0);
    s.e.push_back(f(s.t.back()));
  }
  return s;
}

// |e| = A exp(-(t - t0) / tau) falls to the band at t0 + tau ln(A / band); the
// settle time is that crossing, rounded up to the first sample inside, minus
// from_s (here the event time t0).
TEST(SettleTime, DecayingExponentialSettlesWhereItCrossesTheBand) {
  const double a = 1e-3, tau = 0.2, band = 0.12e-3, t0 = 0.5;
  const Series s = Sample(3001, [&](double t) { return t < t0 ? 0.0 : -a * std::exp(-(t - t0) / tau); });
  const double crossing = tau * std::log(a / band);  // 0.4241 s after t0
  const double settle = SettleTime(s.t, s.e, t0, band);
  EXPECT_GE(settle, crossing);
  EXPECT_LE(settle, crossing + kDt + 1e-12);
  // counting from later shortens it by the difference; from after the crossing it is 0
  EXPECT_NEAR(SettleTime(s.t, s.e, t0 + 0.1, band), settle - 0.1, 1e-12);
  EXPECT_EQ(SettleTime(s.t, s.e, t0 + crossing + 2 * kDt, band), 0.0);
  // a band twice as wide is reached tau ln 2 earlier
  EXPECT_NEAR(SettleTime(s.t, s.e, t0, 2 * band), crossing - tau * std::log(2.0), kDt + 1e-12);
}

// Inside the band, out of it over [1.0, 1.2], inside again: settled at the
// first sample after the last one outside (1.201 s), not at the first entry.
TEST(SettleTime, ReEnteringTheBandCountsFromTheLastExcursion) {
  const double band = 0.1;
  const Series s = Sample(2001, [](double t) {
    if (t < 0.3) return 1.0;                   // initial transient, settles at 0.3
    if (t >= 1.0 && t <= 1.2) return -0.5;     // a disturbance
    return 0.05;
  });
  EXPECT_NEAR(SettleTime(s.t, s.e, 0.0, band), 1.201, 1e-12);
  EXPECT_NEAR(SettleTime(s.t, s.e, 0.2, band), 1.001, 1e-12);
  // the excursion before from_s does not count
  EXPECT_EQ(SettleTime(s.t, s.e, 1.3, band), 0.0);
}

TEST(SettleTime, NeverSettlingIsNaNAndTheBandEdgeIsInside) {
  const double band = 0.12e-3;
  // a limit cycle larger than the band: NaN when the series ends outside the
  // band; ending inside it, the "settle time" is the first sample after the
  // last excursion, within half a cycle of the end (what the function
  // documents: it looks at the series, not at the cycle)
  Series cycle = Sample(2000, [](double t) { return 0.2e-3 * std::sin(2 * M_PI * 2.7 * t + 0.3); });
  while (std::fabs(cycle.e.back()) <= band) cycle.t.pop_back(), cycle.e.pop_back();
  EXPECT_TRUE(std::isnan(SettleTime(cycle.t, cycle.e, 0.0, band)));
  const double last_out = cycle.t.back();
  while (std::fabs(cycle.e.back()) > band) {
    const double t = cycle.t.back() + kDt;
    cycle.t.push_back(t);
    cycle.e.push_back(0.2e-3 * std::sin(2 * M_PI * 2.7 * t + 0.3));
  }
  const double ends_inside = SettleTime(cycle.t, cycle.e, 0.0, band);
  EXPECT_NEAR(ends_inside, cycle.t.back(), 1e-12);
  EXPECT_GT(ends_inside, last_out);
  EXPECT_LT(ends_inside, last_out + 0.5 / 2.7);
  // settled all along except the very last sample: NaN
  Series late = Sample(100, [](double) { return 0.0; });
  late.e.back() = 1.0;
  EXPECT_TRUE(std::isnan(SettleTime(late.t, late.e, 0.0, band)));
  EXPECT_TRUE(std::isnan(SettleTime({}, {}, 0.0, band)));
  // |e| == band is inside (the test is |e| > band)
  const Series edge = Sample(100, [&](double) { return -band; });
  EXPECT_EQ(SettleTime(edge.t, edge.e, 0.0, band), 0.0);
}

// Over whole periods the mean of c + A sin is c, the RMS of A sin is A / sqrt 2,
// and the peak of a sine sampled at its crest is A.
TEST(WindowMetrics, SineOverWholePeriods) {
  const double a = 0.3e-3, c = 0.05e-3, f = 10.0;  // 100 samples a period
  const Series s = Sample(3001, [&](double t) { return c + a * std::sin(2 * M_PI * f * t); });
  // [1.0, 1.499]: 500 samples, five periods
  EXPECT_NEAR(MeanOver(s.t, s.e, 1.0, 1.4995), c, 1e-15);
  const Series pure = Sample(3001, [&](double t) { return a * std::sin(2 * M_PI * f * t); });
  EXPECT_NEAR(RmsOver(pure.t, pure.e, 1.0, 1.4995), a / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(PeakAbsOver(pure.t, pure.e, 1.0, 1.4995), a, 1e-18);
  // the RMS of a constant is its magnitude; the peak is of |e|
  const Series neg = Sample(100, [](double) { return -2.0; });
  EXPECT_DOUBLE_EQ(RmsOver(neg.t, neg.e, 0.0, 1.0), 2.0);
  EXPECT_EQ(PeakAbsOver(neg.t, neg.e, 0.0, 1.0), 2.0);
  EXPECT_EQ(MeanOver(neg.t, neg.e, 0.0, 1.0), -2.0);  // signed
}

TEST(WindowMetrics, BoundsAreInclusiveAndAnEmptyWindowIsNaN) {
  const std::vector<double> t{0.0, 1.0, 2.0, 3.0}, e{0.0, 1.0, -3.0, 5.0};
  EXPECT_EQ(MeanOver(t, e, 1.0, 2.0), -1.0);  // both ends included
  EXPECT_EQ(MeanOver(t, e, 0.5, 2.5), -1.0);
  EXPECT_EQ(RmsOver(t, e, 1.0, 2.0), std::sqrt(5.0));
  EXPECT_EQ(PeakAbsOver(t, e, 1.0, 2.0), 3.0);
  EXPECT_EQ(PeakAbsOver(t, e, 0.0, 3.0), 5.0);
  EXPECT_EQ(MeanOver(t, e, 3.0, 3.0), 5.0);
  // nothing in [1.2, 1.8]: mean and RMS are NaN; the peak of nothing is 0
  EXPECT_TRUE(std::isnan(MeanOver(t, e, 1.2, 1.8)));
  EXPECT_TRUE(std::isnan(RmsOver(t, e, 1.2, 1.8)));
  EXPECT_EQ(PeakAbsOver(t, e, 1.2, 1.8), 0.0);
}

}  // namespace
}  // namespace beamguide::sim
