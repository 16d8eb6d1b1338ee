#pragma once
// Typed errors shared by every component. Bad input from a caller is an
// InvalidInput whose message says what, where, the value and the rule.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace flexmdo {

/// Bad input: a case-file field, a request member, a command-line value.
class InvalidInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Formats a value for an error message, keeping NaN and infinities readable.
template <class T>
std::string format_value(const T& value) {
  std::ostringstream out;
  if constexpr (std::is_floating_point_v<T>) {
    if (std::isnan(value)) return "NaN";
    out.precision(9);
  }
  out << value;
  return out.str();
}

/// Throws InvalidInput "<where>: <field> = <value> is not finite" for NaN or inf.
void require_finite(const std::string& where, const std::string& field, double value);

/// Throws InvalidInput naming field, value and [lo, hi] when value is outside it
/// (or not finite).
void require_in_range(const std::string& where, const std::string& field, double value,
                      double lo, double hi);

/// Throws InvalidInput when value <= 0 (or not finite).
void require_positive(const std::string& where, const std::string& field, double value);
/// The same for names given as literals: the names become strings only to
/// throw (a check in a function called millions of times, e.g. a panel's
/// buckling per optimiser evaluation, then costs no allocation).
inline void require_positive(const char* where, const char* field, double value) {
  if (std::isfinite(value) && value > 0.0) return;
  require_positive(std::string(where), std::string(field), value);
}

}  // namespace flexmdo

namespace flexmdo {

/// A valid request for which no design satisfies the constraints.
class Infeasible : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace flexmdo
