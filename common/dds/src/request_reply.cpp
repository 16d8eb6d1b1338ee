#include "flexmdo/dds/request_reply.hpp"

namespace flexmdo::dds {

void validate(const CallOptions& o) {
  require_positive("CallOptions", "timeout_s", o.timeout_s);
  require_positive("CallOptions", "accept_timeout_s", o.accept_timeout_s);
  require_in_range("CallOptions", "max_attempts", o.max_attempts, 1, 100);
  require_in_range("CallOptions", "discovery_timeout_s", o.discovery_timeout_s, 0, 1e6);
  require_positive("CallOptions", "reply_poll_s", o.reply_poll_s);
}

}  // namespace flexmdo::dds
