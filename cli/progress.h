// A one-line progress bar on stderr for jobs longer than a few seconds:
//   bake  [==============>           ]  57%  1.8 s
// Redrawn in place (\r) on a terminal, at most every 100 ms; elsewhere (CI logs, pipes) it
// prints a line at every 10 % so logs stay short.
#pragma once

#include <chrono>
#include <string>

namespace boneless::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();  // finishes the line if done() was not called
  // fraction in [0, 1]; cheap to call often.
  void update(double fraction);
  // Prints 100 % and the total time, ends the line.
  void done();

 private:
  void draw(double fraction);
  std::string label_;
  bool tty_;
  bool finished_ = false;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace boneless::cli
