// Multi-process DDS tests: real flexmdo-echo processes over the loopback
// profile (SHM + UDP on 127.0.0.1). Each ctest entry runs one test on its own
// DDS domain (FLEXMDO_DOMAIN_ID), so they can run in parallel.
#include "echo_node.hpp"
#include "process.hpp"

#include "flexmdo/dds/request_reply.hpp"
#include "flexmdo/dds/topics.hpp"
#include "flexmdo/util/checksum.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <memory>
#include <set>
#include <regex>
#include <thread>

namespace flexmdo {
namespace {

using testing::bin;
using testing::ChildProcess;
using EchoClient = dds::RequestClient<EchoRequestPubSubType, EchoReplyPubSubType>;

std::string instance_of(const ChildProcess& p) {
  std::smatch m;
  const std::string out = p.output();
  if (std::regex_search(out, m, std::regex("serving as (\\S+)"))) return m[1];
  return {};
}

std::uint64_t served_of(const ChildProcess& p) {
  std::smatch m;
  const std::string out = p.output();
  if (std::regex_search(out, m, std::regex("served (\\d+)"))) return std::stoull(m[1]);
  return 0;
}

double elapsed_s(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Client {
  dds::Participant participant;
  dds::StatusTracker tracker{participant};
  EchoClient echo{participant, dds::service_topics("echo"),
                  dds::make_identity("test-client", "dds_integration_test"), tracker};
};

// Two echo workers and a client that has seen both.
struct TwoWorkers {
  ChildProcess a{{bin("flexmdo-echo"), "serve"}};
  ChildProcess b{{bin("flexmdo-echo"), "serve"}};
  Client client;
  bool ready() {
    return a.wait_for_output("serving as", 10) && b.wait_for_output("serving as", 10) &&
           client.tracker.wait_for("echo", 2, 10.0);
  }
};

TEST(RequestReply, TwoProcessesExchangeRequestAndReply) {
  ChildProcess server({bin("flexmdo-echo"), "serve"});
  ASSERT_TRUE(server.wait_for_output("serving as", 10)) << server.output();
  Client client;
  EchoRequest req;
  req.payload({1.5, -2.25, 1e300});
  req.repeat_count(2);
  req.header().study_id("study-1");
  req.header().outer_iteration(3);
  const EchoReply rep = client.echo.call(req);
  EXPECT_EQ(rep.status().code(), REPLY_OK) << rep.status().message();
  ASSERT_EQ(rep.payload().size(), 9u);
  EXPECT_EQ(rep.payload()[8], 1e300);
  EXPECT_EQ(rep.checksum(), fnv1a(req.payload(), echo::matrices_checksum({})));
  EXPECT_EQ(rep.header().sender_instance(), instance_of(server));
  EXPECT_EQ(rep.header().sender_service(), "echo");
  EXPECT_EQ(rep.header().study_id(), "study-1");
  EXPECT_EQ(rep.header().outer_iteration(), 3);
  EXPECT_NE(rep.header().request_id(), 0u);
  EXPECT_EQ(server.stop(), 0) << server.output();
  EXPECT_EQ(served_of(server), 1u) << server.output();
}

// A caller of several call_async (the section sizer's panel batches) waits
// for whichever call ends first without polling its futures.
TEST(RequestReply, WaitSettledWakesWhenAnyCallEndsAndNotBefore) {
  TwoWorkers w;
  ASSERT_TRUE(w.ready()) << w.a.output() << w.b.output();
  Client& client = w.client;
  EchoRequest slow, fast;
  slow.payload({1.0});
  slow.work_time_s(1.5);
  fast.payload({2.0});
  fast.work_time_s(0.3);
  const std::uint64_t seen = client.echo.settled();
  const auto t0 = std::chrono::steady_clock::now();
  auto f_slow = client.echo.call_async(slow);
  auto f_fast = client.echo.call_async(fast);
  client.echo.wait_settled(seen, 10.0);
  const double woke_s = elapsed_s(t0);
  EXPECT_EQ(client.echo.settled(), seen + 1);
  EXPECT_GE(woke_s, 0.3);
  EXPECT_LT(woke_s, 1.4) << "woke for the slow call, not the first to end";
  ASSERT_EQ(f_fast.wait_for(std::chrono::seconds(0)), std::future_status::ready);
  EXPECT_NE(f_slow.wait_for(std::chrono::seconds(0)), std::future_status::ready);
  EXPECT_EQ(f_fast.get().payload(), fast.payload());
  // Nothing else ends: the wait times out with the count unchanged.
  const auto t1 = std::chrono::steady_clock::now();
  client.echo.wait_settled(seen + 1, 0.2);
  EXPECT_GE(elapsed_s(t1), 0.19);
  EXPECT_EQ(client.echo.settled(), seen + 1);
  EXPECT_EQ(f_slow.get().payload(), slow.payload());
  EXPECT_EQ(client.echo.settled(), seen + 2);
}

// A request answered within the worker's accept_delay_s (50 ms) gets no
// REPLY_ACCEPTED, its final reply being the acceptance; one still running
// then is accepted, and keeps its worker; with --accept-delay-s 0 every
// request is accepted at once.
struct Accepted {
  std::uint64_t fast = 0;  ///< acceptances for 20 requests of no work
  std::uint64_t slow = 0;  ///< for one of 0.3 s of work
  std::uint64_t resent = 0;
};
Accepted acceptances_with(const std::vector<std::string>& serve_args) {
  std::vector<std::string> command{bin("flexmdo-echo"), "serve"};
  command.insert(command.end(), serve_args.begin(), serve_args.end());
  ChildProcess server(command);
  EXPECT_TRUE(server.wait_for_output("serving as", 10)) << server.output();
  Client client;
  EXPECT_TRUE(client.tracker.wait_for("echo", 1, 10.0));
  EchoRequest fast;
  fast.payload({1.0});
  client.echo.call(fast);  // a first call: matching settled
  Accepted a;
  const std::uint64_t before = client.echo.stats().accepted;
  for (int i = 0; i < 20; ++i) {
    const EchoReply rep = client.echo.call(fast);
    EXPECT_EQ(rep.status().code(), REPLY_OK) << rep.status().message();
  }
  a.fast = client.echo.stats().accepted - before;
  EchoRequest slow;
  slow.payload({2.0});
  slow.work_time_s(0.3);
  const EchoReply rep = client.echo.call(slow);
  EXPECT_EQ(rep.status().code(), REPLY_OK) << rep.status().message();
  EXPECT_EQ(rep.payload(), slow.payload());
  a.slow = client.echo.stats().accepted - before - a.fast;
  a.resent = client.echo.stats().resent;
  EXPECT_EQ(server.stop(), 0) << server.output();
  return a;
}

TEST(RequestReply, AShortRequestsReplyIsItsAcceptanceAndALongOneIsAccepted) {
  const Accepted deferred = acceptances_with({});
  EXPECT_LE(deferred.fast, 2u) << "requests of no work were accepted before their reply";
  EXPECT_EQ(deferred.slow, 1u) << "a request of 0.3 s was not accepted while it ran";
  EXPECT_EQ(deferred.resent, 0u);
  const Accepted at_once = acceptances_with({"--accept-delay-s", "0"});
  EXPECT_EQ(at_once.fast, 20u);
  EXPECT_EQ(at_once.slow, 1u);
  EXPECT_EQ(at_once.resent, 0u);
}

// One worker of concurrent_requests N computes up to N requests at once,
// each answered when its own work ends; with 1 they run in turn. Three
// requests of 1 s of (sleeping) work each, sent at once.
std::vector<double> three_at_once_on(const std::string& concurrency, std::uint64_t* served) {
  ChildProcess worker({bin("flexmdo-echo"), "serve", "--concurrent-requests", concurrency});
  EXPECT_TRUE(worker.wait_for_output("serving as", 10)) << worker.output();
  Client client;
  EXPECT_TRUE(client.tracker.wait_for("echo", 1, 10.0));
  std::vector<std::future<EchoReply>> calls;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 3; ++i) {
    EchoRequest req;
    req.payload({static_cast<double>(i)});
    req.work_time_s(1.0);
    calls.push_back(client.echo.call_async(req));
  }
  std::vector<double> done_s;
  for (int i = 0; i < 3; ++i) {
    const EchoReply rep = calls[static_cast<std::size_t>(i)].get();
    EXPECT_EQ(rep.status().code(), REPLY_OK) << rep.status().message();
    EXPECT_EQ(rep.payload(), std::vector<double>{static_cast<double>(i)});
    done_s.push_back(elapsed_s(t0));
  }
  EXPECT_EQ(worker.stop(), 0) << worker.output();
  *served = served_of(worker);
  std::sort(done_s.begin(), done_s.end());
  return done_s;
}

TEST(Workers, AWorkerOfConcurrentRequestsComputesThemAtOnce) {
  std::uint64_t served = 0;
  // Two at once: the first two end together after about 1 s, the third 1 s later.
  const auto two = three_at_once_on("2", &served);
  EXPECT_EQ(served, 3u);
  EXPECT_GE(two[1], 0.95);
  EXPECT_LT(two[1], 1.8) << "the second request waited for the first";
  EXPECT_GE(two[2], 1.95) << "a third request ran beside two";
  // One at a time: 1, 2 and 3 s.
  const auto one = three_at_once_on("1", &served);
  EXPECT_EQ(served, 3u);
  EXPECT_GE(one[1], 1.95);
  EXPECT_GE(one[2], 2.95);
}

TEST(StateTopic, LateJoinerReceivesTransientLocalSample) {
  ChildProcess publisher({bin("flexmdo-echo"), "publish-matrices", "--dofs", "40", "--id",
                          "late-joiner", "--hold-s", "30"});
  ASSERT_TRUE(publisher.wait_for_output("published", 10)) << publisher.output();
  std::smatch m;
  const std::string out = publisher.output();
  ASSERT_TRUE(std::regex_search(out, m, std::regex("checksum (\\d+)")));
  const std::uint64_t published = std::stoull(m[1]);
  // Join well after the sample was written.
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  dds::Participant participant;
  dds::Reader<MatrixSnapshotPubSubType> reader(participant, dds::kMatrixSnapshotTopic,
                                               dds::profile::kStateReader);
  auto sample = reader.take_data(10.0);
  ASSERT_TRUE(sample.has_value()) << "the late joiner received nothing in 10 s";
  EXPECT_EQ(sample->snapshot_id(), "late-joiner");
  EXPECT_EQ(echo::matrices_checksum(sample->matrices()), published);
}

// 724 x 724 stiffness + mass = 8.39 MB of doubles.
void expect_large_sample_intact(const std::string& participant_profile) {
  const std::vector<std::string> env = {"FLEXMDO_DDS_PROFILE=" + participant_profile};
  dds::ParticipantOptions options;
  options.participant_profile = participant_profile;
  dds::Participant participant(options);
  dds::Reader<MatrixSnapshotPubSubType> reader(participant, dds::kMatrixSnapshotTopic,
                                               dds::profile::kStateReader);
  ChildProcess publisher({bin("flexmdo-echo"), "publish-matrices", "--dofs", "724", "--id",
                          "big", "--hold-s", "60"},
                         env);
  auto sample = reader.take_data(30.0);
  ASSERT_TRUE(sample.has_value()) << "no 8 MB sample in 30 s over " << participant_profile
                                  << "\n" << publisher.output();
  ASSERT_TRUE(publisher.wait_for_output("checksum", 5));
  std::smatch m;
  const std::string out = publisher.output();
  ASSERT_TRUE(std::regex_search(out, m, std::regex("checksum (\\d+)")));
  EXPECT_EQ(sample->matrices().dof_count(), 724u);
  EXPECT_EQ(sample->matrices().stiffness_si().size(), 724u * 724u);
  EXPECT_EQ(echo::matrices_checksum(sample->matrices()), std::stoull(m[1]));
  // And the data is what the publisher built, entry by entry.
  EXPECT_EQ(sample->matrices().stiffness_si(), echo::make_test_matrices(724).stiffness_si());
}

TEST(LargeSample, EightMegabytesArriveIntactOverShm) { expect_large_sample_intact("flexmdo_loopback_shm"); }

TEST(LargeSample, EightMegabytesArriveIntactOverUdp) {
  expect_large_sample_intact("flexmdo_loopback");  // the default: UDP on 127.0.0.1
}

TEST(LargeSample, EightMegabyteRequestAndReplyRoundTrip) {
  ChildProcess server({bin("flexmdo-echo"), "serve"});
  ASSERT_TRUE(server.wait_for_output("serving as", 10));
  Client client;
  EchoRequest req;
  req.payload().resize(1u << 20);  // 8 MiB of doubles each way
  for (std::size_t i = 0; i < req.payload().size(); ++i) req.payload()[i] = std::sqrt(double(i));
  const EchoReply rep = client.echo.call(req);
  ASSERT_EQ(rep.status().code(), REPLY_OK) << rep.status().message();
  EXPECT_EQ(rep.checksum(), fnv1a(req.payload(), echo::matrices_checksum({})));
  EXPECT_EQ(rep.payload(), req.payload());
}

TEST(Workers, FiveHundredRequestsOverTwoWorkersAreEachAnsweredOnce) {
  TwoWorkers w;
  ASSERT_TRUE(w.ready()) << w.a.output() << w.b.output();
  ChildProcess& a = w.a;
  ChildProcess& b = w.b;
  Client& client = w.client;
  std::vector<std::future<EchoReply>> futures;
  for (int i = 0; i < 500; ++i) {
    EchoRequest req;
    req.payload({static_cast<double>(i)});
    futures.push_back(client.echo.call_async(req));
  }
  std::map<std::string, int> per_worker;
  for (int i = 0; i < 500; ++i) {
    const EchoReply rep = futures[i].get();
    ASSERT_EQ(rep.status().code(), REPLY_OK);
    ASSERT_EQ(rep.payload().size(), 1u);
    EXPECT_EQ(rep.payload()[0], i) << "reply " << i << " belongs to another request";
    per_worker[rep.header().sender_instance()]++;
  }
  EXPECT_EQ(per_worker.size(), 2u);
  for (const auto& [worker, n] : per_worker) EXPECT_GE(n, 100) << worker << " took only " << n;
  EXPECT_EQ(a.stop(), 0);
  EXPECT_EQ(b.stop(), 0);
  // No request computed twice, none lost: the workers' own counts add up.
  EXPECT_EQ(served_of(a) + served_of(b), 500u) << a.output() << b.output();
  EXPECT_EQ(per_worker[instance_of(a)], static_cast<int>(served_of(a)));
  const auto stats = client.echo.stats();
  EXPECT_EQ(stats.replies, 500u);
  EXPECT_EQ(stats.failed_calls, 0u);
}

TEST(Workers, APreferredWorkerIsAskedWhileItIsLiveAndAnotherWhenItIsGone) {
  TwoWorkers w;
  ASSERT_TRUE(w.ready()) << w.a.output() << w.b.output();
  const std::string a = instance_of(w.a), b = instance_of(w.b);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  auto call = [&](const std::string& preferred) {
    dds::CallOptions o;
    o.timeout_s = 20;
    o.preferred_instance = preferred;
    EchoRequest req;
    req.payload({1.0});
    const EchoReply rep = w.client.echo.call(req, o);
    EXPECT_EQ(rep.status().code(), REPLY_OK);
    return rep.header().sender_instance();
  };
  // Each preferred worker answers every one of its calls, even with the
  // other one idle (without a preference they take turns).
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(call(i % 3 == 0 ? a : b), i % 3 == 0 ? a : b) << "call " << i;
  }
  // A worker nobody has heard of: the live ones as usual.
  const std::string other = call("no-such-worker");
  EXPECT_TRUE(other == a || other == b) << other;
  // The preferred one gone: the other answers.
  EXPECT_EQ(w.b.stop(), 0);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(call(b), a) << "call " << i << " after " << b << " stopped";
  EXPECT_EQ(w.a.stop(), 0);
  EXPECT_EQ(served_of(w.a), 20u / 3 + 1 + 5 + (other == a ? 1u : 0u)) << w.a.output();
}

TEST(Workers, WorkerKilledMidRequestIsReplacedByAnother) {
  ChildProcess a({bin("flexmdo-echo"), "serve", "--lease-s", "1"});
  ChildProcess b({bin("flexmdo-echo"), "serve", "--lease-s", "1"});
  ASSERT_TRUE(a.wait_for_output("serving as", 10) && b.wait_for_output("serving as", 10));
  Client client;
  ASSERT_TRUE(client.tracker.wait_for("echo", 2, 10.0));
  EchoRequest req;
  req.payload({42.0});
  req.work_time_s(2.0);
  dds::CallOptions call;
  call.timeout_s = 20;
  const auto t0 = std::chrono::steady_clock::now();
  auto future = client.echo.call_async(req, call);
  // Find the busy worker and kill it.
  std::string busy;
  while (busy.empty() && elapsed_s(t0) < 5) {
    for (const auto& s : client.tracker.live("echo")) {
      if (s.state() == SERVICE_BUSY) busy = s.instance_id();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(busy.empty()) << "no worker reported itself busy";
  ChildProcess& victim = busy == instance_of(a) ? a : b;
  ChildProcess& survivor = busy == instance_of(a) ? b : a;
  victim.signal(SIGKILL);
  const EchoReply rep = future.get();
  EXPECT_EQ(rep.status().code(), REPLY_OK);
  EXPECT_EQ(rep.header().sender_instance(), instance_of(survivor));
  EXPECT_EQ(rep.payload(), req.payload());
  EXPECT_GE(client.echo.stats().resent, 1u);  // recovered by the protocol (no wall-time bound: ctest's timeout)
}

// The SHM port segments in /dev/shm of this test's domain (a killed
// process leaves its own behind).
std::set<std::string> shm_ports_of_domain() {
  const auto domain = static_cast<std::uint32_t>(dds::resolve({}).domain_id);
  std::set<std::string> ports;
  for (std::uint32_t port = 7400 + 250 * domain; port < 7400 + 250 * (domain + 1); ++port) {
    const std::string file = dds::shm_port_file("/dev/shm", port);
    if (std::filesystem::exists(file)) ports.insert(file);
  }
  return ports;
}

// Workers killed in turn under one client, each replaced: every replacement
// must be heard and answer. Over Fast DDS 2.9's SHM transport this failed in
// 5 of 9 runs under the load of two other test loops (a replacement matched
// but never heard, for 15 s and more), and a SIGKILL on one domain deafened
// participants of other domains too (3 of 8 runs of the fault tests beside
// this one): hence UDP on 127.0.0.1 by default (docs/dds-layer.md). The
// default profile makes no SHM segment at all, which is checked too.
TEST(Restart, EveryReplacementOfAKilledWorkerIsHeardAndAnswers) {
  Client client;
  for (int round = 0; round < 8; ++round) {
    const auto before = shm_ports_of_domain();
    ChildProcess worker({bin("flexmdo-echo"), "serve", "--lease-s", "1"});
    ASSERT_TRUE(worker.wait_for_output("serving as", 10)) << worker.output();
    ASSERT_TRUE(client.tracker.wait_for("echo", 1, 10.0))
        << "round " << round << ": the replacement was not heard within 10 s (" << client.tracker.matched_status_writers()
        << " status writer(s) matched)";
    EXPECT_EQ(shm_ports_of_domain(), before) << "round " << round << ": the default profile made an SHM port segment";
    EchoRequest req;
    req.payload({static_cast<double>(round)});
    dds::CallOptions call;
    call.timeout_s = 15;
    const EchoReply rep = client.echo.call(req, call);
    EXPECT_EQ(rep.status().code(), REPLY_OK) << "round " << round << ": " << rep.status().message();
    EXPECT_EQ(rep.header().sender_instance(), instance_of(worker)) << "round " << round;
    EXPECT_EQ(rep.payload(), req.payload()) << "round " << round;
    worker.signal(SIGKILL);
    worker.wait(10);
    // Let the client's tracker forget it (lease 1 s), so the next call waits
    // for the replacement instead of going to the dead one.
    const auto killed_at = std::chrono::steady_clock::now();
    while (!client.tracker.live("echo").empty() && elapsed_s(killed_at) < 10) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ASSERT_TRUE(client.tracker.live("echo").empty()) << "round " << round << ": the killed worker is still live after 10 s";
  }
}

// Whether process `pid` has ended (gone, or a zombie nobody reaped yet).
bool ended(long pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;
  const auto close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z';
}

// A service started as ChildProcess starts it stops when its parent dies
// without a word (SIGKILL: no destructor runs): here the parent is a shell
// that starts an echo worker the same way (FLEXMDO_STOP_WITH_PARENT naming
// itself), prints its pid and kills itself. The worker is gone within
// seconds; one whose variable names another process (a grandchild of the
// test) keeps serving.
TEST(Lifetime, AServiceStopsWhenTheProcessThatStartedItDies) {
  const std::string echo = bin("flexmdo-echo");
  ChildProcess shell({"/bin/sh", "-c",
                      "FLEXMDO_STOP_WITH_PARENT=$$ " + echo + " serve > /dev/null 2>&1 & echo \"child $!\"; "
                      "FLEXMDO_STOP_WITH_PARENT=1 " + echo + " serve > /dev/null 2>&1 & echo \"other $!\"; "
                      "sleep 2; kill -KILL $$"});
  ASSERT_TRUE(shell.wait_for_output("other ", 10)) << shell.output();
  const std::string out = shell.output();
  const long child = std::stol(out.substr(out.find("child ") + 6));
  const long other = std::stol(out.substr(out.find("other ") + 6));
  EXPECT_EQ(shell.wait(10), 128 + SIGKILL);
  const auto t0 = std::chrono::steady_clock::now();
  while (!ended(child) && elapsed_s(t0) < 10) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_TRUE(ended(child)) << "the worker whose parent died still runs after " << elapsed_s(t0) << " s";
  EXPECT_FALSE(ended(other)) << "a worker whose variable names another process stopped too";
  for (long pid : {child, other}) {
    if (!ended(pid)) kill(static_cast<pid_t>(pid), SIGKILL);
  }
}

// The request, reply and status readers are listened to: Fast DDS calls
// their callbacks on its receive threads (docs/dds-layer.md, "Listeners").
// Clients and servers destroyed while samples still arrive for them must
// neither crash nor hang, every call of a closed client must end, and the
// worker must go on serving. Here, 12 times: a client fires 40 calls at an
// echo process and is destroyed at once; a server in this process is
// stopped and destroyed while another client's calls still come in.
TEST(Lifetime, ClientsAndServersDestroyedWhileSamplesArriveEndCleanly) {
  ChildProcess worker({bin("flexmdo-echo"), "serve"});
  ASSERT_TRUE(worker.wait_for_output("serving as", 10)) << worker.output();
  const std::string own_kind = "echo-in-test";
  for (int round = 0; round < 12; ++round) {
    std::vector<std::future<EchoReply>> calls;
    {
      Client client;
      ASSERT_TRUE(client.tracker.wait_for("echo", 1, 10.0));
      for (int i = 0; i < 40; ++i) {
        EchoRequest req;
        req.payload({static_cast<double>(i)});
        calls.push_back(client.echo.call_async(req));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(round % 4));
    }  // destroyed with replies on their way
    int answered = 0, abandoned = 0;
    for (auto& c : calls) {
      ASSERT_EQ(c.wait_for(std::chrono::seconds(5)), std::future_status::ready) << "a call of a closed client never ended";
      try {
        const EchoReply rep = c.get();
        EXPECT_EQ(rep.status().code(), REPLY_OK);
        ++answered;
      } catch (const dds::ServiceUnavailable&) {
        ++abandoned;
      }
    }
    EXPECT_EQ(answered + abandoned, 40);

    // A server in this process, stopped and destroyed while requests come.
    dds::Participant server_participant;
    auto status = std::make_unique<dds::StatusPublisher>(server_participant, dds::make_identity(own_kind, "dds_integration_test"),
                                                         dds::service_topics(own_kind).request_topic);
    auto server = std::make_unique<dds::ServiceServer<EchoRequestPubSubType, EchoReplyPubSubType>>(
        server_participant, dds::service_topics(own_kind), *status);
    std::atomic<bool> stop{false};
    std::thread serving([&] { server->serve(echo::handle, [&] { return stop.load(); }); });
    {
      Client client;
      EchoClient own(client.participant, dds::service_topics(own_kind), dds::make_identity("test-client", "dds_integration_test"),
                     client.tracker);
      const bool heard = client.tracker.wait_for(own_kind, 1, 10.0);
      EXPECT_TRUE(heard) << "round " << round << ": the server in this process was not heard";
      std::vector<std::future<EchoReply>> more;
      dds::CallOptions quick;
      quick.timeout_s = 2;
      quick.accept_timeout_s = 0.3;
      quick.discovery_timeout_s = 0.3;  // once the server has gone, its calls fail soon
      for (int i = 0; i < 40 && heard; ++i) {
        EchoRequest req;
        req.payload({static_cast<double>(i)});
        more.push_back(own.call_async(req, quick));
        if (i == 20) stop = true;  // the server stops with requests still coming
      }
      stop = true;
      serving.join();
      server.reset();
      status.reset();
      for (auto& c : more) {
        ASSERT_EQ(c.wait_for(std::chrono::seconds(10)), std::future_status::ready) << "a call to a stopped server never ended";
        try {
          c.get();
        } catch (const dds::ServiceUnavailable&) {
        }
      }
      if (!heard) return;
    }
  }
  Client client;
  ASSERT_TRUE(client.tracker.wait_for("echo", 1, 10.0));
  EchoRequest req;
  req.payload({4.5});
  const EchoReply rep = client.echo.call(req);
  EXPECT_EQ(rep.status().code(), REPLY_OK) << rep.status().message();
  EXPECT_EQ(rep.payload(), std::vector<double>{4.5});
  EXPECT_EQ(worker.stop(), 0) << worker.output();
}

TEST(Absent, RequestToServiceNotRunningFailsWithinTimeoutNamingIt) {
  dds::Participant participant;
  dds::StatusTracker tracker(participant);
  EchoClient client(participant, dds::service_topics("panel-sizer"),
                    dds::make_identity("test-client", "dds_integration_test"), tracker);
  dds::CallOptions call;
  call.discovery_timeout_s = 1.5;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    client.call(EchoRequest{}, call);
    FAIL() << "a call with nobody serving returned";
  } catch (const dds::ServiceUnavailable& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("service 'panel-sizer'"), std::string::npos) << what;
    EXPECT_NE(what.find("flexmdo/panel-sizer/request"), std::string::npos) << what;
    EXPECT_NE(what.find("flexmdo-panel-sizer serve"), std::string::npos) << what;
  }
  const double t = elapsed_s(t0);
  EXPECT_GE(t, 1.5);
  EXPECT_LT(t, 3.0);
}

TEST(Malformed, BadRequestsAreAnsweredWithErrorsAndServingGoesOn) {
  ChildProcess server({bin("flexmdo-echo"), "serve"});
  ASSERT_TRUE(server.wait_for_output("serving as", 10));
  Client client;
  auto expect_invalid = [&](const EchoRequest& req, const std::string& needle) {
    const EchoReply rep = client.echo.call(req);
    EXPECT_EQ(rep.status().code(), REPLY_INVALID_REQUEST);
    EXPECT_NE(rep.status().message().find(needle), std::string::npos)
        << "message: " << rep.status().message() << "\nexpected to contain: " << needle;
  };
  EchoRequest wrong_size;
  wrong_size.matrices(echo::make_test_matrices(3));
  wrong_size.matrices().stiffness_si().resize(5);
  expect_invalid(wrong_size, "EchoRequest.matrices.stiffness_si has 5 entries; dof_count = 3 needs 9");

  EchoRequest nan_matrix;
  nan_matrix.matrices(echo::make_test_matrices(4));
  nan_matrix.matrices().mass_si()[6] = std::nan("");
  expect_invalid(nan_matrix, "EchoRequest.matrices.mass_si[6] (row 2, column 1) = NaN is not finite");

  EchoRequest nan_payload;
  nan_payload.payload({1.0, std::nan("")});
  expect_invalid(nan_payload, "EchoRequest: payload[1] = NaN is not a finite number");

  EchoRequest negative;
  negative.repeat_count(-2);
  expect_invalid(negative, "repeat_count = -2 is outside the allowed range [0, 1000]");

  EchoRequest labels;
  labels.matrices(echo::make_test_matrices(3));
  labels.matrices().dof_labels().pop_back();
  expect_invalid(labels, "dof_labels has 2 labels; dof_count = 3 needs one per DOF");

  EchoRequest good;
  good.payload({7.0});
  const EchoReply rep = client.echo.call(good);
  EXPECT_EQ(rep.status().code(), REPLY_OK) << rep.status().message();
  EXPECT_EQ(rep.payload(), good.payload());
  EXPECT_TRUE(server.running());
  EXPECT_EQ(server.stop(), 0);
  EXPECT_EQ(served_of(server), 6u);
}


// A worker that accepts and never answers (flexmdo-echo fault hang) holds a
// request for stall_s at most: it goes to the healthy worker, and later
// calls avoid the stalled one.
TEST(Faults, WorkerThatAcceptsAndNeverAnswersIsLeftForAHealthyOne) {
  ChildProcess hang({bin("flexmdo-echo"), "fault", "hang"});
  ASSERT_TRUE(hang.wait_for_output("accepting as", 10)) << hang.output();
  Client client;
  ASSERT_TRUE(client.tracker.wait_for("echo", 1, 10.0));
  EchoRequest req;
  req.payload({7.0, 8.0});
  dds::CallOptions call;
  call.timeout_s = 40;
  call.stall_s = 2.0;
  const auto t0 = std::chrono::steady_clock::now();
  auto future = client.echo.call_async(req, call);
  while (client.echo.stats().accepted == 0 && elapsed_s(t0) < 10) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(client.echo.stats().accepted, 1u) << "the hanging worker did not accept";
  ChildProcess healthy({bin("flexmdo-echo"), "serve"});
  ASSERT_TRUE(healthy.wait_for_output("serving as", 10));
  const EchoReply rep = future.get();
  EXPECT_EQ(rep.status().code(), REPLY_OK);
  EXPECT_EQ(rep.header().sender_instance(), instance_of(healthy));
  EXPECT_EQ(rep.payload(), req.payload());
  EXPECT_EQ(client.echo.stats().stalls, 1u);  // left after stall_s, once (no wall-time bound: ctest's timeout)
  for (int i = 0; i < 5; ++i) {
    const EchoReply again = client.echo.call(req, call);
    EXPECT_EQ(again.header().sender_instance(), instance_of(healthy)) << "call " << i << " went to the stalled worker";
  }
  EXPECT_EQ(client.echo.stats().stalls, 1u);
}

// A process that answers every request first, in the name of the worker the
// request went to and with that worker's instance id on the status topic,
// is never believed: every reply comes from the real worker.
TEST(Faults, ForgedRepliesInAnotherWorkersNameAreNotBelieved) {
  ChildProcess healthy({bin("flexmdo-echo"), "serve"});
  ASSERT_TRUE(healthy.wait_for_output("serving as", 10));
  Client client;
  ASSERT_TRUE(client.tracker.wait_for("echo", 1, 10.0));
  ChildProcess forger({bin("flexmdo-echo"), "fault", "forge"});
  ASSERT_TRUE(forger.wait_for_output("answering every request", 10)) << forger.output();
  // Matched on our side too (the forger's own match is one direction only):
  // every request from here on reaches both, and the forger's replies reach us.
  ASSERT_TRUE(dds::wait_until([&] { return client.echo.matched_request_readers() >= 2 &&
                                      client.echo.matched_reply_writers() >= 2; }, 10.0))
      << client.echo.matched_request_readers() << " request reader(s), " << client.echo.matched_reply_writers()
      << " reply writer(s) matched";
  dds::CallOptions call;
  call.timeout_s = 20;
  for (int i = 0; i < 20; ++i) {
    EchoRequest req;
    req.payload({1.0 * i, 2.0, 3.0});
    req.work_time_s(0.05);  // the real worker answers after the forger: the forged reply comes first
    const EchoReply rep = client.echo.call(req, call);
    EXPECT_EQ(rep.status().code(), REPLY_OK);
    EXPECT_EQ(rep.payload(), req.payload()) << "reply " << i << " is the forger's";
    EXPECT_EQ(rep.header().sender_instance(), instance_of(healthy));
  }
  // The forger saw and answered every request (a forged reply that arrives
  // after the real one is counted as a duplicate, not as rejected).
  EXPECT_GE(client.echo.stats().rejected_replies, 1u);
  EXPECT_GE(client.tracker.impersonations(), 1u);
  EXPECT_TRUE(client.tracker.is_live(instance_of(healthy)));
  forger.stop();
  std::smatch m;
  const std::string out = forger.output();
  ASSERT_TRUE(std::regex_search(out, m, std::regex("answered (\\d+)"))) << out;
  EXPECT_GE(std::stoi(m[1]), 20) << out;
}

// A handler running past its deadline makes the worker announce
// SERVICE_STALLED (not live, no progress) until it ends; then it serves again.
TEST(Faults, HandlerPastItsDeadlineStopsAdvertisingUntilItEnds) {
  ChildProcess worker({bin("flexmdo-echo"), "serve", "--handler-deadline-s", "1", "--progress-period-s", "0.2"});
  ASSERT_TRUE(worker.wait_for_output("serving as", 10));
  Client client;
  ASSERT_TRUE(client.tracker.wait_for("echo", 1, 10.0));
  EchoRequest req;
  req.payload({5.0});
  req.work_time_s(4.0);
  dds::CallOptions call;
  call.timeout_s = 30;
  call.stall_s = 20;  // longer than the work: the reply is still taken from this worker
  const auto t0 = std::chrono::steady_clock::now();
  auto future = client.echo.call_async(req, call);
  bool seen_stalled = false;
  while (!seen_stalled && elapsed_s(t0) < 3.8) {
    for (const auto& [s, live] : client.tracker.all()) {
      if (s.instance_id() == instance_of(worker) && s.state() == SERVICE_STALLED && !live) seen_stalled = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(seen_stalled) << "the worker never announced SERVICE_STALLED";
  const double progress_before_deadline = static_cast<double>(client.echo.stats().progress);
  const EchoReply rep = future.get();
  EXPECT_EQ(rep.status().code(), REPLY_OK);
  EXPECT_GE(progress_before_deadline, 2.0);  // 0.2 s period within the 1 s deadline
  EXPECT_LE(client.echo.stats().progress, 7u);  // and none after it
  EXPECT_TRUE(client.tracker.wait_for("echo", 1, 5.0)) << "the worker did not come back after its handler ended";
  EXPECT_NE(worker.output().find("handler deadline"), std::string::npos) << worker.output();
}

// With several requests at once, one handler past its deadline keeps the
// worker SERVICE_STALLED (not live) even when another of its requests ends,
// until the overdue one ends too.
TEST(Faults, AHandlerPastItsDeadlineStallsAWorkerOfConcurrentRequests) {
  ChildProcess worker({bin("flexmdo-echo"), "serve", "--concurrent-requests", "2", "--handler-deadline-s", "1",
                       "--progress-period-s", "0.2"});
  ASSERT_TRUE(worker.wait_for_output("serving as", 10));
  Client client;
  ASSERT_TRUE(client.tracker.wait_for("echo", 1, 10.0));
  dds::CallOptions call;
  call.timeout_s = 30;
  call.stall_s = 20;
  EchoRequest stuck, other;
  stuck.payload({1.0});
  stuck.work_time_s(4.0);
  other.payload({2.0});
  other.work_time_s(1.6);  // ends after the stuck one's deadline
  const auto t0 = std::chrono::steady_clock::now();
  auto f_stuck = client.echo.call_async(stuck, call);
  auto f_other = client.echo.call_async(other, call);
  EXPECT_EQ(f_other.get().status().code(), REPLY_OK);
  const double other_done_s = elapsed_s(t0);
  EXPECT_LT(other_done_s, 3.0) << "the two requests did not run at once";
  const std::string me = instance_of(worker);
  int polls = 0, live_polls = 0;
  while (elapsed_s(t0) < 3.5) {
    for (const auto& [st, live] : client.tracker.all()) {
      if (st.instance_id() != me) continue;
      ++polls;
      if (live || st.state() != SERVICE_STALLED) ++live_polls;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_GT(polls, 20);
  EXPECT_EQ(live_polls, 0) << "the worker was advertised again while a handler was overdue";
  EXPECT_EQ(f_stuck.get().status().code(), REPLY_OK);
  EXPECT_TRUE(client.tracker.wait_for("echo", 1, 5.0)) << "the worker did not come back after its handlers ended";
}

}  // namespace
}  // namespace flexmdo
