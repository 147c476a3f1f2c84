#include "beamguide/data/library_messages.h"

#include <cctype>
#include <cstdarg>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <streambuf>

extern "C" {
#include <libavutil/log.h>
}

namespace beamguide::data {

namespace {

// The capture buffer of this thread, or null when this thread is not capturing.
thread_local std::string* t_kept = nullptr;

// An unbuffered filter in front of std::cerr's own buffer: it holds no state besides the
// buffer it forwards to, so writes from several threads are as safe as they were.
class RoutingBuf final : public std::streambuf {
 public:
  explicit RoutingBuf(std::streambuf* out) : out_(out) {}

 protected:
  int_type overflow(int_type ch) override {
    if (traits_type::eq_int_type(ch, traits_type::eof())) return traits_type::not_eof(ch);
    if (t_kept) {
      t_kept->push_back(traits_type::to_char_type(ch));
      return ch;
    }
    return out_->sputc(traits_type::to_char_type(ch));
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (t_kept) {
      t_kept->append(s, static_cast<std::size_t>(n));
      return n;
    }
    return out_->sputn(s, n);
  }
  int sync() override { return t_kept ? 0 : out_->pubsync(); }

 private:
  std::streambuf* out_;
};

void OnFfmpegLog(void* avcl, int level, const char* fmt, va_list args) {
  if (!t_kept) {
    av_log_default_callback(avcl, level, fmt, args);
    return;
  }
  if (level > av_log_get_level()) return;
  char line[512];
  int prefix = 0;  // no "[mov,mp4 @ 0x...]" prefix: it names a pointer, not the file
  av_log_format_line(avcl, level, fmt, args, line, sizeof(line), &prefix);
  t_kept->append(line);
}

}  // namespace

void RouteLibraryMessages() {
  static std::once_flag once;
  std::call_once(once, [] {
    // never destroyed: std::cerr may be written to until the very end of the program
    static RoutingBuf* routing = new RoutingBuf(std::cerr.rdbuf());
    std::cerr.rdbuf(routing);
    av_log_set_callback(OnFfmpegLog);
  });
}

LibraryMessageCapture::LibraryMessageCapture() : previous_(t_kept) {
  RouteLibraryMessages();
  t_kept = &kept_;
}

LibraryMessageCapture::~LibraryMessageCapture() { t_kept = previous_; }

std::string ShortenOpenCvMessage(const std::string& text) {
  const std::size_t error = text.find("error: (");
  if (text.find("OpenCV(") == std::string::npos || error == std::string::npos) return text;
  const std::size_t close = text.find(") ", error);
  if (close == std::string::npos) return text;
  std::string what = text.substr(close + 2);
  const std::size_t in_function = what.rfind(" in function");
  if (in_function != std::string::npos) what.erase(in_function);
  // keep what OpenCV was doing ("imread_('x.tif'): can't read data: ") without the path
  const std::size_t open = text.find("OpenCV(");
  std::string doing = text.substr(0, open);
  const std::size_t colon = doing.find("): ");
  if (doing.rfind("imread_(", 0) == 0 && colon != std::string::npos) doing.erase(0, colon + 3);
  return doing + what;
}

std::string LibraryMessageCapture::Summary() const {
  std::string folded;
  bool space = false;
  for (const char c : kept_) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      space = !folded.empty();
      continue;
    }
    if (space) folded.push_back(' ');
    space = false;
    folded.push_back(c);
  }
  folded = ShortenOpenCvMessage(folded);
  constexpr std::size_t kMaxChars = 300;
  if (folded.size() > kMaxChars) folded = folded.substr(0, kMaxChars) + "...";
  return folded;
}

}  // namespace beamguide::data
