#pragma once
//! \file
//! The largest value and root mean square of a set of distances, as reports give them.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <span>

namespace meshfit {

struct MaxRms {
  double max = 0, rms = 0;
};

//! max and sqrt(mean of squares) of the values of all `parts`, taken in order; both 0 for none.
inline MaxRms max_rms(std::initializer_list<std::span<const double>> parts) {
  MaxRms r;
  double sum = 0;
  std::size_t count = 0;
  for (const std::span<const double> values : parts) {
    for (const double d : values) {
      r.max = std::max(r.max, d);
      sum += d * d;
    }
    count += values.size();
  }
  r.rms = count == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(count));
  return r;
}

inline MaxRms max_rms(std::span<const double> values) { return max_rms({values}); }

}  // namespace meshfit
