#pragma once
//! \file
//! Progress of a long computation made of phases: a ProgressSpan maps the fraction of one phase
//! into its share of the caller's callback, never lets the reported fraction decrease, and calls
//! the callback only about every 1 % (and once at 1), so that the phases can report as often as
//! they like from their loops.

#include <algorithm>
#include <functional>
#include <memory>

namespace meshfit {

//! A caller's progress callback seen by one phase: `report(f)` with f in [0, 1] of the phase
//! calls the callback with lo + f (hi - lo), clamped to [0, 1], at least as large as every value
//! reported before through this span or any span made from it by `sub`, and only when it has grown
//! by `step` since the last call or reached 1. Copies of a span share that state. Not thread-safe:
//! report from one thread. With no callback every call is a no-op.
class ProgressSpan {
 public:
  ProgressSpan() = default;
  //! The whole of `callback` ([0, 1]); an empty callback gives an inactive span.
  explicit ProgressSpan(std::function<void(double)> callback, double step = 0.01)
      : state_(callback ? std::make_shared<State>(State{std::move(callback), step}) : nullptr) {}

  bool active() const { return state_ != nullptr; }

  //! The fraction f of this span's phase is done.
  void report(double f) const {
    if (!state_) return;
    const double x = std::clamp(lo_ + std::clamp(f, 0.0, 1.0) * (hi_ - lo_), 0.0, 1.0);
    if (x <= state_->last || (x < state_->last + state_->step && x < 1.0)) return;
    state_->last = x;
    state_->callback(x);
  }

  //! The part [a, b] (fractions of this span) as a span of its own.
  ProgressSpan sub(double a, double b) const {
    ProgressSpan s = *this;
    s.lo_ = lo_ + std::clamp(a, 0.0, 1.0) * (hi_ - lo_);
    s.hi_ = lo_ + std::clamp(b, a, 1.0) * (hi_ - lo_);
    return s;
  }

  //! What is left of this span after the largest fraction reported so far: [last, hi] — for a
  //! phase that is started again (a refinement pass) and cannot go back.
  ProgressSpan rest() const {
    ProgressSpan s = *this;
    if (state_) s.lo_ = std::clamp(state_->last, lo_, hi_);
    return s;
  }

  //! A callback for a phase that takes one (options' `progress`): reports through this span.
  //! Empty when the span is inactive, so the phase sees no callback at all.
  std::function<void(double)> callback() const {
    if (!state_) return {};
    return [s = *this](double f) { s.report(f); };
  }

 private:
  struct State {
    std::function<void(double)> callback;
    double step = 0.01;
    double last = -1.0;
  };
  std::shared_ptr<State> state_;
  double lo_ = 0.0, hi_ = 1.0;
};

}  // namespace meshfit
