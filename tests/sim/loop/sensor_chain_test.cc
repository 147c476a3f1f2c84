// The sensor chain's latency queue: Poll(t) gives the newest measurement
// whose available_s <= t and nothing before the first. A camera frame k is
// exposed over [k T, k T + exposure] (CameraRenderer::Timing) and becomes
// available exposure + readout latency after its exposure starts, whatever
// the physics step; an electrode (PSD, quad-cell) sample is read at the first
// physics step that ends a sample period and is available at once.
#include "beamguide/sim/loop/sensor_chain.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <vector>

#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"
#include "beamguide/common/rng.h"
#include "beamguide/sim/optics/camera_renderer.h"

namespace beamguide::sim {
namespace {

// A chain whose measurements the test publishes by hand.
class ManualChain : public SensorChain {
 public:
  void OnPhysicsStep(double, double, const BeamHit&) override {}
  DetectorGeometry geometry() const override { return {}; }
  void Add(std::int64_t index, double available_s) {
    TimedMeasurement m;
    m.index = index;
    m.available_s = available_s;
    Publish(m);
  }
};

TEST(SensorChainPoll, NewestAvailableMeasurementAndNothingBeforeTheFirst) {
  ManualChain chain;
  EXPECT_EQ(chain.Poll(10.0), nullptr);  // nothing published yet
  chain.Add(0, 1.0);
  chain.Add(1, 2.0);
  chain.Add(2, 3.0);
  EXPECT_EQ(chain.Poll(0.0), nullptr);
  EXPECT_EQ(chain.Poll(0.999), nullptr);
  ASSERT_NE(chain.Poll(1.0), nullptr);  // available_s <= t: at t == available_s it is there
  EXPECT_EQ(chain.Poll(1.0)->index, 0);
  EXPECT_EQ(chain.Poll(1.5)->index, 0);  // the next is not yet available: keep the last one
  EXPECT_EQ(chain.Poll(3.5)->index, 2);  // two became available since: the newest, not the oldest
  EXPECT_EQ(chain.Poll(100.0)->index, 2);
  // time does not run backwards for the chain: what was taken stays taken
  EXPECT_EQ(chain.Poll(0.5)->index, 2);
  chain.Add(3, 4.0);
  EXPECT_EQ(chain.Poll(3.999)->index, 2);
  EXPECT_EQ(chain.Poll(4.0)->index, 3);
}

// A beam moving along x_D at constant speed across the camera's field.
BeamHit MovingHit(double t_s) {
  BeamHit h;
  h.beam_on = h.hit = h.on_active_area = true;
  h.x_D_m = -1e-3 + 0.5 * t_s;  // 0.5 m/s: 0.4 mm a frame
  h.y_D_m = 0.2e-3;
  return h;
}

YAML::Node CameraParams(double latency_s) {
  YAML::Node p;
  p["frame_period_s"] = 0.8e-3;
  p["exposure_s"] = 0.5e-3;
  p["readout_latency_s"] = latency_s;
  return p;
}

// Drives the chain with physics steps of dt up to t_end; polls after each
// step and records (step time, index polled).
std::vector<std::pair<double, std::int64_t>> Drive(SensorChain& chain, double dt, int steps) {
  std::vector<std::pair<double, std::int64_t>> polled;
  for (int k = 1; k <= steps; ++k) {
    const double t = k * dt;
    chain.OnPhysicsStep(t, dt, MovingHit(t));
    const TimedMeasurement* m = chain.Poll(t);
    polled.emplace_back(t, m ? m->index : -1);
  }
  return polled;
}

// The chain of sensor `type` with its block read from `params` (as a
// scenario's sensor block), and its default detector.
std::unique_ptr<SensorChain> MakeChain(const std::string& type, const YAML::Node& params, const Rng& rng,
                                       const std::string& where = "t") {
  SensorSetup sensor;
  sensor.type = type;
  if (type == "camera") LoadParams(params, where + ": sensor.camera", sensor.camera);
  if (type == "psd") LoadParams(params, where + ": sensor.psd", sensor.psd);
  DetectorSetup detector;
  detector.name = type == "camera" ? "cog" : type;
  return MakeSensorChain(sensor, detector, rng);
}

TEST(CameraChain, FrameAvailableExposurePlusReadoutAfterItsStart) {
  for (double latency_s : {0.3e-3, 2.0e-3}) {  // shorter and longer than a frame period
    const YAML::Node params = CameraParams(latency_s);
    CameraRenderer::Params cam;
    LoadParams(params, "t", cam);
    const CameraRenderer renderer(cam);
    auto chain = MakeChain("camera", params, Rng(7));
    const double dt = 1e-4;
    const auto polled = Drive(*chain, dt, 100);  // 10 ms
    for (const auto& [t, index] : polled) {
      // the newest frame k with k T + exposure + latency <= t
      std::int64_t expect = -1;
      for (std::int64_t k = 0; k < 20; ++k) {
        const FrameTiming ft = renderer.Timing(k);
        EXPECT_NEAR(ft.available_s, k * cam.frame_period_s + cam.exposure_s + cam.readout_latency_s, 1e-15);
        if (ft.available_s <= t + 1e-12) expect = k;
      }
      EXPECT_EQ(index, expect) << "t " << t << " latency " << latency_s;
    }
    // the first frame appears exactly at exposure + latency (0.8 ms, 2.5 ms)
    const double first = cam.exposure_s + latency_s;
    for (const auto& [t, index] : polled) {
      if (t < first - 1e-9) {
        EXPECT_EQ(index, -1) << t;
      }
      if (std::fabs(t - first) < 1e-9) {
        EXPECT_EQ(index, 0) << t;
      }
    }
  }
}

TEST(CameraChain, MeasurementCarriesTheFrameTimingAndMidExposureTruth) {
  const YAML::Node params = CameraParams(2.0e-3);
  CameraRenderer::Params cam;
  LoadParams(params, "t", cam);
  const CameraRenderer renderer(cam);
  auto chain = MakeChain("camera", params, Rng(7));
  const double dt = 1e-4;
  std::int64_t seen = -1;
  for (int k = 0; k <= 100; ++k) {  // from t = 0: frame 0's exposure starts there
    const double t = k * dt;
    chain->OnPhysicsStep(t, dt, MovingHit(t));
    const TimedMeasurement* m = chain->Poll(t);
    if (!m || m->index == seen) continue;
    seen = m->index;
    const FrameTiming ft = renderer.Timing(m->index);
    EXPECT_EQ(m->available_s, ft.available_s);
    EXPECT_EQ(m->exposure_mid_s, ft.mid_s);
    // the spot moved linearly from the exposure's start to its end: the truth
    // is where it was at mid-exposure
    EXPECT_NEAR(m->truth.x_m, MovingHit(ft.mid_s).x_D_m, 1e-9) << m->index;
    EXPECT_NEAR(m->truth.y_m, 0.2e-3, 1e-12);
    // and the detector finds it there, to a small fraction of the 0.1 mm pixel
    EXPECT_NEAR(m->measurement.x_m, m->truth.x_m, 5e-6) << m->index;
    EXPECT_NEAR(m->measurement.y_m, m->truth.y_m, 5e-6) << m->index;
  }
  // at 10 ms frames 0-11 are exposed and rendered (frame 11's exposure ends at
  // 9.3 ms) but only 0-9 are available (frame 9 at 7.2 + 2.5 = 9.7 ms, frame 10 at 10.5 ms)
  EXPECT_EQ(seen, 9);
  EXPECT_EQ(chain->timing().frames, 12);
}

// A slowly moving beam that goes off for 5 ms at 20 ms (a loss, then
// re-acquisition) and jumps by 3 mm at 40 ms (out of any tracking window).
BeamHit WanderingHit(double t_s) {
  BeamHit h;
  h.beam_on = h.hit = h.on_active_area = !(t_s > 20e-3 && t_s < 25e-3);
  h.x_D_m = -0.4e-3 + 0.02 * t_s + (t_s > 40e-3 ? 3e-3 : 0.0);  // 0.02 m/s: 0.16 px a frame
  h.y_D_m = 0.25e-3 * std::sin(200.0 * t_s);
  return h;
}

struct Seen {
  std::int64_t index;
  double available_s;
  vision::SpotMeasurement m;
};

// every new measurement the chain publishes over `steps` physics steps of 0.2 ms
std::vector<Seen> DriveWandering(SensorChain& chain, int steps) {
  std::vector<Seen> seen;
  const double dt = 0.2e-3;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    chain.OnPhysicsStep(t, dt, WanderingHit(t));
    const TimedMeasurement* m = chain.Poll(t);
    if (m && (seen.empty() || seen.back().index != m->index)) seen.push_back({m->index, m->available_s, m->measurement});
  }
  return seen;
}

std::unique_ptr<SensorChain> TrackingChain(const YAML::Node& camera, int window_half_px) {
  SensorSetup sensor;
  YAML::Node cam = YAML::Clone(camera);
  // the paper's 0.6 mm beam (sigma 1.5 px) in a short exposure (not
  // saturated): the detector runs unbinned, where its tracking window exists
  // (the wider default spot is binned and read whole)
  if (!cam["beam_diameter_m"]) cam["beam_diameter_m"] = 0.6e-3;
  if (!cam["exposure_s"]) cam["exposure_s"] = 0.15e-3;
  LoadParams(cam, "t: sensor.camera", sensor.camera);
  DetectorSetup detector;
  detector.params["tracking_window_half_px"] = window_half_px;
  return MakeSensorChain(sensor, detector, Rng(11).Split("sensor"));
}

// The camera renders only the detector's window while it tracks; a chain
// that must hand whole frames to a recorder renders them whole. Both see the
// same measurements, to the last bit, through a loss and a jump out of the
// window; and the recorder's frames hold the bytes the detector read.
TEST(CameraChain, RenderingOnlyTheWindowReadGivesTheSameMeasurementsAsWholeFrames) {
  auto windowed = TrackingChain(YAML::Node(YAML::NodeType::Map), 10);
  auto whole = TrackingChain(YAML::Node(YAML::NodeType::Map), 10);
  std::vector<cv::Mat> recorded;
  whole->set_frame_sink([&](const vision::ImageFrame& f, const vision::SpotTruth&) { recorded.push_back(f.image.clone()); });
  const std::vector<Seen> a = DriveWandering(*windowed, 400), b = DriveWandering(*whole, 400);
  ASSERT_EQ(a.size(), b.size());
  int found = 0, lost = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].index, b[i].index);
    EXPECT_EQ(a[i].m.status, b[i].m.status) << i;
    EXPECT_EQ(a[i].m.u_px, b[i].m.u_px) << i;
    EXPECT_EQ(a[i].m.v_px, b[i].m.v_px) << i;
    EXPECT_EQ(a[i].m.x_m, b[i].m.x_m) << i;
    EXPECT_EQ(a[i].m.cov_xx_m2, b[i].m.cov_xx_m2) << i;
    EXPECT_EQ(a[i].m.signal, b[i].m.signal) << i;
    found += a[i].m.found();
    lost += !a[i].m.found();
  }
  EXPECT_GT(found, 80);  // tracked most of the 100 frames
  EXPECT_GE(lost, 5);    // and lost the beam while it was off
  // the recorder got every frame, whole
  EXPECT_EQ(static_cast<std::int64_t>(recorded.size()), whole->timing().frames);
  EXPECT_EQ(recorded.front().rows, 128);
}

