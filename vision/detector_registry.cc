#include "beamguide/vision/detector_registry.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <mutex>
#include <utility>

#include "beamguide/common/errors.h"

namespace beamguide::vision {

namespace {

struct Entry {
  std::string name;
  SpotDetectorFactory factory;
  std::string origin;
};

std::mutex& RegistryMutex() {
  static std::mutex m;
  return m;
}

std::vector<Entry>& Entries() {
  static std::vector<Entry> entries;
  return entries;
}

bool ValidNameChar(char c, bool first) {
  const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
  return alnum || (!first && (c == '-' || c == '_' || c == '.'));
}

// Under the registry's lock.
void CheckLocked(const std::string& name, const std::string& origin) {
  bool valid = !name.empty() && name.size() <= 64;
  for (std::size_t i = 0; valid && i < name.size(); ++i) valid = ValidNameChar(name[i], i == 0);
  if (!valid) {
    throw ConfigError(origin + ": detector name " + QuoteInput(name) +
                      " is not a name (letters, digits, '-', '_', '.', at most 64, starting with a letter or digit)");
  }
  const auto built_in = detail::BuiltInDetectorNames();
  if (std::find(built_in.begin(), built_in.end(), name) != built_in.end()) {
    throw ConfigError(origin + ": detector '" + name + "' has the name of a built-in detector");
  }
  if (name == "all" || name == "psd" || name == "quad-cell") {
    throw ConfigError(origin + ": detector '" + name + "' has a reserved name (all, psd, quad-cell)");
  }
  for (const Entry& e : Entries()) {
    if (e.name == name) throw ConfigError(origin + ": detector '" + name + "' is already registered by " + e.origin);
  }
}

// A plugin's detector under its registered name; exceptions other than ours name it.
class RegisteredDetector final : public SpotDetector {
 public:
  RegisteredDetector(std::unique_ptr<SpotDetector> inner, std::string name, std::string origin)
      : inner_(std::move(inner)), name_(std::move(name)), origin_(std::move(origin)) {}

 private:
  template <class F>
  auto Guard(const char* call, F&& f) {
    try {
      return f();
    } catch (const ConfigError&) {
      throw;
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      throw std::runtime_error("detector '" + name_ + "' (" + origin_ + ") threw from " + call + ": " + e.what());
    }
  }

 public:
  SpotMeasurement Detect(const ImageFrame& frame) override {
    return Guard("Detect", [&] { return inner_->Detect(frame); });
  }
  void Reset() override {
    Guard("Reset", [&] {
      inner_->Reset();
      return 0;
    });
  }
  std::string name() const override { return name_; }
  cv::Rect ReadWindow() const override { return inner_->ReadWindow(); }
  std::optional<SpotMeasurement> DetectInWindow(const ImageFrame& frame) override {
    return Guard("DetectInWindow", [&] { return inner_->DetectInWindow(frame); });
  }

 private:
  std::unique_ptr<SpotDetector> inner_;
  std::string name_;
  std::string origin_;
};

}  // namespace

void CheckNewDetectorName(const std::string& name, const std::string& origin) {
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  CheckLocked(name, origin);
}

void RegisterSpotDetector(const std::string& name, SpotDetectorFactory factory, const std::string& origin) {
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  CheckLocked(name, origin);
  if (!factory) throw ConfigError(origin + ": detector '" + name + "' was registered without a factory");
  Entries().push_back({name, std::move(factory), origin});
}

std::vector<std::string> RegisteredDetectorNames() {
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  std::vector<std::string> names;
  for (const Entry& e : Entries()) names.push_back(e.name);
  return names;
}

std::unique_ptr<SpotDetector> MakeRegisteredDetector(const std::string& name, const YAML::Node& config,
                                                     const CameraModel& camera) {
  SpotDetectorFactory factory;
  std::string origin;
  {
    const std::lock_guard<std::mutex> lock(RegistryMutex());
    for (const Entry& e : Entries()) {
      if (e.name == name) {
        factory = e.factory;
        origin = e.origin;
      }
    }
  }
  if (!factory) return nullptr;
  const std::string who = "detector '" + name + "' (" + origin + ")";
  // the built-ins' tracking-window key, which a scenario keeps when it switches
  // detectors by name, is accepted and not passed on
  YAML::Node given = config;
  if (config && config.IsMap() && config["tracking_window_half_px"]) {
    given = YAML::Clone(config);
    given.remove("tracking_window_half_px");
  }
  std::unique_ptr<SpotDetector> detector;
  try {
    detector = factory(given, camera);
  } catch (const OutputError&) {
    throw;
  } catch (const ConfigError& e) {
    throw ConfigError(who + ": " + e.what());
  } catch (const InputError& e) {
    throw InputError(who + ": " + e.what());
  } catch (const std::exception& e) {
    throw ConfigError(who + ": its factory threw: " + e.what());
  } catch (...) {
    throw ConfigError(who + ": its factory threw something that is not a std::exception");
  }
  if (!detector) throw ConfigError(who + ": its factory returned no detector");
  return std::make_unique<RegisteredDetector>(std::move(detector), name, origin);
}

}  // namespace beamguide::vision
