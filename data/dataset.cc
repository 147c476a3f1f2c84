#include "beamguide/data/dataset.h"

#include <yaml-cpp/yaml.h>

#include <set>

#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"
#include "beamguide/common/utf8.h"

namespace beamguide::data {

const std::vector<std::string>& CoreColumns() {
  static const std::vector<std::string> columns = {
      "index", "time_s", "file", "condition", "beam_on", "on_active_area", "u_px", "v_px",
      "x_m", "y_m", "signal_e", "sigma_u_px", "sigma_v_px", "incidence_rad"};
  return columns;
}

const char* ToString(FrameStorage storage) { return storage == FrameStorage::kRaw ? "raw" : "png"; }

FrameStorage ParseFrameStorage(const std::string& text, const std::string& key) {
  if (text == "png") return FrameStorage::kPng;
  if (text == "raw") return FrameStorage::kRaw;
  throw ConfigError(key + " must be png or raw (got '" + text + "')");
}

double DatasetCondition::Get(const std::string& key, double fallback) const {
  for (const auto& [k, v] : values) {
    if (k == key) return v;
  }
  return fallback;
}

const DatasetCondition* DatasetManifest::FindCondition(const std::string& id) const {
  for (const auto& c : conditions) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

std::string DatasetManifest::ToYaml() const {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << "beamguide-dataset";
  out << YAML::Key << "format_version" << YAML::Value << format_version;
  out << YAML::Key << "sensor" << YAML::Value << sensor;
  out << YAML::Key << "width_px" << YAML::Value << width_px;
  out << YAML::Key << "height_px" << YAML::Value << height_px;
  out << YAML::Key << "bit_depth" << YAML::Value << bit_depth;
  out << YAML::Key << "frame_storage" << YAML::Value << ToString(frame_storage);
  out << YAML::Key << "pixel_pitch_m" << YAML::Value << pixel_pitch_m;
  out << YAML::Key << "gain_e_per_adu" << YAML::Value << gain_e_per_adu;
  out << YAML::Key << "black_level_adu" << YAML::Value << black_level_adu;
  out << YAML::Key << "read_noise_e" << YAML::Value << read_noise_e;
  vision::CameraModel::Params cam = camera;  // the camera always has the frames' size
  cam.width_px = width_px;
  cam.height_px = height_px;
  out << YAML::Key << "camera" << YAML::Value << SaveParams(cam);
  out << YAML::Key << "units" << YAML::Value << YAML::BeginMap
      << YAML::Key << "time" << YAML::Value << "s"
      << YAML::Key << "pixel_position" << YAML::Value << "px (u right, v down, 0 = centre of top-left pixel)"
      << YAML::Key << "detector_position" << YAML::Value << "m (detector plane D)"
      << YAML::Key << "signal" << YAML::Value << "photo-electrons"
      << YAML::Key << "angles" << YAML::Value << "rad"
      << YAML::EndMap;
  out << YAML::Key << "has_truth" << YAML::Value << has_truth;
  out << YAML::Key << "extra_columns" << YAML::Value << YAML::Flow << extra_columns;
  out << YAML::Key << "conditions" << YAML::Value << YAML::BeginSeq;
  for (const auto& c : conditions) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << c.id;
    for (const auto& [k, v] : c.values) out << YAML::Key << k << YAML::Value << v;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "provenance" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : provenance) out << YAML::Key << k << YAML::Value << v;
  out << YAML::EndMap;
  out << YAML::Key << "frame_count" << YAML::Value << frame_count;
  out << YAML::Key << "complete" << YAML::Value << complete;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

namespace {

template <class T>
T Read(const YAML::Node& root, const char* key, const std::string& where, bool required, T fallback) {
  const YAML::Node n = root[key];
  if (!n) {
    if (required) throw InputError(where + ": missing key '" + key + "'");
    return fallback;
  }
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(where + ": key '" + key + "' has an unreadable value (line " +
                     std::to_string(n.Mark().line + 1) + ")");
  }
}

// True for UTF-8 without control characters: a manifest string is written
// back by export, and yaml-cpp writes invalid UTF-8 in a key unquoted, so it
// would not read back the same.
bool IsCleanText(const std::string& s) {
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) return false;
  }
  return Utf8ErrorAt(s) == std::string::npos;
}

// A key or string value: a scalar of clean text, else an InputError naming `what`.
std::string TextOf(const YAML::Node& n, const std::string& where, const std::string& what) {
  const std::string line = " (line " + std::to_string(n.Mark().line + 1) + ")";
  if (!n.IsScalar()) throw InputError(where + ": " + what + " must be a plain text, not a map, list or null" + line);
  if (!IsCleanText(n.Scalar())) {
    throw InputError(where + ": " + what + " holds a control character or is not UTF-8" + line);
  }
  return n.Scalar();
}

}  // namespace

