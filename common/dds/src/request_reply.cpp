#include "flexmdo/dds/request_reply.hpp"

namespace flexmdo::dds {

void validate(const CallOptions& o) {
  require_positive("CallOptions", "timeout_s", o.timeout_s);
  require_positive("CallOptions", "accept_timeout_s", o.accept_timeout_s);
  require_in_range("CallOptions", "max_attempts", o.max_attempts, 1, 100);
  require_in_range("CallOptions", "discovery_timeout_s", o.discovery_timeout_s, 0, 1e6);
  require_positive("CallOptions", "reply_poll_s", o.reply_poll_s);
  require_positive("CallOptions", "stall_s", o.stall_s);
}

void validate(const ServerOptions& o) {
  require_in_range("ServerOptions", "reply_cache_size", static_cast<double>(o.reply_cache_size), 1, 1e6);
  require_positive("ServerOptions", "poll_s", o.poll_s);
  require_in_range("ServerOptions", "accept_delay_s", o.accept_delay_s, 0, 0.5);
  require_positive("ServerOptions", "progress_period_s", o.progress_period_s);
  require_positive("ServerOptions", "handler_deadline_s", o.handler_deadline_s);
  require_in_range("ServerOptions", "concurrent_requests", o.concurrent_requests, 1, 64);
}

}  // namespace flexmdo::dds
