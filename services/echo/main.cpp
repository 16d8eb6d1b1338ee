// flexmdo-echo: the diagnostic service. Checks that services on this host or
// on other workstations reach each other, and measures what DDS costs.
//
//   flexmdo-echo serve                       answer echo requests until SIGINT/SIGTERM
//   flexmdo-echo ping --count 5              send requests to a running echo service
//   flexmdo-echo publish-matrices --dofs 1024   publish a large state sample (late joiners get it)
//   flexmdo-echo subscribe-matrices          receive it and check its checksum
//   flexmdo-echo self-test                   the handler in-process, no DDS
//   flexmdo-echo fault hang|forge            a misbehaving worker, for tests:
//       hang:  announces itself, accepts every request meant for it, never answers;
//       forge: answers every request first, in the name of the worker it was
//              sent to (its instance id copied from the open request), with
//              a wrong payload, and announces itself under that id too
#include "echo_node.hpp"

#include "flexmdo/dds/cli.hpp"
#include "flexmdo/dds/request_reply.hpp"
#include "flexmdo/dds/shutdown.hpp"
#include "flexmdo/dds/topics.hpp"
#include "flexmdo/util/checksum.hpp"
#include "flexmdo/util/errors.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

namespace flexmdo {

using EchoClient = dds::RequestClient<EchoRequestPubSubType, EchoReplyPubSubType>;
using EchoServer = dds::ServiceServer<EchoRequestPubSubType, EchoReplyPubSubType>;

int serve(const dds::ParticipantOptions& popts, const std::string& implementation,
          double lease_s, const dds::ServerOptions& sopts) {
  dds::install_shutdown_handlers();
  dds::Participant participant([&] {
    auto o = popts;
    o.name = implementation;
    return o;
  }());
  const auto topics = dds::service_topics("echo");
  dds::StatusOptions status_options;
  status_options.lease_s = lease_s;
  status_options.period_s = std::min(0.5, lease_s / 4);
  status_options.min_interval_s = std::min(status_options.min_interval_s, status_options.period_s);
  dds::StatusPublisher status(participant, dds::make_identity("echo", implementation),
                              topics.request_topic, status_options);
  EchoServer server(participant, topics, status, sopts);
  std::cout << implementation << ": serving as " << status.identity().instance_id << " on '"
            << topics.request_topic << "' (domain " << participant.options().domain_id << ")"
            << std::endl;
  server.serve(
      [](const EchoRequest& req, EchoReply& rep) { echo::handle(req, rep); },
      [] { return dds::shutdown_requested(); });
  std::cout << implementation << ": served " << server.served() << std::endl;
  return 0;
}

int ping(const dds::ParticipantOptions& popts, int count, unsigned doubles, double timeout_s,
         double work_time_s, double stall_s) {
  dds::install_shutdown_handlers();
  dds::Participant participant(popts);
  dds::StatusTracker tracker(participant);
  EchoClient client(participant, dds::service_topics("echo"),
                    dds::make_identity("echo-client", "flexmdo-echo"), tracker);
  dds::CallOptions call;
  call.timeout_s = timeout_s;
  call.discovery_timeout_s = timeout_s;
  call.stall_s = stall_s;
  int failures = 0;
  for (int i = 0; i < count && !dds::shutdown_requested(); ++i) {
    EchoRequest req;
    req.payload().resize(doubles);
    for (unsigned k = 0; k < doubles; ++k) req.payload()[k] = i + 0.5 * k;
    req.work_time_s(work_time_s);
    const auto t0 = std::chrono::steady_clock::now();
    try {
      const EchoReply rep = client.call(req, call);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const bool ok = rep.status().code() == REPLY_OK && rep.payload() == req.payload() &&
                      rep.checksum() == fnv1a(req.payload(), echo::matrices_checksum({}));
      std::printf("reply %d from %s in %.3f ms: %s\n", i, rep.header().sender_instance().c_str(),
                  ms, ok ? "ok" : rep.status().message().c_str());
      failures += ok ? 0 : 1;
    } catch (const dds::ServiceUnavailable& e) {
      std::printf("request %d: %s\n", i, e.what());
      ++failures;
    }
  }
  const auto st = client.stats();
  std::printf("client: %llu sent, %llu resent, %llu accepted, %llu progress, %llu stalls, %llu rejected replies, "
              "%llu ignored impersonations\n",
              static_cast<unsigned long long>(st.sent), static_cast<unsigned long long>(st.resent),
              static_cast<unsigned long long>(st.accepted), static_cast<unsigned long long>(st.progress),
              static_cast<unsigned long long>(st.stalls), static_cast<unsigned long long>(st.rejected_replies),
              static_cast<unsigned long long>(tracker.impersonations()));
  std::fflush(stdout);
  return failures == 0 ? 0 : 1;
}

// A worker that misbehaves on purpose (see the top of this file).
int fault(const dds::ParticipantOptions& popts, const std::string& mode) {
  dds::install_shutdown_handlers();
  dds::Participant participant(popts);
  const auto topics = dds::service_topics("echo");
  dds::Reader<EchoRequestPubSubType> requests(participant, topics.request_topic, dds::profile::kRequestReader);
  dds::Writer<EchoReplyPubSubType> replies(participant, topics.reply_topic, dds::profile::kRequestWriter);
  std::unique_ptr<dds::StatusPublisher> status;
  std::unique_ptr<dds::Writer<ServiceStatusPubSubType>> impostor;
  if (mode == "hang") {
    status = std::make_unique<dds::StatusPublisher>(participant, dds::make_identity("echo", "flexmdo-echo-hang"),
                                                    topics.request_topic);
    status->set_state(SERVICE_IDLE);
    std::cout << "flexmdo-echo fault hang: accepting as " << status->identity().instance_id << std::endl;
  } else {
    impostor = std::make_unique<dds::Writer<ServiceStatusPubSubType>>(participant, dds::kStatusTopic,
                                                                      dds::profile::kStatusWriter);
    // Announce only once matched both ways with a client, so that a test that
    // waits for the announcement knows every request from then on is seen.
    if (!requests.wait_for_matched(1, 30.0) || !replies.wait_for_matched(1, 30.0)) {
      std::cerr << "flexmdo-echo fault forge: no client matched within 30 s" << std::endl;
      return 1;
    }
    std::cout << "flexmdo-echo fault forge: answering every request" << std::endl;
  }
  std::uint64_t answered = 0;
  EchoRequest req;
  eprosima::fastdds::dds::SampleInfo info;
  while (!dds::shutdown_requested()) {
    if (!requests.take(req, info, 0.05) || !info.valid_data) continue;
    const auto& h = req.header();
    const std::string as = status ? status->identity().instance_id : h.target_instance();
    if (status && h.target_instance() != as) continue;
    EchoReply rep;
    rep.header().request_id(h.request_id());
    rep.header().study_id(h.study_id());
    rep.header().sender_service("echo");
    rep.header().sender_implementation("flexmdo-echo");
    rep.header().sender_instance(as);
    rep.header().target_instance(h.sender_instance());
    rep.status().code(REPLY_ACCEPTED);
    try {
      replies.write(rep);
      if (impostor) {
        ServiceStatus fake;
        fake.instance_id(as);
        fake.service_kind("echo");
        fake.implementation("flexmdo-echo");
        fake.state(SERVICE_IDLE);
        fake.lease_s(60);
        fake.request_topic(topics.request_topic);
        impostor->write(fake);
        rep.status().code(REPLY_OK);
        rep.payload(std::vector<double>(h.request_id() % 3 + 1, -1.0));  // wrong on purpose
        replies.write(rep);
      }
    } catch (const dds::DdsError&) {
    }
    ++answered;
  }
  std::cout << "flexmdo-echo fault " << mode << ": answered " << answered << std::endl;
  return 0;
}

int publish_matrices(const dds::ParticipantOptions& popts, unsigned dofs, const std::string& id,
                     double hold_s) {
  dds::install_shutdown_handlers();
  dds::Participant participant(popts);
  dds::Writer<MatrixSnapshotPubSubType> writer(participant, dds::kMatrixSnapshotTopic,
                                               dds::profile::kStateWriter);
  MatrixSnapshot sample;
  sample.snapshot_id(id);
  sample.matrices(echo::make_test_matrices(dofs));
  sample.checksum(echo::matrices_checksum(sample.matrices()));
  writer.write(sample);
  const double bytes = 16.0 * dofs * dofs;
  std::printf("published %s dofs %u bytes %.0f checksum %llu\n", id.c_str(), dofs, bytes,
              static_cast<unsigned long long>(sample.checksum()));
  std::fflush(stdout);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(hold_s);
  while (!dds::shutdown_requested() && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  writer.wait_for_acknowledgments(2.0);
  return 0;
}

int subscribe_matrices(const dds::ParticipantOptions& popts, double timeout_s, int count) {
  dds::install_shutdown_handlers();
  dds::Participant participant(popts);
  dds::Reader<MatrixSnapshotPubSubType> reader(participant, dds::kMatrixSnapshotTopic,
                                               dds::profile::kStateReader);
  const auto t0 = std::chrono::steady_clock::now();
  const auto end = t0 + std::chrono::duration<double>(timeout_s);
  int received = 0;
  int intact = 0;
  while (received < count && !dds::shutdown_requested() && std::chrono::steady_clock::now() < end) {
    auto sample = reader.take_data(0.1);
    if (!sample) continue;
    ++received;
    const auto sum = echo::matrices_checksum(sample->matrices());
    const bool ok = sum == sample->checksum();
    intact += ok ? 1 : 0;
    if (count == 1) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("received %s dofs %u checksum %llu after %.3f s: %s\n",
                  sample->snapshot_id().c_str(), sample->matrices().dof_count(),
                  static_cast<unsigned long long>(sum), s, ok ? "intact" : "CORRUPT");
    }
  }
  if (count > 1) std::printf("received %d samples, %d intact\n", received, intact);
  if (received == 0) {
    std::printf("no matrix snapshot on '%s' within %.1f s\n", dds::kMatrixSnapshotTopic, timeout_s);
    return 2;
  }
  std::fflush(stdout);
  return intact == received ? 0 : 1;
}

int self_test() {
  EchoRequest req;
  req.payload({1.0, 2.0, 3.0});
  req.repeat_count(1);
  req.matrices(echo::make_test_matrices(6));
  EchoReply rep;
  echo::handle(req, rep);
  const bool ok = rep.payload().size() == 6 &&
                  rep.checksum() == fnv1a(req.payload(), echo::matrices_checksum(req.matrices()));
  std::printf("flexmdo-echo self-test (in-process, no DDS): %s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}

}  // namespace flexmdo

int main(int argc, char** argv) {
  namespace dds = flexmdo::dds;
  using flexmdo::serve;
  using flexmdo::ping;
  using flexmdo::publish_matrices;
  using flexmdo::subscribe_matrices;
  using flexmdo::self_test;
  using flexmdo::fault;
  CLI::App app{"flexmdo-echo: diagnostic echo service over DDS"};
  app.require_subcommand(1);
  dds::ParticipantOptions popts;
  dds::add_participant_options(app, popts);

  auto* serve_cmd = app.add_subcommand("serve", "answer echo requests until SIGINT/SIGTERM");
  std::string implementation = "flexmdo-echo";
  double lease_s = 2.0;
  serve_cmd->add_option("--implementation", implementation, "implementation name to announce");
  serve_cmd->add_option("--lease-s", lease_s, "status lease [s]")->check(CLI::Range(0.2, 60.0));
  dds::ServerOptions sopts;
  dds::add_server_options(*serve_cmd, sopts);
  dds::add_concurrency_option(*serve_cmd, sopts, ": one request at a time");

  auto* ping_cmd = app.add_subcommand("ping", "send echo requests to a running echo service");
  int count = 3;
  unsigned doubles = 128;
  double timeout_s = 10.0;
  ping_cmd->add_option("--count", count, "requests to send")->check(CLI::Range(1, 1000000));
  ping_cmd->add_option("--payload-doubles", doubles, "payload size in doubles");
  ping_cmd->add_option("--timeout-s", timeout_s, "per-request timeout [s]")->check(CLI::PositiveNumber);
  double work_time_s = 0.0, stall_s = 10.0;
  ping_cmd->add_option("--work-time-s", work_time_s, "simulated work of each request on the server [s]")
      ->check(CLI::Range(0.0, 3600.0));
  ping_cmd->add_option("--stall-s", stall_s, "a worker silent this long after accepting is stalled [s]")
      ->check(CLI::Range(0.05, 3600.0));

  auto* pub_cmd = app.add_subcommand("publish-matrices", "publish a matrix snapshot and hold it");
  unsigned dofs = 724;
  std::string id = "snapshot";
  double hold_s = 30.0;
  pub_cmd->add_option("--dofs", dofs, "matrix size (724: two 4 MiB matrices, about 8 MB)")
      ->check(CLI::Range(1u, 5000u));
  pub_cmd->add_option("--id", id, "snapshot id");
  pub_cmd->add_option("--hold-s", hold_s, "how long to keep publishing [s]");

  auto* sub_cmd = app.add_subcommand("subscribe-matrices", "receive a matrix snapshot, check it");
  sub_cmd->add_option("--timeout-s", timeout_s, "how long to wait [s]");
  int sub_count = 1;
  sub_cmd->add_option("--count", sub_count, "samples to receive before exiting")
      ->check(CLI::Range(1, 1000000));

  auto* self_cmd = app.add_subcommand("self-test", "run the handler in-process (no DDS)");

  auto* fault_cmd = app.add_subcommand("fault", "a misbehaving echo worker, for tests (hang or forge)");
  std::string fault_mode;
  fault_cmd->add_option("mode", fault_mode, "hang: accept and never answer; forge: answer in another's name")
      ->required()
      ->check(CLI::IsMember({"hang", "forge"}));

  CLI11_PARSE(app, argc, argv);
  try {
    if (*serve_cmd) return serve(popts, implementation, lease_s, sopts);
    if (*ping_cmd) return ping(popts, count, doubles, timeout_s, work_time_s, stall_s);
    if (*fault_cmd) return fault(popts, fault_mode);
    if (*pub_cmd) return publish_matrices(popts, dofs, id, hold_s);
    if (*sub_cmd) return subscribe_matrices(popts, timeout_s, sub_count);
    if (*self_cmd) return self_test();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flexmdo-echo: %s\n", e.what());
    return 1;
  }
  return 0;
}
