#pragma once
// Messages that OpenCV's image readers (on std::cerr) and FFmpeg (through av_log) print
// while decoding a bad file, kept so that our one-line error can say what the library
// found, instead of the library's lines appearing on stderr before ours.

#include <string>

namespace beamguide::data {

// Routes std::cerr and FFmpeg's log through a filter that, on a thread inside a
// LibraryMessageCapture, keeps what is written, and on every other thread passes it on
// unchanged. Installed once; call it before other threads write to std::cerr (opening a
// frame source does).
void RouteLibraryMessages();

// While alive, what OpenCV and FFmpeg write from this thread is kept, not printed.
class LibraryMessageCapture {
 public:
  LibraryMessageCapture();
  ~LibraryMessageCapture();
  LibraryMessageCapture(const LibraryMessageCapture&) = delete;
  LibraryMessageCapture& operator=(const LibraryMessageCapture&) = delete;

  // What was kept, as one line: OpenCV's "imread_(...): ... error: (-2:...) TEXT in
  // function ..." shortened to its TEXT, runs of white space folded, at most 300
  // characters. Empty when nothing was written.
  std::string Summary() const;

 private:
  std::string* previous_;
  std::string kept_;
};

// The OpenCV exception text "OpenCV(4.6.0) file:line: error: (-2:Unspecified error) TEXT
// in function 'f'" as TEXT; any other text unchanged. Exposed for its test.
std::string ShortenOpenCvMessage(const std::string& text);

}  // namespace beamguide::data
