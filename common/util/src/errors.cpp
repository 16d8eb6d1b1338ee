#include "flexmdo/util/errors.hpp"

namespace flexmdo {

void require_finite(const std::string& where, const std::string& field, double value) {
  if (!std::isfinite(value)) {
    throw InvalidInput(where + ": " + field + " = " + format_value(value) +
                       " is not a finite number; give a finite value");
  }
}

void require_in_range(const std::string& where, const std::string& field, double value,
                      double lo, double hi) {
  require_finite(where, field, value);
  if (value < lo || value > hi) {
    throw InvalidInput(where + ": " + field + " = " + format_value(value) +
                       " is outside the allowed range [" + format_value(lo) + ", " +
                       format_value(hi) + "]");
  }
}

void require_positive(const std::string& where, const std::string& field, double value) {
  require_finite(where, field, value);
  if (!(value > 0.0)) {
    throw InvalidInput(where + ": " + field + " = " + format_value(value) +
                       " must be greater than 0");
  }
}

}  // namespace flexmdo
