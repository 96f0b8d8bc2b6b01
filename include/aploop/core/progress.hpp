#pragma once
// Progress reporting for long jobs. On a terminal it redraws one line; in a
// log (not a tty) it prints a line every 10 % so CI logs stay short.

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>

namespace aploop {

class Progress {
 public:
  /// `total` = number of steps; `out` defaults to stderr so stdout stays clean
  /// for data. A quiet Progress prints nothing.
  Progress(std::string label, std::size_t total, bool quiet = false, std::FILE* out = stderr);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Marks `n` more steps done.
  void advance(std::size_t n = 1);
  /// Prints the final line (called by the destructor if not called before).
  void finish();

 private:
  void draw(bool force);
  std::string label_;
  std::size_t total_;
  std::size_t done_ = 0;
  bool quiet_;
  bool tty_;
  bool finished_ = false;
  int last_decile_ = -1;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace aploop
