// Whether text is UTF-8, for what must go back out through YAML or JSON
// writers unchanged (dataset manifests, campaign files).
#pragma once

#include <cstddef>
#include <string>

namespace beamguide {

// The offset of the first byte of `s` that does not start or continue a valid
// UTF-8 sequence of 1-4 bytes, or std::string::npos when all of `s` is UTF-8.
inline std::size_t Utf8ErrorAt(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const int extra = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xe ? 2 : (c >> 3) == 0x1e ? 3 : -1;
    if (extra < 0 || (extra > 0 && i + static_cast<std::size_t>(extra) >= s.size())) return i;
    for (int k = 1; k <= extra; ++k) {
      if ((static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]) & 0xc0) != 0x80) return i;
    }
    i += 1 + static_cast<std::size_t>(extra);
  }
  return std::string::npos;
}

}  // namespace beamguide
