// `beamguide render`: writes frames and truth; bad input exits 2 (config) or 3 (files).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

int RunRender(const std::string& args) {
  const std::string cmd = std::string(BEAMGUIDE_CLI) + " render " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string Scenario(const std::string& name) {
  return std::string(BEAMGUIDE_SOURCE_DIR) + "/sim/optics/examples/" + name;
}

TEST(RenderCommand, WritesFramesAndTruth) {
  const auto dir = std::filesystem::temp_directory_path() / "beamguide_render_cli_test";
  std::filesystem::remove_all(dir);
  ASSERT_EQ(RunRender("--scenario " + Scenario("render_camera.yaml") + " --out " + dir.string() + " --frames 3"), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "frame_000002.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "resolved.yaml"));
  std::ifstream csv(dir / "truth.csv");
  std::string line;
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 4);
  ASSERT_EQ(RunRender("--scenario " + Scenario("render_psd.yaml") + " --out " + dir.string() + " --frames 5"), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "samples.csv"));
  std::filesystem::remove_all(dir);
}

TEST(RenderCommand, BadInputExitCodes) {
  const auto dir = std::filesystem::temp_directory_path() / "beamguide_render_cli_bad";
  EXPECT_EQ(RunRender("--scenario /nonexistent/scenario.yaml --out " + dir.string()), 3);
  EXPECT_EQ(RunRender("--scenario " + Scenario("render_camera.yaml") + " --out " + dir.string() +
                " --set camera_renderer.camera.width_px=0"),
            2);
  EXPECT_EQ(RunRender("--scenario " + Scenario("render_camera.yaml") + " --out " + dir.string() +
                " --set camera_renderer.exposure_s=-1"),
            2);
  EXPECT_EQ(RunRender("--scenario " + Scenario("render_camera.yaml") + " --out " + dir.string() + " --set bogus_key=1"), 2);
  std::filesystem::remove_all(dir);
}

}  // namespace
