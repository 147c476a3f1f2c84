// SHA-256 against the FIPS 180-4 example digests (one block, two blocks, a
// million bytes fed in uneven pieces) and a file read back.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "beamguide/common/errors.h"
#include "beamguide/common/sha256.h"

namespace beamguide {
namespace {

std::string Digest(const std::string& bytes) {
  Sha256 h;
  h.Update(bytes);
  return h.HexDigest();
}

TEST(Sha256, MatchesTheStandardsExamples) {
  EXPECT_EQ(Digest(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Digest("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Digest("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, PiecesAndFilesGiveTheSameDigestAsOneBuffer) {
  const std::string million(1000000, 'a');
  Sha256 pieces;
  for (std::size_t at = 0, n = 1; at < million.size(); at += n, n = n * 3 % 1000 + 1) {
    pieces.Update(million.data() + at, std::min(n, million.size() - at));
  }
  EXPECT_EQ(pieces.HexDigest(), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  const auto path = std::filesystem::temp_directory_path() / "beamguide_sha256_test.bin";
  std::ofstream(path, std::ios::binary) << million;
  Sha256 file;
  file.UpdateFile(path.string());
  EXPECT_EQ(file.HexDigest(), Digest(million));
  std::filesystem::remove(path);
  Sha256 none;
  EXPECT_THROW(none.UpdateFile(path.string()), InputError);
}

}  // namespace
}  // namespace beamguide
