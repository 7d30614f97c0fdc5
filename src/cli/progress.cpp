#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "meshfit/core/stopwatch.h"

namespace meshfit::cli {

Progress::Progress(bool quiet, bool force) : enabled_(!quiet && (force || isatty(STDERR_FILENO) == 1)), every_percent_(enabled_ && force) {
  if (enabled_) thread_ = std::thread([this] { ticker(); });
}

Progress::~Progress() {
  done();
  if (!enabled_) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void Progress::stage(const std::string& name) {
  if (!enabled_) return;
  done();
  std::lock_guard<std::mutex> lock(mutex_);
  name_ = name;
  running_ = true;
  start_ = std::chrono::steady_clock::now();
  fraction_ = -1.0;
  drawn_percent_ = -1;
  draw(false);
}

void Progress::fraction(double f) {
  if (!enabled_) return;
  fraction_ = std::clamp(f, 0.0, 1.0);
  if (!every_percent_) return;
  const int percent = static_cast<int>(std::lround(100 * fraction_.load()));
  if (drawn_percent_.exchange(percent) == percent) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (running_) draw(false);
}

void Progress::done() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!running_) return;
  draw(true);
  running_ = false;
}

// Called with the mutex held.
void Progress::draw(bool final_line) {
  const double seconds = seconds_since(start_);
  const double f = fraction_;
  char line[160];
  if (final_line) {
    std::snprintf(line, sizeof line, "\r\033[K%-16s done in %.2f s\n", name_.c_str(), seconds);
  } else if (f >= 0) {
    const int width = 24, filled = static_cast<int>(std::lround(f * width));
    std::snprintf(line, sizeof line, "\r\033[K%-16s [%-*.*s] %3d%%  %.1f s", name_.c_str(), width, filled,
                  "########################", static_cast<int>(std::lround(100 * f)), seconds);
  } else {
    std::snprintf(line, sizeof line, "\r\033[K%-16s ...  %.1f s", name_.c_str(), seconds);
  }
  std::fputs(line, stderr);
  std::fflush(stderr);
}

void Progress::ticker() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, std::chrono::milliseconds(200));
    // Redrawn only once a stage has run for a second: short stages print their final line only.
    if (running_ && !stop_ && std::chrono::steady_clock::now() - start_ > std::chrono::seconds(1)) draw(false);
  }
}

}  // namespace meshfit::cli
