// SHA-256 (FIPS 180-4), to name a file set by its bytes: the frozen benchmark
// dataset prints it so that anyone can check they score the same frames.
//
//   Sha256 h;  h.Update(bytes);  std::string hex = h.HexDigest();  // as sha256sum prints it
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace beamguide {

class Sha256 {
 public:
  Sha256();
  void Update(const void* data, std::size_t size);
  void Update(const std::string& bytes) { Update(bytes.data(), bytes.size()); }
  // Appends a whole file's bytes; throws InputError naming it if it cannot be read.
  void UpdateFile(const std::string& path);
  // The digest as 64 lower-case hex digits; the object is spent afterwards.
  std::string HexDigest();

 private:
  void Block(const std::uint8_t* block);
  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_bytes_ = 0;
};

}  // namespace beamguide
