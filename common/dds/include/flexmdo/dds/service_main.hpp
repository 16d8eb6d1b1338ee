#pragma once
// The process of a discipline service, the same for every one: a
// participant named after the implementation, its status on flexmdo/status,
// a server on flexmdo/<kind>/request, serving until SIGINT/SIGTERM.
#include "flexmdo/dds/request_reply.hpp"
#include "flexmdo/dds/shutdown.hpp"
#include "flexmdo/dds/status.hpp"
#include "flexmdo/dds/topics.hpp"

#include <iostream>
#include <string>

namespace flexmdo::dds {

/// `make_handler(participant, status)` creates what the handler needs
/// (writers, clients: held by the handler, e.g. in shared_ptrs) and returns
/// the handler. `announce` is added to the "serving as" line.
template <class ReqPS, class RepPS, class MakeHandler>
int run_service(const ParticipantOptions& options, const std::string& kind, const std::string& implementation,
                MakeHandler make_handler, const std::string& announce = "",
                const ServerOptions& server_options = {}) {
  install_shutdown_handlers();
  ParticipantOptions named = options;
  named.name = implementation;
  Participant participant(named);
  const ServiceTopics topics = service_topics(kind);
  StatusPublisher status(participant, make_identity(kind, implementation), topics.request_topic);
  ServiceServer<ReqPS, RepPS> server(participant, topics, status, server_options);
  const auto handler = make_handler(participant, status);
  std::cout << implementation << ": serving as " << status.identity().instance_id << " on '" << topics.request_topic
            << "'" << announce << std::endl;
  server.serve(handler, [] { return shutdown_requested(); });
  std::cout << implementation << ": served " << server.served() << std::endl;
  return 0;
}

}  // namespace flexmdo::dds
