#include "tests/fuzz/fuzz_support.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace beamguide::fuzz {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void Fail(const std::string& what) {
  std::fprintf(stderr, "fuzz: %s\n", what.c_str());
  std::abort();
}

struct Scratch {
  std::string dir;
  Scratch() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/beamguide-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) Fail("cannot create a scratch folder from " + pattern);
    dir = pattern;
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

}  // namespace

const std::string& ScratchDir() {
  static const Scratch scratch;
  return scratch.dir;
}

void WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) Fail("cannot write " + path);
}

std::vector<std::string> SplitParts(const std::uint8_t* data, std::size_t size, std::size_t max_parts) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::string sep = kPartSeparator;
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (parts.size() + 1 < max_parts) {
    const auto at = input.find(sep, start);
    if (at == std::string::npos) break;
    parts.push_back(input.substr(start, at + 1 - start));  // keeps its last newline
    start = at + sep.size();
  }
  parts.push_back(input.substr(start));
  return parts;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    auto end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

void LinkFilesOf(const std::string& source_dir, const std::string& dir) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(source_dir, ec)) {
    if (!entry.is_regular_file()) continue;
    fs::create_symlink(fs::absolute(entry.path()), fs::path(dir) / entry.path().filename(), ec);
  }
  if (ec) Fail("cannot link the files of " + source_dir + " into " + dir + ": " + ec.message());
}

}  // namespace beamguide::fuzz
