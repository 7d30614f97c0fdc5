#pragma once
// Stage progress on stderr for the long-running commands: one line per stage, redrawn in place
// with the elapsed time (and a percentage when the stage reports one) while it runs, when stderr
// is a terminal; nothing at all when quiet or when stderr is not a terminal (unless forced).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace meshfit::cli {

class Progress {
 public:
  //! Enabled when `!quiet` and stderr is a terminal, or `!quiet && force` (--progress: for logs
  //! and tests), which also redraws the line at every whole percent a stage reports, so that a
  //! stage's percentages are printed however short it is.
  explicit Progress(bool quiet, bool force = false);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  //! Ends the running stage (if any) and starts `name`.
  void stage(const std::string& name);
  //! Fraction in [0, 1] of the running stage; thread-safe (forced, the caller's thread draws).
  void fraction(double f);
  //! Ends the running stage.
  void done();
  bool enabled() const { return enabled_; }

 private:
  void draw(bool final_line);
  void ticker();

  bool enabled_ = false;
  bool every_percent_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::thread thread_;
  bool stop_ = false;
  std::string name_;
  bool running_ = false;
  std::chrono::steady_clock::time_point start_;
  std::atomic<double> fraction_{-1.0};
  std::atomic<int> drawn_percent_{-1};  // forced: the last percent drawn in this stage
};

}  // namespace meshfit::cli
