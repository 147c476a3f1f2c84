// The YAML loader: strict keys (an unknown key is an error naming the file
// and the key), defaults for keys not given, nested Child params, angles in
// degrees in files and radians inside, a key given twice in one map (an error
// naming the file, the line and the key: yaml-cpp keeps both and a lookup sees
// only the first); --set overrides; the shortest exact double; save -> load.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"

namespace beamguide {
namespace {

std::string WriteYaml(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

TEST(LoadYamlFile, DuplicateKeysNameFileLineAndKey) {
  const std::string top = WriteYaml("dup_top", "seed: 1\nduration_s: 2.0\nseed: 3\n");
  try {
    LoadYamlFile(top);
    ADD_FAILURE() << "a duplicate key was accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(top + ":3"), std::string::npos) << what;
    EXPECT_NE(what.find("'seed'"), std::string::npos) << what;
  }
  // nested maps and maps inside lists too
  const std::string nested = WriteYaml("dup_nested", "arm:\n  link2: {mass_kg: 1, mass_kg: 2}\n");
  EXPECT_THROW(LoadYamlFile(nested), ConfigError);
  const std::string listed = WriteYaml("dup_list", "segments:\n  - {type: dwell, type: line}\n");
  EXPECT_THROW(LoadYamlFile(listed), ConfigError);
  // the same key in different maps is fine
  const std::string ok = WriteYaml("dup_ok", "a: {x: 1}\nb: {x: 2}\nc: [{x: 1}, {x: 2}]\n");
  EXPECT_EQ(LoadYamlFile(ok)["b"]["x"].as<int>(), 2);
  for (const auto& p : {top, nested, listed, ok}) std::remove(p.c_str());
}

// A Params pair as the blocks write them (DESIGN.md section 3).
struct InnerParams {
  double mass_kg = 1.0;
  int count = 3;
  template <class V>
  void VisitFields(V& v) {
    v("mass_kg", mass_kg);
    v("count", count);
  }
  void Validate() const { RequirePositive(mass_kg, "mass_kg"); }
};

struct OuterParams {
  double length_m = 0.3;
  double angle_rad = 0.1;
  std::string name = "arm";
  bool flag = false;
  std::array<double, 2> window_s{-1.0, -1.0};
  InnerParams inner;
  template <class V>
  void VisitFields(V& v) {
    v("length_m", length_m);
    v.Angle("angle_deg", angle_rad);
    v("name", name);
    v("flag", flag);
    v("window_s", window_s);
    v.Child("inner", inner);
  }
  // Child() does not validate a nested block: the parent's Validate() does
  void Validate() const {
    RequirePositive(length_m, "length_m");
    inner.Validate();
  }
};

std::string ErrorOf(const YAML::Node& node, const std::string& where) {
  OuterParams p;
  try {
    LoadParams(node, where, p);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(LoadParams, ReadsGivenKeysAndKeepsDefaults) {
  OuterParams p;
  LoadParams(YAML::Load("length_m: 0.5\nname: link\nwindow_s: [2.5, 3]\ninner: {count: 7}\n"), "t", p);
  EXPECT_EQ(p.length_m, 0.5);
  EXPECT_EQ(p.name, "link");
  EXPECT_EQ(p.window_s[0], 2.5);
  EXPECT_EQ(p.window_s[1], 3.0);
  EXPECT_EQ(p.inner.count, 7);
  // not given: the defaults, exactly
  EXPECT_EQ(p.angle_rad, 0.1);
  EXPECT_FALSE(p.flag);
  EXPECT_EQ(p.inner.mass_kg, 1.0);
  // a null node (an empty file, a block not given) keeps every default
  OuterParams q;
  q.length_m = 0.25;
  LoadParams(YAML::Node(), "t", q);
  EXPECT_EQ(q.length_m, 0.25);
  EXPECT_EQ(q.inner.count, 3);
}

TEST(LoadParams, UnknownKeyNamesFileAndKey) {
  const std::string path = WriteYaml("unknown_key", "length_m: 0.5\nlenght_m: 0.6\n");
  const std::string what = ErrorOf(LoadYamlFile(path), path);
  EXPECT_TRUE(Contains(what, path)) << what;
  EXPECT_TRUE(Contains(what, "unknown key 'lenght_m'")) << what;
  EXPECT_TRUE(Contains(what, "length_m")) << what;  // the known keys are listed
  std::remove(path.c_str());
  // in a nested block the message names the key path
  const std::string nested = ErrorOf(YAML::Load("inner: {mas_kg: 2}"), "scn.yaml: arm");
  EXPECT_TRUE(Contains(nested, "scn.yaml: arm.inner")) << nested;
  EXPECT_TRUE(Contains(nested, "'mas_kg'")) << nested;
  // the radians name of an angle is not a key: files hold degrees
  EXPECT_TRUE(Contains(ErrorOf(YAML::Load("angle_rad: 1"), "t"), "unknown key 'angle_rad'"));
}

// found by fuzzing: a map or list as a key was a yaml-cpp conversion error (an "internal error")
TEST(LoadParams, KeyThatIsNotANameIsAConfigError) {
  for (const char* text : {"{}: 1", "[a, b]: 1", "{length_m: 1}: 2", "~: 1"}) {
    EXPECT_TRUE(Contains(ErrorOf(YAML::Load(text), "det"), "det: a key must be a name")) << text;
    const std::string path = WriteYaml("key_not_a_name", std::string("inner:\n  ") + text + "\n");
    try {
      LoadYamlFile(path);
      ADD_FAILURE() << "accepted " << text;
    } catch (const ConfigError& e) {
      EXPECT_TRUE(Contains(e.what(), path + ":2: a key must be a name")) << e.what();
    }
    std::remove(path.c_str());
  }
}

TEST(LoadParams, BadValuesAreConfigErrorsNamingTheKey) {
  const std::string bad = ErrorOf(YAML::Load("length_m: abc"), "scn.yaml: arm");
  EXPECT_TRUE(Contains(bad, "scn.yaml: arm.length_m")) << bad;
  EXPECT_TRUE(Contains(bad, "'abc'")) << bad;
  EXPECT_TRUE(Contains(ErrorOf(YAML::Load("length_m:"), "t"), "t.length_m: value is empty"));
  EXPECT_TRUE(Contains(ErrorOf(YAML::Load("inner: {count: 2.5}"), "t"), "t.inner.count"));
  EXPECT_TRUE(Contains(ErrorOf(YAML::Load("[1, 2]"), "t"), "t: expected a map of keys"));
  EXPECT_TRUE(Contains(ErrorOf(YAML::Load("inner: 3"), "t"), "t.inner: expected a map of keys"));
  // Validate() runs after loading, and its message is prefixed with `where`
  const std::string invalid = ErrorOf(YAML::Load("length_m: -1"), "scn.yaml: arm");
  EXPECT_TRUE(Contains(invalid, "scn.yaml: arm: length_m must be > 0")) << invalid;
  EXPECT_TRUE(Contains(ErrorOf(YAML::Load("inner: {mass_kg: 0}"), "t"), "t: mass_kg must be > 0"));
  EXPECT_EQ(ErrorOf(YAML::Load("length_m: 2"), "t"), "");
}

TEST(LoadParams, AnglesAreDegreesInFilesAndRadiansInside) {
  OuterParams p;
  LoadParams(YAML::Load("angle_deg: 90"), "t", p);
  EXPECT_EQ(p.angle_rad, M_PI / 2);
  LoadParams(YAML::Load("angle_deg: -180"), "t", p);
  EXPECT_EQ(p.angle_rad, -M_PI);
  LoadParams(YAML::Load("angle_deg: 0.006"), "t", p);
  EXPECT_NEAR(p.angle_rad, 0.006 * M_PI / 180.0, 1e-20);
  // an angle not given keeps its default exactly (0.3 rad would come back
  // 1 ulp low through a rad -> deg -> rad trip)
  OuterParams q;
  q.angle_rad = 0.3;
  LoadParams(YAML::Load("length_m: 1"), "t", q);
  EXPECT_EQ(q.angle_rad, 0.3);
}

TEST(LoadYamlFile, MissingFileIsInputErrorMalformedIsConfigErrorWithLine) {
  EXPECT_THROW(LoadYamlFile("/nonexistent/beamguide.yaml"), InputError);
  const std::string path = WriteYaml("malformed", "a: 1\nb: [1, 2\n");
  try {
    LoadYamlFile(path);
    ADD_FAILURE() << "malformed YAML was accepted";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), path + ":")) << e.what();
    EXPECT_TRUE(Contains(e.what(), "malformed YAML")) << e.what();
  }
  std::remove(path.c_str());
}

TEST(ApplyOverride, CreatesMapsAndParsesTheValueAsYaml) {
  YAML::Node root;  // null: becomes a map
  ApplyOverride(root, "arm.link2.mass_kg=2.5");
  ASSERT_TRUE(root.IsMap());
  EXPECT_EQ(root["arm"]["link2"]["mass_kg"].as<double>(), 2.5);
  ApplyOverride(root, "arm.link2.length_m=0.75");  // a sibling: the first key stays
  EXPECT_EQ(root["arm"]["link2"]["mass_kg"].as<double>(), 2.5);
  EXPECT_EQ(root["arm"]["link2"]["length_m"].as<double>(), 0.75);
  ApplyOverride(root, "arm.link2.mass_kg=3");  // replaces
  EXPECT_EQ(root["arm"]["link2"]["mass_kg"].as<double>(), 3.0);
  ApplyOverride(root, "window_s=[2.5, 3]");
  ASSERT_TRUE(root["window_s"].IsSequence());
  EXPECT_EQ(root["window_s"][1].as<double>(), 3.0);
  ApplyOverride(root, "inner={count: 7}");
  EXPECT_EQ(root["inner"]["count"].as<int>(), 7);
  ApplyOverride(root, "name=a=b");  // only the first '=' splits
  EXPECT_EQ(root["name"].as<std::string>(), "a=b");
  // a numeric key indexes into an existing list
  YAML::Node list = YAML::Load("disturbances: [{time_s: 1}, {time_s: 2}]");
  ApplyOverride(list, "disturbances.1.time_s=2.5");
  EXPECT_EQ(list["disturbances"][1]["time_s"].as<double>(), 2.5);
  EXPECT_EQ(list["disturbances"][0]["time_s"].as<double>(), 1.0);
  ApplyOverride(list, "disturbances.0={time_s: 0.5}");
  EXPECT_EQ(list["disturbances"][0]["time_s"].as<double>(), 0.5);
  // an override feeds LoadParams like a file would
  YAML::Node block = YAML::Load("length_m: 0.5");
  ApplyOverride(block, "inner.mass_kg=2");
  OuterParams p;
  LoadParams(block, "t", p);
  EXPECT_EQ(p.inner.mass_kg, 2.0);
  EXPECT_EQ(p.length_m, 0.5);
}

TEST(ApplyOverride, MalformedAssignmentsAreConfigErrors) {
  YAML::Node root = YAML::Load("a: 1\nlist: [1, 2]\n");
  for (const char* bad : {"a", "=1", "a..b=1", ".a=1", "a.=1", "x=[1, 2", "a.b=1", "list.2=5", "list.-1=5",
                          "list.x=5", "list.1x=5"}) {
    YAML::Node copy = YAML::Clone(root);
    try {
      ApplyOverride(copy, bad);
      ADD_FAILURE() << "accepted --set " << bad;
    } catch (const ConfigError& e) {
      EXPECT_TRUE(Contains(e.what(), std::string("--set ") + bad)) << e.what();
    }
  }
}

std::string ShortestText(double x) { return ShortestDouble(x).Scalar(); }

TEST(ShortestDouble, FewestDigitsThatReadBackExactly) {
  EXPECT_EQ(ShortestText(0.0008), "0.0008");
  EXPECT_EQ(ShortestText(0.1), "0.1");
  EXPECT_EQ(ShortestText(0.75), "0.75");
  EXPECT_EQ(ShortestText(-2.5), "-2.5");
  EXPECT_EQ(ShortestText(0.0), "0");
  EXPECT_EQ(ShortestText(632.8e-9), "6.328e-07");
  EXPECT_EQ(ShortestText(1.0 / 3.0), "0.3333333333333333");  // 16 digits
  EXPECT_EQ(ShortestText(0.1 + 0.2), "0.30000000000000004");  // 17
  // random bit patterns over the whole range (finite ones) read back to the same bits
  std::mt19937_64 gen(20261217);
  int checked = 0;
  while (checked < 5000) {
    const std::uint64_t bits = gen();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isfinite(x)) continue;
    const std::string text = ShortestText(x);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), x) << text;
    EXPECT_EQ(YAML::Load(text).as<double>(), x) << text;
    EXPECT_LE(text.size(), 24u) << text;  // never longer than %.17g of the same value
    ++checked;
  }
  // and plain decimals of a few digits stay as typed
  std::uniform_int_distribution<int> mantissa(1, 999999);
  std::uniform_int_distribution<int> exponent(-12, 6);
  for (int i = 0; i < 2000; ++i) {
    char typed[32];
    std::snprintf(typed, sizeof typed, "%de%d", mantissa(gen), exponent(gen));
    const double x = std::strtod(typed, nullptr);
    char expect[40];
    std::snprintf(expect, sizeof expect, "%.6g", x);
    EXPECT_EQ(ShortestText(x), expect) << typed;
  }
}

