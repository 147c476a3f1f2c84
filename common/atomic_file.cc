#include "beamguide/common/atomic_file.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "beamguide/common/errors.h"

namespace beamguide {

void WriteFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError("cannot open " + tmp + " for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) throw OutputError("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw OutputError("cannot rename " + tmp + " to " + path);
  }
}

void PrepareOutputFolder(const std::string& dir, const std::string& what) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create " + what + " " + dir + ": " + ec.message());
  const std::string probe = dir + "/.beamguide_write_test";
  {
    std::ofstream out(probe, std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError("cannot write into " + what + " " + dir);
  }
  std::remove(probe.c_str());
}

}  // namespace beamguide
