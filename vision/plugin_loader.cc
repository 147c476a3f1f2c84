#include "beamguide/vision/plugin_loader.h"

#include <dlfcn.h>

#include <cstring>
#include <filesystem>
#include <mutex>
#include <utility>

#include "beamguide/common/errors.h"
#include "beamguide/vision/detector_plugin.h"
#include "beamguide/vision/detector_registry.h"

namespace beamguide::vision {

namespace {

namespace fs = std::filesystem;

std::mutex& LoaderMutex() {
  static std::mutex m;
  return m;
}

std::vector<LoadedDetectorPlugin>& Loaded() {
  static std::vector<LoadedDetectorPlugin> loaded;
  return loaded;
}

// Collects a plugin's registrations; they are checked together before any is kept.
class PendingRegistrar final : public DetectorRegistrar {
 public:
  void Add(const std::string& name, SpotDetectorFactory factory) override {
    entries.emplace_back(name, std::move(factory));
  }
  std::vector<std::pair<std::string, SpotDetectorFactory>> entries;
};

std::string LayoutMismatch(const DetectorPluginLayout& plugin) {
  const DetectorPluginLayout here = DetectorPluginLayout::Compiled();
  const std::pair<const char*, std::pair<std::size_t, std::size_t>> fields[] = {
      {"SpotMeasurement", {plugin.spot_measurement, here.spot_measurement}},
      {"ImageFrame", {plugin.image_frame, here.image_frame}},
      {"CameraModel", {plugin.camera_model, here.camera_model}},
      {"SpotDetectorFactory", {plugin.factory, here.factory}},
      {"std::string", {plugin.std_string, here.std_string}}};
  std::string diff;
  for (const auto& [type, sizes] : fields) {
    if (sizes.first != sizes.second) {
      diff += std::string(diff.empty() ? "" : ", ") + "sizeof(" + type + ") " + std::to_string(sizes.first) +
              " there, " + std::to_string(sizes.second) + " here";
    }
  }
  return diff;
}

}  // namespace

LoadedDetectorPlugin LoadDetectorPlugin(const std::string& path) {
  const std::string given = "detector plugin '" + path + "'";
  std::error_code ec;
  if (path.empty()) throw ConfigError("detector plugin '': empty path");
  if (!fs::exists(path, ec)) throw InputError(given + ": no such file");
  if (!fs::is_regular_file(path, ec)) throw InputError(given + ": not a regular file");
  const std::string absolute = fs::canonical(path, ec).string();
  if (ec) throw InputError(given + ": " + ec.message());

  const std::lock_guard<std::mutex> lock(LoaderMutex());
  for (const LoadedDetectorPlugin& p : Loaded()) {
    if (p.path == absolute) return p;
  }
  const std::string who = "detector plugin '" + absolute + "'";
  dlerror();
  void* handle = dlopen(absolute.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    throw InputError(who + ": cannot be loaded: " + (why ? why : "dlopen failed"));
  }
  // a plugin that fails a check is left open: its static objects may already exist
  dlerror();
  void* symbol = dlsym(handle, BEAMGUIDE_DETECTOR_PLUGIN_SYMBOL);
  if (!symbol) {
    throw ConfigError(who + " is not a beamguide detector plugin: it does not define " +
                      BEAMGUIDE_DETECTOR_PLUGIN_SYMBOL +
                      " (write BEAMGUIDE_DETECTOR_PLUGIN(register_function), beamguide/vision/detector_plugin.h)");
  }
  using EntryPoint = const DetectorPluginInfo* (*)();
  const DetectorPluginInfo* info = reinterpret_cast<EntryPoint>(symbol)();
  if (!info) throw ConfigError(who + ": " + BEAMGUIDE_DETECTOR_PLUGIN_SYMBOL + "() returned no plugin information");
  if (info->abi != kDetectorPluginAbi) {
    throw ConfigError(who + " speaks plugin interface " + std::to_string(info->abi) + ", this beamguide " +
                      BEAMGUIDE_VERSION + " loads interface " + std::to_string(kDetectorPluginAbi) +
                      ": rebuild it against this version's installed package");
  }
  const std::string version = info->beamguide_version ? info->beamguide_version : "(none)";
  if (version != BEAMGUIDE_VERSION) {
    throw ConfigError(who + " was built against beamguide " + version + ", this is beamguide " + BEAMGUIDE_VERSION +
                      ": rebuild it against this version's installed package");
  }
  const std::string layout = LayoutMismatch(info->layout);
  if (!layout.empty()) {
    throw ConfigError(who + " was built against beamguide " + version +
                      " headers whose types differ from this build's (" + layout +
                      "): rebuild it against this installation");
  }
  if (!info->register_detectors) throw ConfigError(who + ": no registration function");

  PendingRegistrar pending;
  try {
    info->register_detectors(pending);
  } catch (const std::exception& e) {
    throw ConfigError(who + ": its registration threw: " + e.what());
  } catch (...) {
    throw ConfigError(who + ": its registration threw something that is not a std::exception");
  }
  if (pending.entries.empty()) throw ConfigError(who + " registers no detector");
  // all or nothing: every name checked (against each other too) before one is kept
  for (std::size_t i = 0; i < pending.entries.size(); ++i) {
    CheckNewDetectorName(pending.entries[i].first, who);
    for (std::size_t j = 0; j < i; ++j) {
      if (pending.entries[j].first == pending.entries[i].first) {
        throw ConfigError(who + ": registers detector '" + pending.entries[i].first + "' twice");
      }
    }
    if (!pending.entries[i].second) {
      throw ConfigError(who + ": detector '" + pending.entries[i].first + "' was registered without a factory");
    }
  }
  LoadedDetectorPlugin loaded{absolute, {}};
  for (auto& [name, factory] : pending.entries) {
    RegisterSpotDetector(name, std::move(factory), who);
    loaded.detectors.push_back(name);
  }
  Loaded().push_back(loaded);
  return loaded;
}

std::vector<LoadedDetectorPlugin> LoadedDetectorPlugins() {
  const std::lock_guard<std::mutex> lock(LoaderMutex());
  return Loaded();
}

}  // namespace beamguide::vision
