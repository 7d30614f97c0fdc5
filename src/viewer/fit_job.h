#pragma once
//! \file
//! One fit of a `meshfit view` session in a thread of its own, so that the server keeps answering
//! while it runs: its stage and progress as the pipeline reports them, a cancel that the fit polls
//! (FitOptions::cancel), and its outcome (the fit, or why there is none) once it has ended.

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "viewer/view_fit.h"

namespace meshfit::view {

class FitJob {
 public:
  //! How a fit ended.
  struct Outcome {
    std::shared_ptr<const ViewFit> fit;  //!< the fit, when it ended with one
    bool cancelled = false;
    int status = 200;       //!< the HTTP status the fit's failure maps to (422 refused, 500 a fault)
    std::string error;      //!< why there is no fit (empty with one)
  };

  //! Starts fitting `state` with `options`, reusing `previous` as fit_view does. `estimate`: the
  //! memory estimate it was admitted with, reported with the progress.
  FitJob(std::shared_ptr<const ViewState> state, ViewFitOptions options, std::shared_ptr<const ViewFit> previous, FitMemoryEstimate estimate);
  //! Cancels the fit and waits for its thread.
  ~FitJob();
  FitJob(const FitJob&) = delete;
  FitJob& operator=(const FitJob&) = delete;

  //! Asks the fit to stop; it ends at its next check (the outcome is then `cancelled`).
  void cancel();
  bool cancel_requested() const { return cancel_.load(); }
  //! Whether the fit's thread has ended (its outcome is ready).
  bool finished() const { return finished_.load(std::memory_order_acquire); }
  //! The outcome; joins the thread. \pre finished()
  Outcome take();

  //! {"state": "running" | "cancelling" | "done" | "failed" | "cancelled", "stage", "stage_fraction",
  //!  "fraction" (of the whole fit, from the stages' shares and the pipeline's progress, never
  //!  decreasing), "seconds", "estimate": {"bytes", "patches", "control_points"}, "options"} and,
  //!  once ended, "status" and "error" for a failure, "cancel_seconds" (from the cancel to the end).
  nlohmann::json progress_json() const;

 private:
  void run();
  void on_stage(std::string_view stage);
  void on_progress(double f);

  std::shared_ptr<const ViewState> state_;
  ViewFitOptions options_;
  std::shared_ptr<const ViewFit> previous_;
  FitMemoryEstimate estimate_;
  std::chrono::steady_clock::time_point start_;

  std::atomic<bool> cancel_{false};
  std::atomic<bool> finished_{false};
  mutable std::mutex mutex_;  // guards what follows
  std::string stage_ = "start";
  double stage_fraction_ = 0, fraction_ = 0;
  double seconds_ = -1;         //!< the fit's wall time once ended
  double cancel_seconds_ = -1;  //!< from cancel() to the end, once both happened
  std::chrono::steady_clock::time_point cancelled_at_;
  Outcome outcome_;
  std::thread thread_;  // last: started once everything above is made
};

}  // namespace meshfit::view
