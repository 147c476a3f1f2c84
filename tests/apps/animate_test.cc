// `beamguide animate` and `run --animate`, checked by decoding the videos with
// OpenCV (FFmpeg backend): frame count, size, and the colours of the pixels
// where the arm's links must be drawn at a known frame, from the run's own
// time series and link lengths.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Result {
  int code = -1;
  std::string err;
};

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("beamguide_animate_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Result Cli(const std::string& args) {
  const fs::path err = TempDir("err") / "stderr";
  const std::string cmd = std::string("'") + BEAMGUIDE_CLI + "' " + args + " >/dev/null 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadText(err)};
}

// the columns the test needs from timeseries.csv, one vector per column
struct Series {
  std::vector<double> t, q1, q2;
};

Series ReadSeries(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream s(line); std::getline(s, line, ',');) header.push_back(line);
  auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return std::size_t{0};
  };
  const std::size_t it = col("time_s"), i1 = col("q1_rad"), i2 = col("q2_rad");
  Series s;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    for (std::stringstream r(line); std::getline(r, line, ',');) cells.push_back(line);
    s.t.push_back(std::stod(cells[it]));
    s.q1.push_back(std::stod(cells[i1]));
    s.q2.push_back(std::stod(cells[i2]));
  }
  return s;
}

std::vector<cv::Mat> Decode(const fs::path& video) {
  cv::VideoCapture cap(video.string(), cv::CAP_FFMPEG);
  std::vector<cv::Mat> frames;
  if (!cap.isOpened()) return frames;
  for (cv::Mat f; cap.read(f);) frames.push_back(f.clone());
  return frames;
}

// the frame count the animation must have: frame k shows simulated time k * speed / fps
int ExpectedFrames(double duration_s, double speed, int fps) {
  return static_cast<int>(std::floor(duration_s * fps / speed + 1e-9)) + 1;
}

// the BGR pixel at the top view's point (x, y) metres, through the map the video's .json states
cv::Vec3b PixelAt(const cv::Mat& frame, const nlohmann::json& info, double x_m, double y_m) {
  const auto& v = info["top_view"];
  const double col = v["origin_px"][0].get<double>() + v["px_per_m_x"].get<double>() * x_m;
  const double row = v["origin_px"][1].get<double>() - v["px_per_m_y"].get<double>() * y_m;
  return frame.at<cv::Vec3b>(static_cast<int>(row), static_cast<int>(col));
}

bool Near(const cv::Vec3b& bgr, int r, int g, int b, int tolerance) {
  return std::abs(bgr[2] - r) <= tolerance && std::abs(bgr[1] - g) <= tolerance && std::abs(bgr[0] - b) <= tolerance;
}

// link 1 (#1f5fbf) and link 2 (#e07b00) where the true joint angles put them at frame k,
// and the background where they are not
void ExpectArmAt(const cv::Mat& frame, const nlohmann::json& info, const Series& s, double t, int tolerance) {
  std::size_t i = 0;
  while (i + 1 < s.t.size() && s.t[i + 1] <= t) ++i;
  const double l1 = 0.3, l2 = 0.75;  // the koren1987 arm
  const double q1 = s.q1[i], q12 = s.q1[i] + s.q2[i];
  const double ex = l1 * std::cos(q1), ey = l1 * std::sin(q1);
  const cv::Vec3b on1 = PixelAt(frame, info, 0.5 * ex, 0.5 * ey);
  EXPECT_TRUE(Near(on1, 0x1f, 0x5f, 0xbf, tolerance)) << "link 1 at t=" << t << ": " << on1;
  // a quarter along link 2, where even the magnified bending moves it by under 2 px
  const cv::Vec3b on2 = PixelAt(frame, info, ex + 0.25 * l2 * std::cos(q12), ey + 0.25 * l2 * std::sin(q12));
  EXPECT_TRUE(Near(on2, 0xe0, 0x7b, 0x00, tolerance)) << "link 2 at t=" << t << ": " << on2;
  // link 1 turned by 90 degrees: nothing drawn there but the white background (and grid lines)
  const cv::Vec3b off = PixelAt(frame, info, -0.5 * ey, 0.5 * ex);
  EXPECT_GT(off[0] + off[1] + off[2], 3 * 200) << "background at t=" << t << ": " << off;
}

// standard deviation of the grey levels in a 24 x 24 patch at the detector inset's top-left corner
double InsetCornerNoise(const cv::Mat& frame, const nlohmann::json& info) {
  const auto& b = info["detector_box_px"];
  const cv::Rect patch(static_cast<int>(b[0].get<double>()) + 4, static_cast<int>(b[1].get<double>()) + 4, 24, 24);
  cv::Mat grey;
  cv::extractChannel(frame(patch), grey, 1);
  cv::Scalar mean, sd;
  cv::meanStdDev(grey, mean, sd);
  return sd[0];
}

