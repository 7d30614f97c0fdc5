#include "viewer/fit_job.h"

#include <algorithm>
#include <array>
#include <new>
#include <utility>

#include "meshfit/core/cancel.h"
#include "meshfit/layout/edit_transaction.h"

namespace meshfit::view {
namespace {

//! fit_layout's stages in order and their shares of the whole fit, [begin, end): the fit's
//! corrections dominate; the deviation projects every vertex once.
struct StageShare {
  std::string_view name;
  double begin, end;
};
constexpr std::array<StageShare, 5> stage_shares{{{"quadrangulate", 0.00, 0.02},
                                                  {"subdivide", 0.02, 0.04},
                                                  {"cut", 0.04, 0.06},
                                                  {"fit", 0.06, 0.92},
                                                  {"deviation", 0.92, 1.00}}};

const StageShare* share_of(std::string_view stage) {
  for (const StageShare& s : stage_shares)
    if (s.name == stage) return &s;
  return nullptr;
}

double seconds_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

FitJob::FitJob(std::shared_ptr<const ViewState> state, ViewFitOptions options, std::shared_ptr<const ViewFit> previous, FitMemoryEstimate estimate)
    : state_(std::move(state)),
      options_(options),
      previous_(std::move(previous)),
      estimate_(estimate),
      start_(std::chrono::steady_clock::now()),
      thread_([this] { run(); }) {}

FitJob::~FitJob() {
  cancel();
  if (thread_.joinable()) thread_.join();
}

void FitJob::cancel() {
  std::lock_guard lock(mutex_);
  if (cancel_.exchange(true) || finished()) return;
  cancelled_at_ = std::chrono::steady_clock::now();
}

FitJob::Outcome FitJob::take() {
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  return outcome_;
}

void FitJob::on_stage(std::string_view stage) {
  throw_if_cancelled(&cancel_);
  std::lock_guard lock(mutex_);
  stage_ = stage;
  stage_fraction_ = 0;
  if (const StageShare* s = share_of(stage)) fraction_ = std::max(fraction_, s->begin);
}

void FitJob::on_progress(double f) {
  // The pipeline's progress is reported from its loops: the deviation's projection included, which
  // polls no flag of its own.
  throw_if_cancelled(&cancel_);
  std::lock_guard lock(mutex_);
  stage_fraction_ = std::clamp(f, 0.0, 1.0);
  if (const StageShare* s = share_of(stage_)) fraction_ = std::max(fraction_, s->begin + stage_fraction_ * (s->end - s->begin));
}

void FitJob::run() {
  Outcome outcome;
  try {
    const FitMonitor monitor{[this](std::string_view s) { on_stage(s); }, [this](double f) { on_progress(f); }, &cancel_};
    outcome.fit = fit_view(state_, options_, previous_.get(), monitor);
  } catch (const Cancelled&) {
    outcome.cancelled = true;
    outcome.error = "the fit was cancelled";
  } catch (const Error& e) {
    // Refusals of the layout or options (EditRefused, InvalidInputError, TopologyError, SolverError)
    // are about this layout; an InternalError is a fault of meshfit.
    outcome.status = dynamic_cast<const InternalError*>(&e) ? 500 : 422;
    outcome.error = e.what();
  } catch (const std::bad_alloc&) {
    outcome.status = 422;
    outcome.error = "the fit ran out of memory (estimated " + format_bytes(estimate_.bytes) + "): use fewer control points";
  } catch (const std::exception& e) {
    outcome.status = 500;
    outcome.error = std::string("internal: ") + e.what();
  }
  const auto end = std::chrono::steady_clock::now();
  std::lock_guard lock(mutex_);
  seconds_ = seconds_between(start_, end);
  if (cancel_requested()) cancel_seconds_ = seconds_between(cancelled_at_, end);
  if (outcome.fit) fraction_ = stage_fraction_ = 1;
  outcome_ = std::move(outcome);
  finished_.store(true, std::memory_order_release);
}

nlohmann::json FitJob::progress_json() const {
  std::lock_guard lock(mutex_);
  const bool ended = finished();
  std::string state = !ended ? (cancel_requested() ? "cancelling" : "running") : outcome_.fit ? "done" : outcome_.cancelled ? "cancelled" : "failed";
  nlohmann::json j{{"state", state},
                   {"stage", stage_},
                   {"stage_fraction", stage_fraction_},
                   {"fraction", fraction_},
                   {"seconds", ended ? seconds_ : seconds_between(start_, std::chrono::steady_clock::now())},
                   {"estimate", {{"bytes", estimate_.bytes}, {"patches", estimate_.patches}, {"control_points", estimate_.control_points}}},
                   {"options", fit_options_json(options_)}};
  if (ended && !outcome_.fit) {
    j["status"] = outcome_.cancelled ? 409 : outcome_.status;
    j["error"] = outcome_.error;
  }
  if (cancel_seconds_ >= 0) j["cancel_seconds"] = cancel_seconds_;
  return j;
}

}  // namespace meshfit::view
