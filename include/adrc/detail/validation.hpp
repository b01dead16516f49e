// adrc/detail/validation.hpp — helpers for the validate() member of parameter structs.
//
// Messages follow one pattern so that users and tests can rely on it:
//   "<Struct>.<field> = <value>: <what it is> must be <constraint>"
// e.g. "PlantParameters.d = -0.001: backlash length [m] must be > 0 and finite".
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include "adrc/detail/scalar.hpp"
#include "adrc/exceptions.hpp"

namespace adrc::detail {

inline std::string format_value(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

[[noreturn]] inline void fail(const char* where, const char* field, double value,
                              const char* what, const char* constraint) {
  throw adrc::invalid_argument(std::string(where) + "." + field + " = " + format_value(value) +
                               ": " + what + " must be " + constraint);
}

template <typename T>
void require_positive(const char* where, const char* field, const T& x, const char* what) {
  const double v = value_of(x);
  if (!(std::isfinite(v) && v > 0.0)) fail(where, field, v, what, "> 0 and finite");
}

template <typename T>
void require_nonnegative(const char* where, const char* field, const T& x, const char* what) {
  const double v = value_of(x);
  if (!(std::isfinite(v) && v >= 0.0)) fail(where, field, v, what, ">= 0 and finite");
}

template <typename T>
void require_finite(const char* where, const char* field, const T& x, const char* what) {
  const double v = value_of(x);
  if (!std::isfinite(v)) fail(where, field, v, what, "finite");
}

}  // namespace adrc::detail
