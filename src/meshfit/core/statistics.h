#pragma once
//! \file
//! The largest value and root mean square of a set of distances, as reports give them.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

namespace meshfit {

struct MaxRms {
  double max = 0, rms = 0;
};

//! max and sqrt(mean of squares) of `values`, in order; both 0 for none.
inline MaxRms max_rms(std::span<const double> values) {
  MaxRms r;
  double sum = 0;
  for (const double d : values) {
    r.max = std::max(r.max, d);
    sum += d * d;
  }
  r.rms = values.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(values.size()));
  return r;
}

}  // namespace meshfit