// roi readout: while the detector tracks, the camera reads the 2 H + 1 rows of
// its window, the frame is available rows x row time after its exposure, and
// the next exposure starts then; the first frame and the frame after a loss
// are read whole (128 rows, 0.3 ms).
TEST(CameraChain, RoiReadoutReadsTheWindowRowsAndFallsBackToWholeFramesAfterALoss) {
  YAML::Node cam;
  cam["readout"] = "roi";
  cam["exposure_s"] = 0.2e-3 - 21 * (0.3e-3 / 128.0);  // a tracked frame takes one 0.2 ms step
  auto chain = TrackingChain(cam, 10);
  const std::vector<Seen> seen = DriveWandering(*chain, 400);  // 80 ms
  const double exposure_s = 0.2e-3 - 21 * (0.3e-3 / 128.0), row_s = 0.3e-3 / 128.0;
  ASSERT_GT(seen.size(), 100u);  // faster than one frame per 0.8 ms
  EXPECT_NEAR(seen[0].available_s, exposure_s + 128 * row_s, 1e-12);  // the first frame: whole
  int window_frames = 0, whole_frames = 0, lost = 0;
  for (std::size_t i = 1; i < seen.size(); ++i) {
    if (seen[i].index != seen[i - 1].index + 1) continue;  // a frame not polled (two in one step)
    const double period = seen[i].available_s - seen[i - 1].available_s;
    // the frame's own readout: its rows, after its exposure
    const bool window = std::fabs(period - (exposure_s + 21 * row_s)) < 1e-12;
    const bool full = std::fabs(period - (exposure_s + 128 * row_s)) < 1e-12;
    EXPECT_TRUE(window || full) << i << " period " << period;
    window_frames += window;
    whole_frames += full;
    // a frame after one without the spot is read whole
    if (!seen[i - 1].m.found()) {
      EXPECT_TRUE(full) << i;
      ++lost;
    }
  }
  EXPECT_GT(window_frames, 250);
  EXPECT_GE(lost, 5);  // the beam was off for 5 ms and jumped out of the window at 40 ms
  EXPECT_GE(whole_frames, lost);
}

