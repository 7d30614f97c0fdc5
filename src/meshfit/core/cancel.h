#pragma once
//! \file
//! Stopping a long computation from another thread: the caller owns a std::atomic<bool>, hands the
//! computation a pointer to it (FitOptions::cancel), and sets it; the computation polls it at its
//! checks and throws Cancelled at the first one after it was set. A null pointer never cancels.

#include <atomic>

#include "meshfit/core/error.h"

namespace meshfit {

//! The computation was stopped because its caller set its cancel flag; it has no result.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

//! Whether `flag` is set (false for null). Cheap: a relaxed load, for loops' bodies.
inline bool cancel_requested(const std::atomic<bool>* flag) { return flag && flag->load(std::memory_order_relaxed); }

//! \throw Cancelled when `flag` is set.
inline void throw_if_cancelled(const std::atomic<bool>* flag) {
  if (cancel_requested(flag)) throw Cancelled();
}

}  // namespace meshfit
