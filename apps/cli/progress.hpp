#pragma once
/// A terminal progress bar with ETA on stderr; silent when stderr is not a terminal.
#include <chrono>
#include <string>

namespace flowsculpt::cli {

class Progress {
 public:
  Progress(std::string label, long total);
  ~Progress();
  void update(long done);
  void finish();

 private:
  std::string label_;
  long total_;
  bool tty_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace flowsculpt::cli
