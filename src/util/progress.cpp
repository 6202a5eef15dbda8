#include "util/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace prec {

namespace {
std::string formatSeconds(double s) {
  if (!(s >= 0) || s > 1e7) return "--:--";
  int total = static_cast<int>(s + 0.5);
  char buf[32];
  if (total >= 3600)
    std::snprintf(buf, sizeof buf, "%d:%02d:%02d", total / 3600, (total / 60) % 60, total % 60);
  else
    std::snprintf(buf, sizeof buf, "%02d:%02d", total / 60, total % 60);
  return buf;
}
}  // namespace

ProgressBar::ProgressBar(std::string label, std::uint64_t total, bool enabled)
    : label_(std::move(label)),
      total_(std::max<std::uint64_t>(total, 1)),
      enabled_(enabled),
      tty_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  finish();
}

void ProgressBar::advance(std::uint64_t n) {
  set(done_ + n);
}

void ProgressBar::set(std::uint64_t done) {
  done_ = std::min(done, total_);
  if (!started_) {
    started_ = true;
    base_done_ = done_;
    start_ = std::chrono::steady_clock::now();
  }
  draw(false);
}

void ProgressBar::setNote(const std::string& note) {
  note_ = note;
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  draw(true);
  if (enabled_ && tty_) std::fputc('\n', stderr);
}

void ProgressBar::draw(bool force) {
  if (!enabled_) return;
  auto now = std::chrono::steady_clock::now();
  double frac = static_cast<double>(done_) / static_cast<double>(total_);
  if (!tty_) {
    int decile = static_cast<int>(frac * 10);
    if (decile == last_decile_ && !force) return;
    last_decile_ = decile;
  } else if (!force && now - last_draw_ < std::chrono::milliseconds(100)) {
    return;
  }
  last_draw_ = now;
  double elapsed = std::chrono::duration<double>(now - start_).count();
  double rate = elapsed > 0 ? double(done_ - base_done_) / elapsed : 0;
  double eta = rate > 0 ? (total_ - done_) / rate : -1;
  constexpr int kWidth = 30;
  int filled = static_cast<int>(frac * kWidth);
  std::string bar(filled, '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "%s%s [%s] %5.1f%% %llu/%llu %.1f/s elapsed %s eta %s %s%s",
               tty_ ? "\r" : "", label_.c_str(), bar.c_str(), 100 * frac,
               static_cast<unsigned long long>(done_), static_cast<unsigned long long>(total_),
               rate, formatSeconds(elapsed).c_str(), formatSeconds(eta).c_str(), note_.c_str(),
               tty_ ? "\033[K" : "\n");
  std::fflush(stderr);
}

}  // namespace prec
