#include "aploop/core/progress.hpp"

#include <unistd.h>

#include <algorithm>

namespace aploop {

Progress::Progress(std::string label, std::size_t total, bool quiet, std::FILE* out)
    : label_(std::move(label)),
      total_(std::max<std::size_t>(total, 1)),
      quiet_(quiet),
      tty_(isatty(fileno(out)) != 0),
      out_(out),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { finish(); }

void Progress::advance(std::size_t n) {
  done_ = std::min(done_ + n, total_);
  draw(false);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (quiet_) return;
  done_ = std::max(done_, std::size_t{0});
  draw(true);
  if (tty_) std::fputc('\n', out_);
}

void Progress::draw(bool force) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const int percent =
      static_cast<int>(100.0 * static_cast<double>(done_) / static_cast<double>(total_));
  if (tty_) {
    if (!force && now - last_draw_ < std::chrono::milliseconds(100) && done_ != total_) return;
    last_draw_ = now;
    std::fprintf(out_, "\r%s: %zu/%zu (%d %%) %.1f s", label_.c_str(), done_, total_, percent,
                 elapsed);
  } else {
    const int decile = percent / 10;
    if (!force && decile == last_decile_) return;
    if (force && finished_ && decile == last_decile_) return;
    last_decile_ = decile;
    std::fprintf(out_, "%s: %zu/%zu (%d %%) %.1f s\n", label_.c_str(), done_, total_, percent,
                 elapsed);
  }
  std::fflush(out_);
}

}  // namespace aploop
