// The arm model built once from Params (calibration, step limit, its cache)
// and the presets shipped as YAML files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "beamguide/common/errors.h"
#include "beamguide/sim/arm/arm_model.h"
#include "beamguide/sim/arm/arm_plant.h"

namespace beamguide::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Params = ArmPlant::Params;

TEST(ArmPresets, ShippedFilesHoldThePaperValuesExactly) {
  const std::vector<std::string> names = Params::PresetNames();
  ASSERT_EQ(names, (std::vector<std::string>{"koren1987", "koren1987-rigid"}));
  const Params f = Params::Preset("koren1987");
  const Params r = Params::Preset("koren1987-rigid");
  // the decimal strings in the files are the doubles these expressions give
  EXPECT_EQ(f.link2.tip_stiffness_n_per_mm, 5.0 / 0.6);
  EXPECT_EQ(r.link2.tip_stiffness_n_per_mm, 5.0 / 0.6 * (20.0 / 6.0) * (20.0 / 6.0));
  EXPECT_EQ(f.joint2.backlash_rad, 0.006 * kPi / 180.0);
  EXPECT_EQ(f.initial_q2_rad, 0.5 * kPi);
  EXPECT_EQ(f.link2.first_mode_hz, 6.0);
  EXPECT_EQ(r.link2.first_mode_hz, 20.0);
  EXPECT_EQ(f.link2.segments, 4);
  EXPECT_EQ(r.link2.segments, 2);
  EXPECT_EQ(f.joint1.motor_inertia_kg_m2, 0.3);
  EXPECT_EQ(f.joint1.gear_stiffness_n_m_per_rad, 2.0e5);
  EXPECT_FALSE(f.joint1.encoder_enabled);
  EXPECT_TRUE(f.joint2.encoder_enabled);
  EXPECT_EQ(f.joint2.encoder.counts_per_rev, 512);
  // the tip masses the header documents
  EXPECT_NEAR(ArmPlant::Analyse(f).tip_mass_kg, 5.38, 0.005);
  EXPECT_NEAR(ArmPlant::Analyse(r).tip_mass_kg, 5.39, 0.005);
}

TEST(ArmPresets, UnknownPresetIsAConfigErrorListingTheKnownNames) {
  try {
    Params::Preset("puma560");
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("puma560"), std::string::npos) << m;
    EXPECT_NE(m.find("koren1987, koren1987-rigid"), std::string::npos) << m;
  }
}

TEST(ArmPresets, AnyYamlFileInTheShareFolderIsAPreset) {
  namespace fs = std::filesystem;
  const fs::path share = fs::path(::testing::TempDir()) / "arm_presets_share";
  fs::create_directories(share / "arm_presets");
  std::ofstream(share / "arm_presets" / "lab.yaml") << "link2:\n  first_mode_hz: 8.0\n  segments: 3\n";
  std::ofstream(share / "arm_presets" / "bad.yaml") << "link2:\n  first_mode_herz: 8.0\n";
  const char* before = std::getenv("BEAMGUIDE_SHARE_DIR");
  const std::string saved = before != nullptr ? before : "";
  ::setenv("BEAMGUIDE_SHARE_DIR", share.c_str(), 1);
  const Params lab = Params::Preset("lab");
  EXPECT_EQ(Params::PresetNames(), (std::vector<std::string>{"bad", "lab"}));
  std::string bad;
  try {
    Params::Preset("bad");
  } catch (const ConfigError& e) {
    bad = e.what();
  }
  if (before != nullptr) {
    ::setenv("BEAMGUIDE_SHARE_DIR", saved.c_str(), 1);
  } else {
    ::unsetenv("BEAMGUIDE_SHARE_DIR");
  }
  EXPECT_EQ(lab.link2.first_mode_hz, 8.0);
  EXPECT_EQ(lab.link2.segments, 3);
  EXPECT_EQ(lab.link2.link_mass_kg, Params().link2.link_mass_kg);  // left out: the default
  EXPECT_NE(bad.find("first_mode_herz"), std::string::npos) << bad;
  EXPECT_NE(bad.find("bad.yaml"), std::string::npos) << bad;
}

TEST(ArmModel, ValidatedParamsAreCalibratedOnceAndThePlantReusesTheModel) {
  Params p = Params::Preset("koren1987");
  p.link2.tip_inertia_kg_m2 = 0.0061;  // a model no other test asks for
  p.Validate();
  const std::shared_ptr<const ArmModel> validated = SharedArmModel(p);
  ArmPlant plant(p);
  EXPECT_EQ(&plant.derived(), &validated->derived);  // the same object: not built again
}

TEST(ArmModel, EveryFieldIsPartOfTheCacheKey) {
  const Params p = Params::Preset("koren1987");
  const ArmModel& base = *SharedArmModel(p);
  // tip inertia: a heavier-feeling tip needs less tip mass for the same first mode
  Params q = p;
  q.link2.tip_inertia_kg_m2 *= 2.0;
  EXPECT_LT(SharedArmModel(q)->derived.tip_mass_kg, base.derived.tip_mass_kg);
  // contact damping ratio: the gear damping scales with it
  q = p;
  q.joint2.gear_damping_ratio = 0.4;
  EXPECT_NEAR(SharedArmModel(q)->gear_c[1], 2.0 * base.gear_c[1], 1e-9 * base.gear_c[1]);
  // an angle (the linearisation pose) and a nested child (the encoder) count too
  q = p;
  q.initial_q2_rad = 0.25 * kPi;
  EXPECT_NE(SharedArmModel(q).get(), SharedArmModel(p).get());
  q = p;
  q.joint2.encoder.counts_per_rev = 1024;
  EXPECT_NE(SharedArmModel(q).get(), SharedArmModel(p).get());
  // a bad variant of a cached model still fails
  q = p;
  q.step_s = 0.001;
  EXPECT_THROW(SharedArmModel(q), ConfigError);
  EXPECT_EQ(SharedArmModel(p)->derived.tip_mass_kg, base.derived.tip_mass_kg);
}

TEST(ArmModel, HingeStiffnessGivesTheTargetStaticTipStiffness) {
  const Params p = Params::Preset("koren1987");
  const ArmModel m = BuildArmModel(p);
  // static tip compliance of the chain: sum_i (L2 - x_i)^2 / k, x_i = (i - 1/2) L2 / N
  const double l2 = p.geometry.true_link2_m();
  const int n = p.link2.segments;
  double compliance_m_per_n = 0.0;
  for (int i = 1; i <= n; ++i) compliance_m_per_n += std::pow(l2 - (i - 0.5) * l2 / n, 2) / m.hinge_k;
  EXPECT_NEAR(1.0 / compliance_m_per_n, 1000.0 * p.link2.tip_stiffness_n_per_mm, 1e-9 * m.hinge_k);
  EXPECT_NEAR(m.derived.locked_modes_hz.at(0), 6.0, 1e-9);
  EXPECT_GT(m.derived.step_limit_s, p.step_s);
}

}  // namespace
}  // namespace beamguide::sim
