#include "core/error.hpp"

#include <cmath>
#include <cstdio>

namespace evar {

std::string fixed(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

double require_finite(double value, const std::string& what) {
  if (!std::isfinite(value)) throw Error(cat(what, ": expected a finite number, found ", value));
  return value;
}

double require_positive(double value, const std::string& what) {
  require_finite(value, what);
  if (!(value > 0.0)) throw Error(cat(what, ": expected a positive length/value, found ", value));
  return value;
}

}  // namespace evar
