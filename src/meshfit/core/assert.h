#pragma once
//! \file
//! MESHFIT_ENSURE(cond, msg): always-on check, throws InternalError with file, line and msg.
//! MESHFIT_ASSERT(cond, msg): the same in debug builds, nothing in release builds.

#include <sstream>

#include "meshfit/core/error.h"

namespace meshfit::detail {
[[noreturn]] inline void fail_check(const char* cond, const char* file, int line, const std::string& msg) {
  std::ostringstream s;
  s << "internal error: " << msg << " (" << cond << " failed at " << file << ":" << line << ")";
  throw InternalError(s.str());
}
}  // namespace meshfit::detail

#define MESHFIT_ENSURE(cond, msg)                                              \
  do {                                                                         \
    if (!(cond)) {                                                             \
      std::ostringstream meshfit_ensure_s_;                                    \
      meshfit_ensure_s_ << msg;                                                \
      ::meshfit::detail::fail_check(#cond, __FILE__, __LINE__, meshfit_ensure_s_.str()); \
    }                                                                          \
  } while (false)

#ifdef NDEBUG
#define MESHFIT_ASSERT(cond, msg) \
  do {                            \
  } while (false)
#else
#define MESHFIT_ASSERT(cond, msg) MESHFIT_ENSURE(cond, msg)
#endif
