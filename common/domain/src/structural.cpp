#include "flexmdo/domain/structural.hpp"

namespace flexmdo::domain {

const char* to_string(DofKind kind) {
  static const char* names[] = {"TX", "TY", "TZ", "RX", "RY", "RZ"};
  return names[static_cast<int>(kind)];
}

}  // namespace flexmdo::domain
