#pragma once
// Third-party libraries (libpng, libjpeg, libtiff, FFmpeg, V4L2 inside
// OpenCV) print their own warnings straight to file descriptor 2, which would
// break the "one line per error" rule. While a QuietStderr lives, fd 2 points
// to /dev/null; a process-wide mutex serialises the scopes. Hold it only
// around the library call, never around code that reports our own errors.

#include <mutex>

namespace aploop {

class QuietStderr {
 public:
  QuietStderr();
  ~QuietStderr();
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  std::unique_lock<std::mutex> lock_;
  int saved_ = -1;
};

}  // namespace aploop