DatasetManifest DatasetManifest::FromYaml(const std::string& text, const std::string& where) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(where + ": not valid YAML (line " + std::to_string(e.mark.line + 1) + "): " + e.msg);
  }
  if (!root.IsMap()) throw InputError(where + ": expected a YAML map");
  static const std::set<std::string> known = {
      "format", "format_version", "sensor", "width_px", "height_px", "bit_depth", "frame_storage", "pixel_pitch_m",
      "gain_e_per_adu", "black_level_adu", "read_noise_e", "camera", "units", "has_truth", "extra_columns", "conditions",
      "provenance", "frame_count", "complete"};
  for (const auto& kv : root) {
    const std::string key = TextOf(kv.first, where, "a key");
    if (!known.count(key)) {
      throw InputError(where + ": unknown key '" + key + "' (line " + std::to_string(kv.first.Mark().line + 1) + ")");
    }
  }
  if (Read<std::string>(root, "format", where, true, "") != "beamguide-dataset") {
    throw InputError(where + ": 'format' must be beamguide-dataset");
  }
  DatasetManifest m;
  m.format_version = Read<int>(root, "format_version", where, true, 0);
  if (m.format_version < kOldestFormatVersion || m.format_version > kFormatVersion) {
    throw InputError(where + ": format_version " + std::to_string(m.format_version) +
                     " is not supported (this build reads " + std::to_string(kOldestFormatVersion) + " to " +
                     std::to_string(kFormatVersion) + ")");
  }
  m.sensor = Read<std::string>(root, "sensor", where, false, "camera");
  if (m.sensor != "camera") throw InputError(where + ": sensor '" + m.sensor + "' is not an imaging sensor");
  m.width_px = Read<int>(root, "width_px", where, true, 0);
  m.height_px = Read<int>(root, "height_px", where, true, 0);
  if (m.width_px < 1 || m.height_px < 1) throw InputError(where + ": width_px and height_px must be >= 1");
  if (!vision::ImageSizeIsSupported(m.width_px, m.height_px)) {
    throw InputError(where + ": width_px x height_px is " + std::to_string(m.width_px) + "x" +
                     std::to_string(m.height_px) + ", beyond the supported " + std::to_string(vision::kMaxImageSidePx) +
                     " px a side and " + std::to_string(vision::kMaxImagePixels) + " pixels");
  }
  m.bit_depth = Read<int>(root, "bit_depth", where, true, 0);
  if (m.bit_depth < 1 || m.bit_depth > 16) throw InputError(where + ": bit_depth must be in 1..16");
  // version 1 knew only PNG frames; version 2 names the storage
  if (root["frame_storage"]) {
    if (m.format_version < 2) throw InputError(where + ": key 'frame_storage' needs format_version 2");
    const std::string storage = Read<std::string>(root, "frame_storage", where, false, "png");
    try {
      m.frame_storage = ParseFrameStorage(storage, "key 'frame_storage'");
    } catch (const ConfigError& e) {
      throw InputError(where + ": " + e.what());
    }
  } else if (m.format_version >= 2) {
    throw InputError(where + ": missing key 'frame_storage' (required from format_version 2)");
  }
  m.pixel_pitch_m = Read<double>(root, "pixel_pitch_m", where, false, 0.0);
  m.gain_e_per_adu = Read<double>(root, "gain_e_per_adu", where, false, 1.0);
  if (!(m.gain_e_per_adu > 0.0)) throw InputError(where + ": gain_e_per_adu must be > 0");
  m.black_level_adu = Read<double>(root, "black_level_adu", where, false, 0.0);
  m.read_noise_e = Read<double>(root, "read_noise_e", where, false, 0.0);
  if (!(m.read_noise_e >= 0.0)) throw InputError(where + ": read_noise_e must be >= 0");
  m.camera.width_px = m.width_px;
  m.camera.height_px = m.height_px;
  if (root["camera"]) {
    try {
      LoadParams(root["camera"], where + ": camera", m.camera);
    } catch (const ConfigError& e) {
      throw InputError(e.what());
    }
    if (m.camera.width_px != m.width_px || m.camera.height_px != m.height_px) {
      throw InputError(where + ": camera size differs from width_px x height_px");
    }
  }
  m.has_truth = Read<bool>(root, "has_truth", where, false, false);
  m.extra_columns = Read<std::vector<std::string>>(root, "extra_columns", where, false, {});
  for (const auto& c : m.extra_columns) {
    for (const auto& core : CoreColumns()) {
      if (c == core) throw InputError(where + ": extra column '" + c + "' repeats a core column");
    }
  }
  if (const YAML::Node conds = root["conditions"]) {
    if (!conds.IsSequence()) throw InputError(where + ": 'conditions' must be a list");
    for (const auto& c : conds) {
      const std::string line = " (line " + std::to_string(c.Mark().line + 1) + ")";
      if (!c.IsMap() || !c["id"]) throw InputError(where + ": each condition needs an 'id'" + line);
      DatasetCondition cond;
      for (const auto& kv : c) {
        const std::string key = TextOf(kv.first, where, "a condition key");
        try {
          if (key == "id") {
            cond.id = TextOf(kv.second, where, "a condition id");
          } else {
            cond.values.emplace_back(key, kv.second.as<double>());
          }
        } catch (const YAML::Exception&) {
          throw InputError(where + ": condition key '" + key + "' is not a number" + line);
        }
      }
      if (m.FindCondition(cond.id)) throw InputError(where + ": condition id '" + cond.id + "' repeats" + line);
      m.conditions.push_back(std::move(cond));
    }
  }
  if (const YAML::Node prov = root["provenance"]) {
    if (!prov.IsMap()) throw InputError(where + ": 'provenance' must be a map");
    for (const auto& kv : prov) {
      m.provenance[TextOf(kv.first, where, "a provenance key")] = TextOf(kv.second, where, "a provenance value");
    }
  }
  m.frame_count = Read<std::int64_t>(root, "frame_count", where, true, 0);
  if (m.frame_count < 0) throw InputError(where + ": frame_count must be >= 0");
  m.complete = Read<bool>(root, "complete", where, true, false);
  return m;
}

}  // namespace beamguide::data