const std::string kScenarios = std::string(BEAMGUIDE_SOURCE_DIR) + "/sim/loop/scenarios/";

// the circle moves both joints: the links' pixels change from frame to frame
TEST(Animate, RunAnimateDrawsTheLinksWhereTheJointAnglesPutThem) {
  const fs::path dir = TempDir("circle");
  const Result r = Cli("run '" + kScenarios + "circle.yaml' --set duration_s=2.5 --no-plots --quiet --animate --out '" +
                       (dir / "run").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const Series s = ReadSeries(dir / "run/timeseries.csv");
  const nlohmann::json info = nlohmann::json::parse(ReadText(dir / "run/animation.json"));
  const int expected = ExpectedFrames(s.t.back() - s.t.front(), 1.0, 25);
  EXPECT_EQ(expected, 63);  // 2.4992 s at 25 fps: frames at 0, 0.04, ..., 2.48
  EXPECT_EQ(info["frames"].get<int>(), expected);
  EXPECT_EQ(info["detector"], "schematic");
  const std::vector<cv::Mat> frames = Decode(dir / "run/animation.mp4");
  ASSERT_EQ(static_cast<int>(frames.size()), expected);
  EXPECT_EQ(frames[0].cols, 1280);
  EXPECT_EQ(frames[0].rows, 720);
  for (int k : {0, 30, expected - 1}) {
    SCOPED_TRACE("frame " + std::to_string(k));
    ExpectArmAt(frames[k], info, s, info["frame_time_s"][k].get<double>(), 40);
  }
  // the link really moved between the first and the last frame: far enough that the test can tell
  std::size_t last = s.t.size() - 1;
  EXPECT_GT(std::abs(s.q1[last] - s.q1[0]) * 0.15 * info["top_view"]["px_per_m_x"].get<double>(), 8.0);
  EXPECT_LT(InsetCornerNoise(frames[30], info), 1.5);  // the schematic detector: a flat square
}

TEST(Animate, GifAtOtherSpeedAndRateWithTheRecordedFrames) {
  const fs::path dir = TempDir("gif");
  Result r = Cli("run '" + kScenarios + "impulse_endpoint.yaml' --set duration_s=1.0 --no-plots --quiet --out '" +
                 (dir / "run").string() + "' --record '" + (dir / "rec").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  r = Cli("animate '" + (dir / "run").string() + "' --out '" + (dir / "a.gif").string() + "' --speed 0.5 --fps 8 " +
          "--dataset '" + (dir / "rec").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const Series s = ReadSeries(dir / "run/timeseries.csv");
  const nlohmann::json info = nlohmann::json::parse(ReadText(dir / "a.json"));
  const int expected = ExpectedFrames(s.t.back() - s.t.front(), 0.5, 8);
  EXPECT_EQ(expected, 16);  // 0.9992 s at half speed and 8 fps: frames 1/16 s apart
  EXPECT_EQ(info["detector"], "recorded frames");
  const std::vector<cv::Mat> frames = Decode(dir / "a.gif");
  ASSERT_EQ(static_cast<int>(frames.size()), expected);
  EXPECT_EQ(frames[0].cols, 1280);
  EXPECT_EQ(frames[0].rows, 720);
  ExpectArmAt(frames[10], info, s, info["frame_time_s"][10].get<double>(), 24);
  EXPECT_GT(InsetCornerNoise(frames[10], info), 3.0);  // the camera's noise in the recorded frame
}

TEST(Animate, BadInputIsOneLineAndAnExitCode) {
  const fs::path dir = TempDir("bad");
  Result r = Cli("animate '" + dir.string() + "' --out '" + (dir / "a.mp4").string() + "'");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find(dir.string() + ": not a run folder (no timeseries.csv)"), std::string::npos) << r.err;
  {
    std::ofstream(dir / "config.yaml") << "arm: {geometry: {link1_length_m: 0.3, link2_length_m: 0.75}}\n";
    std::ofstream(dir / "timeseries.csv") << "time_s,mode,q1_rad\n0,tracking,0\n";
  }
  r = Cli("animate '" + dir.string() + "' --out '" + (dir / "a.mp4").string() + "'");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find((dir / "timeseries.csv").string() + ": missing column q2_rad"), std::string::npos) << r.err;
  r = Cli("animate '" + dir.string() + "' --out '" + (dir / "a.avi").string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown video type '.avi' (use .mp4 or .gif)"), std::string::npos) << r.err;
  r = Cli("animate '" + dir.string() + "' --out '" + (dir / "a.gif").string() + "' --speed 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--speed must be > 0"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "a.mp4"));
}

}  // namespace
