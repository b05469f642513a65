#include "cli/progress.h"

#include <algorithm>
#include <cstdio>
#include <unistd.h>

namespace boneless::cli {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), tty_(::isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() {
  if (!finished_ && tty_ && last_decile_ >= 0) std::fputc('\n', stderr);
}

void ProgressBar::update(double fraction) {
  fraction = std::clamp(fraction, 0.0, 1.0);
  auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    draw(fraction);
  } else {
    int decile = int(fraction * 10);
    if (decile == last_decile_) return;
    draw(fraction);
  }
  last_decile_ = int(fraction * 10);
}

void ProgressBar::draw(double fraction) {
  constexpr int kWidth = 30;
  int filled = int(fraction * kWidth);
  std::string bar(kWidth, ' ');
  for (int i = 0; i < filled; ++i) bar[i] = '=';
  if (filled < kWidth) bar[filled] = '>';
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "%s%s [%s] %3d%%  %.1f s%s", tty_ ? "\r" : "", label_.c_str(), bar.c_str(),
               int(fraction * 100 + 0.5), seconds, tty_ ? "" : "\n");
  std::fflush(stderr);
}

void ProgressBar::done() {
  if (finished_) return;
  finished_ = true;
  last_draw_ = {};
  draw(1.0);
  if (tty_) std::fputc('\n', stderr);
}

}  // namespace boneless::cli
