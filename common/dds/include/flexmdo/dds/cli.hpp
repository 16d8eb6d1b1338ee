#pragma once
// Command-line options every service shares (CLI11), so that each names them
// the same: --dds-profiles, --dds-profile, --domain-id, --discovery-server.
#include "flexmdo/dds/participant.hpp"
#include "flexmdo/dds/request_reply.hpp"
#include "flexmdo/util/errors.hpp"
#include "flexmdo/util/memory.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

namespace flexmdo::dds {

inline void add_participant_options(CLI::App& app, ParticipantOptions& options) {
  app.add_option("--dds-profiles", options.profiles_file,
                 "XML profiles files, ':'-separated (default $FLEXMDO_DDS_PROFILES, else qos.xml:loopback.xml "
                 "of share/flexmdo/profiles beside the executable's folder, copies of deploy/profiles)");
  app.add_option("--dds-profile", options.participant_profile,
                 "participant profile (default $FLEXMDO_DDS_PROFILE, else flexmdo_loopback)");
  app.add_option("--domain-id", options.domain_id,
                 "DDS domain id in [0, 232] (default $FLEXMDO_DOMAIN_ID, else 0)");
  app.add_option("--discovery-server", options.discovery_server,
                 "IPv4:port of a Fast DDS discovery server (default $FLEXMDO_DISCOVERY_SERVER; "
                 "empty: loopback discovery)");
}

/// Options of every `serve`: how often a worker reports progress on the
/// requests it holds, and when it takes its own handler as stuck.
inline void add_server_options(CLI::App& serve, ServerOptions& options) {
  serve.add_option("--progress-period-s", options.progress_period_s,
                   "send REPLY_PROGRESS on every queued or running request this often [s] (default 1; "
                   "clients take a worker silent for 10 s as stalled)")
      ->check(CLI::Range(0.01, 60.0));
  serve.add_option("--handler-deadline-s", options.handler_deadline_s,
                   "a request still running this long is taken as stuck: no more progress, no new work, "
                   "status SERVICE_STALLED until it ends [s] (default 3600)")
      ->check(CLI::Range(0.01, 1e7));
  serve.add_option("--accept-delay-s", options.accept_delay_s,
                   "answer REPLY_ACCEPTED only for a request still queued or running this long after it came; "
                   "a final reply sooner is the acceptance [s] (default 0.05; 0: at once; keep it well below "
                   "the clients' 1 s acceptance timeout)")
      ->check(CLI::Range(0.0, 0.5));
}

/// --concurrent-requests (ServerOptions::concurrent_requests), for a serve
/// whose handler is safe on several threads at once; the default shown is
/// the one `options` holds, the service's own, and `why` says what it is for.
inline void add_concurrency_option(CLI::App& serve, ServerOptions& options, const std::string& why) {
  serve.add_option("--concurrent-requests", options.concurrent_requests,
                   "requests computed at once, each on a thread of its own (default " +
                       std::to_string(options.concurrent_requests) + why + ")")
      ->check(CLI::Range(1, 64));
}

/// Runs the body of a service's main, after keep_freed_memory: a
/// flexmdo::InvalidInput exits 2, any other exception 1, each with its
/// message after the executable's name.
template <class Body>
int run_reporting_errors(const std::string& name, Body body) {
  keep_freed_memory();
  try {
    return body();
  } catch (const flexmdo::InvalidInput& e) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
    return 1;
  }
}

}  // namespace flexmdo::dds
