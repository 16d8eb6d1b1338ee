#include "flexmdo/dds/entities.hpp"

#include <cmath>

namespace flexmdo::dds {

eprosima::fastrtps::Duration_t to_duration(double seconds) {
  if (!(seconds > 0)) return eprosima::fastrtps::Duration_t(0, 0);
  const double whole = std::floor(seconds);
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(whole),
                                        static_cast<uint32_t>((seconds - whole) * 1e9));
}

}  // namespace flexmdo::dds