// A PSD sample covers one sample period and is read at the first physics step
// at or after the period's end; it is available at that step.
TEST(ElectrodeChain, SampleReadAtTheFirstStepEndingEachPeriod) {
  YAML::Node params;
  params["sample_period_s"] = 1e-3;  // the diode's keys sit in the sensor's map
  auto chain = MakeChain("psd", params, Rng(7));
  const double dt = 0.3e-3;  // does not divide the period
  std::vector<double> available;
  std::vector<double> mid;
  std::int64_t seen = -1;
  for (int k = 1; k <= 14; ++k) {  // 4.2 ms
    const double t = k * dt;
    chain->OnPhysicsStep(t, dt, MovingHit(t));
    const TimedMeasurement* m = chain->Poll(t);
    if (k < 4) {  // the first period ends at 1 ms, read at 1.2 ms
      EXPECT_EQ(m, nullptr) << t;
    }
    if (m && m->index != seen) {
      EXPECT_EQ(m->index, seen + 1);
      seen = m->index;
      available.push_back(m->available_s);
      mid.push_back(m->exposure_mid_s);
      EXPECT_EQ(m->available_s, t);
    }
  }
  // periods end at 1, 2, 3, 4 ms; steps at 1.2, 2.1, 3.0, 4.2 ms read them
  ASSERT_EQ(available.size(), 4u);
  const double expect[] = {1.2e-3, 2.1e-3, 3.0e-3, 4.2e-3};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(available[i], expect[i], 1e-12) << i;
    EXPECT_NEAR(mid[i], expect[i] - 0.5e-3, 1e-12) << i;
  }
}

TEST(MakeSensorChain, UnknownTypeOrKeyIsConfigError) {
  EXPECT_THROW(MakeChain("lidar", YAML::Node(), Rng(1)), ConfigError);
  YAML::Node bad;
  bad["exposure_time_s"] = 1e-3;
  try {
    MakeChain("camera", bad, Rng(1), "scn.yaml");
    ADD_FAILURE() << "an unknown camera key was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("scn.yaml: sensor.camera"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'exposure_time_s'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace beamguide::sim