TEST(ShortestDouble, NonFiniteValuesReadBack) {
  EXPECT_TRUE(std::isinf(YAML::Load(YAML::Dump(ShortestDouble(HUGE_VAL))).as<double>()));
  EXPECT_TRUE(std::isnan(YAML::Load(YAML::Dump(ShortestDouble(std::nan("")))).as<double>()));
}

TEST(SaveParams, LoadParamsReadsBackWhatSaveParamsWrote) {
  OuterParams saved;
  saved.length_m = 0.1 + 0.2;
  saved.angle_rad = 0.006 * M_PI / 180.0;
  saved.name = "link 2";
  saved.flag = true;
  saved.window_s = {1.0 / 3.0, 2.75};
  saved.inner.mass_kg = 0.0008;
  saved.inner.count = -4;
  const YAML::Node node = SaveParams(saved);
  // every field is written, defaults included, angles in degrees, doubles shortest
  EXPECT_EQ(node["inner"]["mass_kg"].Scalar(), "0.0008");
  EXPECT_EQ(node["angle_deg"].Scalar(), "0.006");
  EXPECT_FALSE(node["angle_rad"]);
  EXPECT_EQ(SaveParams(OuterParams{}).size(), 6u);
  // through text, as a run folder's resolved config is
  OuterParams loaded;
  LoadParams(YAML::Load(YAML::Dump(node)), "resolved.yaml", loaded);
  EXPECT_EQ(loaded.length_m, saved.length_m);
  EXPECT_EQ(loaded.name, saved.name);
  EXPECT_EQ(loaded.flag, saved.flag);
  EXPECT_EQ(loaded.window_s, saved.window_s);
  EXPECT_EQ(loaded.inner.mass_kg, saved.inner.mass_kg);
  EXPECT_EQ(loaded.inner.count, saved.inner.count);
  // the angle makes the rad -> deg -> rad trip: exact to one rounding
  EXPECT_LE(std::fabs(loaded.angle_rad - saved.angle_rad), saved.angle_rad * std::numeric_limits<double>::epsilon());
  // and saving what was loaded gives the same text
  EXPECT_EQ(YAML::Dump(SaveParams(loaded)), YAML::Dump(node));
}

}  // namespace
}  // namespace beamguide
