#pragma once
// evar::Error — the one exception type for bad input (files, fields, geometry).
//
// A message says what was expected, what was found and where (file, key path, index), e.g.
//   case.json: views[0].projection_matrix: expected 3 rows of 4 numbers, found 3 rows of 3
// Internal invariants use assert(), not Error.
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace evar {

class Error : public std::runtime_error {
public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// `x` with `digits` decimals (printf "%.*f"), for figures in messages: fixed(12.345) = "12.3".
std::string fixed(double x, int digits = 1);

/// Builds a message from any streamable parts: throw Error(cat("found ", n, " peaks")).
template <class... Parts>
std::string cat(Parts&&... parts) {
  std::ostringstream os;
  (os << ... << std::forward<Parts>(parts));
  return os.str();
}

/// Throws Error(cat(parts...)) unless `condition` holds — for preconditions checked once.
template <class... Parts>
void require(bool condition, Parts&&... parts) {
  if (!condition) throw Error(cat(std::forward<Parts>(parts)...));
}

/// Checks that a value is finite and strictly positive (a length, a modulus, a pitch);
/// `what` names it in the message, e.g. "device.json: wire.diameter_mm".
double require_positive(double value, const std::string& what);

/// Checks that a value is finite; `what` names it in the message.
double require_finite(double value, const std::string& what);

}  // namespace evar
