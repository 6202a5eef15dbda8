#pragma once
// A terminal progress bar with rate and ETA for long CLI work (pool generation, training).
// It writes to stderr and redraws at most every 100 ms; when stderr is not a terminal it
// prints a line every 10% instead, so logs stay readable. Rate and ETA count the work done
// since the first update, so a bar that starts part-way (a resumed run) shows this process's rate.
#include <chrono>
#include <cstdint>
#include <string>

namespace prec {

class ProgressBar {
 public:
  ProgressBar(std::string label, std::uint64_t total, bool enabled = true);
  ~ProgressBar();
  void advance(std::uint64_t n = 1);
  void set(std::uint64_t done);
  void setNote(const std::string& note);  // short text shown after the bar, e.g. a loss
  void finish();
  bool isTty() const { return tty_; }

 private:
  void draw(bool force);
  std::string label_;
  std::string note_;
  std::uint64_t total_;
  std::uint64_t done_ = 0;
  bool enabled_;
  bool tty_;
  bool finished_ = false;
  int last_decile_ = -1;
  bool started_ = false;         // set by the first update
  std::uint64_t base_done_ = 0;  // done_ at the first update
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace prec
