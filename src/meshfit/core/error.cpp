#include "meshfit/core/error.h"

namespace meshfit {

int exit_code(const std::exception& e) noexcept {
  if (dynamic_cast<const InvalidInputError*>(&e) || dynamic_cast<const IoError*>(&e) ||
      dynamic_cast<const TopologyError*>(&e)) {
    return 3;
  }
  return 1;
}

}  // namespace meshfit
