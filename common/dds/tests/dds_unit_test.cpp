// The DDS layer in one process: profiles parse into the QoS the docs
// promise, options and samples are validated with messages that name the
// field, checksums match published FNV-1a vectors.
#include "flexmdo/dds/cli.hpp"
#include "flexmdo/dds/request_reply.hpp"
#include "flexmdo/dds/validate.hpp"
#include "flexmdo/util/checksum.hpp"

#include "echoPubSubTypes.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include <malloc.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cstdlib>

namespace flexmdo {
namespace {

namespace fdds = eprosima::fastdds::dds;

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

// A service's main keeps freed memory (flexmdo/util/memory.hpp): a 64 MB
// block, above glibc's largest dynamic mmap threshold (32 MB), comes from
// the heap, and stays in the process when freed.
TEST(Cli, AServicesMainServesLargeBlocksFromTheHeapAndKeepsThem) {
  const int code = flexmdo::dds::run_reporting_errors("test", [] {
    const std::size_t size = 64u << 20;
    const int mapped_before = mallinfo2().hblks;
    char* block = static_cast<char*>(std::malloc(size));
    block[0] = block[size - 1] = 1;
    EXPECT_EQ(mallinfo2().hblks, mapped_before) << "the block was mapped, not taken from the heap";
    std::free(block);
    EXPECT_GE(mallinfo2().fordblks, size) << "the freed block went back to the system";
    return 7;
  });
  EXPECT_EQ(code, 7);
}

TEST(Checksum, MatchesPublishedFnv1a64Vectors) {
  // Reference values of the FNV-1a 64-bit test suite (Fowler, Noll, Vo).
  EXPECT_EQ(fnv1a("", 0), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a("a", 1), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a("foobar", 6), 0x85944171f73967e8ULL);
  // Chaining equals hashing the concatenation.
  EXPECT_EQ(fnv1a("bar", 3, fnv1a("foo", 3)), fnv1a("foobar", 6));
}

TEST(Profiles, WritersAndReadersGetTheDocumentedQos) {
  dds::Participant participant;
  dds::Writer<EchoRequestPubSubType> request(participant, "unit/request", dds::profile::kRequestWriter);
  const auto rq = request.get()->get_qos();
  EXPECT_EQ(rq.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(rq.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(rq.history().kind, fdds::KEEP_ALL_HISTORY_QOS);
  EXPECT_EQ(rq.resource_limits().max_samples, 1000);
  EXPECT_EQ(rq.reliable_writer_qos().times.heartbeatPeriod.seconds, 0);
  EXPECT_EQ(rq.reliable_writer_qos().times.heartbeatPeriod.nanosec, 50000000u);

  dds::Writer<MatrixSnapshotPubSubType> state(participant, "unit/state", dds::profile::kStateWriter);
  const auto sq = state.get()->get_qos();
  EXPECT_EQ(sq.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(sq.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(sq.history().depth, 1);
  EXPECT_EQ(sq.publish_mode().kind, fdds::ASYNCHRONOUS_PUBLISH_MODE);

  dds::Writer<ServiceStatusPubSubType> status(participant, "unit/status", dds::profile::kStatusWriter);
  const auto lq = status.get()->get_qos();
  EXPECT_EQ(lq.liveliness().kind, fdds::AUTOMATIC_LIVELINESS_QOS);
  EXPECT_EQ(lq.liveliness().lease_duration.seconds, 2);
  EXPECT_EQ(lq.reliable_writer_qos().times.heartbeatPeriod.nanosec, 10000000u);

  // A newcomer's readers ask for the transient-local history 5 ms after
  // matching (Fast DDS's default is 70 ms): a client's first status sample,
  // and so its first call, waits that much less.
  for (const char* name : {dds::profile::kStatusReader, dds::profile::kStateReader}) {
    dds::Reader<ServiceStatusPubSubType> reader(participant, std::string("unit/") + name, name);
    const auto times = reader.get()->get_qos().reliable_reader_qos().times;
    EXPECT_EQ(times.initialAcknackDelay.seconds, 0) << name;
    EXPECT_EQ(times.initialAcknackDelay.nanosec, 5000000u) << name;
    EXPECT_EQ(times.heartbeatResponseDelay.nanosec, 5000000u) << name;
  }
}

TEST(ParticipantIds, IdsWithAnShmPortSegmentAreTriedLast) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("flexmdo-shm-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const dds::ShmPortRule rule;
  // Domain 3: user-data port of id 5 and 7, metatraffic port of id 9; a port
  // of domain 4 (id 0) must not count.
  for (const std::uint32_t port : {7400u + 750 + 11 + 10, 7400u + 750 + 11 + 14, 7400u + 750 + 10 + 18,
                                   7400u + 1000 + 11}) {
    std::ofstream(dds::shm_port_file(dir.string(), port)) << "";
  }
  const auto order = dds::participant_id_order(3, rule, dir.string(), 1);
  ASSERT_EQ(order.size(), 120u);
  EXPECT_EQ(std::set<int>(order.begin(), order.end()).size(), 120u);
  EXPECT_EQ(std::set<int>(order.end() - 3, order.end()), (std::set<int>{5, 7, 9}));
  EXPECT_NE(std::find(order.begin(), order.end() - 3, 0), order.end() - 3);
  // The free ids come in a random order: another seed, another first id.
  std::set<int> first_ids;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) first_ids.insert(dds::participant_id_order(3, rule, dir.string(), seed)[0]);
  EXPECT_GT(first_ids.size(), 10u);
  std::filesystem::remove_all(dir);
}

TEST(ParticipantIds, ALiveParticipantsShmSegmentIsWhereTheRuleSays) {
  dds::ParticipantOptions shm;
  shm.participant_profile = "flexmdo_loopback_shm";  // the default makes no SHM segment
  dds::Participant a(shm);
  dds::Participant b(shm);
  EXPECT_NE(a.participant_id(), b.participant_id());
  const dds::ShmPortRule rule;
  for (const auto* p : {&a, &b}) {
    const std::uint32_t user_port = rule.base + rule.domain_gain * p->options().domain_id + 11 +
                                    rule.participant_gain * p->participant_id();
    EXPECT_TRUE(std::filesystem::exists(dds::shm_port_file("/dev/shm", user_port)))
        << "participant id " << p->participant_id() << ": no " << dds::shm_port_file("/dev/shm", user_port);
  }
  // Their segments make their ids go last for a third participant: after
  // every id without one (other processes of the host, a test running
  // beside this one, may hold segments too).
  auto held_ids = [&] {
    long held = 0;
    for (int id = 0; id < 120; ++id) {
      bool any = false;
      for (const std::uint32_t offset : rule.offsets) {
        any = any || std::filesystem::exists(dds::shm_port_file(
                         "/dev/shm", rule.base + rule.domain_gain * a.options().domain_id + offset +
                                         rule.participant_gain * static_cast<std::uint32_t>(id)));
      }
      held += any ? 1 : 0;
    }
    return held;
  };
  const long held_before = held_ids();
  const auto order = dds::participant_id_order(a.options().domain_id, rule, "/dev/shm", 7);
  const long held = std::max(held_before, held_ids());  // another process may come or go meanwhile
  ASSERT_GE(held, 2);
  for (const auto* p : {&a, &b}) {
    EXPECT_GE(std::find(order.begin(), order.end(), p->participant_id()) - order.begin(), 120 - held)
        << "participant id " << p->participant_id() << " is not among the " << held << " held ids at the end";
  }
}

// The default: UDP on 127.0.0.1 only (no SHM, docs/dds-layer.md); the
// opt-in SHM profile adds the shared-memory transport and nothing else.
TEST(Profiles, LoopbackParticipantUsesOnlyUdpOn127AndTheShmProfileAddsShm) {
  const auto udp_on_loopback = [](const auto& descriptor) {
    const auto* udp = dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(descriptor.get());
    return udp != nullptr && udp->interfaceWhiteList == std::vector<std::string>{"127.0.0.1"};
  };
  dds::Participant participant;
  const auto qos = participant.get()->get_qos();
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 1u);
  EXPECT_TRUE(udp_on_loopback(qos.transport().user_transports[0]));
  const auto& peers = qos.wire_protocol().builtin.initialPeersList;
  ASSERT_EQ(peers.size(), 1u);
  EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(*peers.begin()), "127.0.0.1");

  dds::ParticipantOptions shm;
  shm.participant_profile = "flexmdo_loopback_shm";
  dds::Participant with_shm(shm);
  const auto shm_qos = with_shm.get()->get_qos();
  EXPECT_FALSE(shm_qos.transport().use_builtin_transports);
  ASSERT_EQ(shm_qos.transport().user_transports.size(), 2u);
  EXPECT_NE(dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(
                shm_qos.transport().user_transports[0].get()),
            nullptr);
  EXPECT_TRUE(udp_on_loopback(shm_qos.transport().user_transports[1]));
}

// The UDP sockets of every participant on the loopback profile (the
// default) get 4 MiB send and receive buffers, capped by the kernel at
// net.core.wmem_max / rmem_max: with the kernel's default (208 KiB) the
// fragments of a sample of some hundred KB overflowed the receive buffer
// and waited for the writer's next heartbeat (docs/dds-layer.md, "Socket
// buffers"). Read back from the process's own sockets (getsockopt reports
// twice the size set, the kernel's bookkeeping).
TEST(Profiles, LoopbackUdpSocketsGetFourMebibyteBuffers) {
  auto udp_buffers = [] {
    std::map<int, std::pair<int, int>> out;  // fd -> (SO_RCVBUF, SO_SNDBUF) of each UDP socket
    for (const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) {
      const int fd = std::atoi(e.path().filename().c_str());
      struct stat st {};
      if (fstat(fd, &st) != 0 || !S_ISSOCK(st.st_mode)) continue;
      int type = 0, rcv = 0, snd = 0;
      socklen_t len = sizeof type;
      if (getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_DGRAM) continue;
      len = sizeof rcv;
      getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcv, &len);
      len = sizeof snd;
      getsockopt(fd, SOL_SOCKET, SO_SNDBUF, &snd, &len);
      out[fd] = {rcv, snd};
    }
    return out;
  };
  auto sysctl = [](const char* path) {
    long v = 0;
    std::ifstream(path) >> v;
    return v;
  };
  const long want = 4l << 20;
  const long rcv_cap = std::min(want, sysctl("/proc/sys/net/core/rmem_max"));
  const long snd_cap = std::min(want, sysctl("/proc/sys/net/core/wmem_max"));
  const auto before = udp_buffers();
  dds::Participant participant;
  dds::Writer<EchoRequestPubSubType> writer(participant, "unit/buffers", dds::profile::kRequestWriter);
  const auto sockets = udp_buffers();
  ASSERT_GT(sockets.size(), before.size()) << "the participant opened no UDP socket";
  // Fast DDS receives on its input sockets (metatraffic and user data)
  // and sends from an output socket: each has the buffer of its direction.
  int receiving = 0, sending = 0, neither = 0;
  for (const auto& [fd, buffers] : sockets) {
    if (before.count(fd) != 0) continue;
    const auto [rcv, snd] = buffers;
    receiving += rcv >= 2 * rcv_cap;
    sending += snd >= 2 * snd_cap;
    neither += rcv < 2 * rcv_cap && snd < 2 * snd_cap;
  }
  EXPECT_GE(receiving, 2) << "input sockets (metatraffic, user data) without a receive buffer of " << 2 * rcv_cap << " B";
  EXPECT_GE(sending, 1) << "no output socket with a send buffer of " << 2 * snd_cap << " B";
  EXPECT_EQ(neither, 0) << "UDP sockets with neither buffer enlarged";
}

// A tracker's watchers run after every status sample it takes, and never
// after unwatch has returned. A RequestClient sends a call that waits for a
// worker from its watcher, as soon as the worker is heard (before: at its
// next deadline check, up to 20 ms later; a study's first call to each
// service waited for it).
TEST(StatusTracker, WatchersRunAfterEverySampleAndNotAfterUnwatch) {
  dds::ParticipantOptions own_domain;
  own_domain.domain_id = 118;  // no other test's services announce here
  dds::Participant participant(own_domain);
  dds::StatusTracker tracker(participant);
  std::atomic<int> calls{0};
  std::atomic<bool> live_when_called{false};
  const auto id = tracker.watch([&] {
    ++calls;
    if (!tracker.live("unit-watch").empty()) live_when_called = true;
  });
  dds::StatusOptions fast;
  fast.period_s = 0.05;
  fast.min_interval_s = 0;
  auto publisher = std::make_unique<dds::StatusPublisher>(
      participant, dds::make_identity("unit-watch", "dds_unit_test"), "unit/watch/request", fast);
  ASSERT_TRUE(dds::wait_until([&] { return live_when_called.load(); }, 5.0))
      << "no watcher call saw the publisher live (" << calls << " calls)";
  const int seen = calls;
  ASSERT_TRUE(dds::wait_until([&] { return calls >= seen + 3; }, 5.0)) << "the watcher ran for the first samples only";
  tracker.unwatch(id);
  const int at_unwatch = calls;
  const auto written = publisher->samples_written();
  ASSERT_TRUE(dds::wait_until([&] { return publisher->samples_written() >= written + 4; }, 5.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(calls, at_unwatch) << "a watcher ran after unwatch returned";
  // A second watcher, and unwatch of an id that is not watching, change nothing else.
  std::atomic<int> second{0};
  const auto id2 = tracker.watch([&] { ++second; });
  tracker.unwatch(id);
  ASSERT_TRUE(dds::wait_until([&] { return second >= 2; }, 5.0));
  tracker.unwatch(id2);
  publisher.reset();
}

TEST(Profiles, UnknownProfileAndBadDomainAreNamed) {
  dds::ParticipantOptions bad_profile;
  bad_profile.participant_profile = "no_such_profile";
  EXPECT_NE(error_of([&] { dds::Participant p(bad_profile); })
                .find("participant profile 'no_such_profile' is not in"),
            std::string::npos);
  dds::ParticipantOptions bad_file;
  bad_file.profiles_file = "/nonexistent/profiles.xml";
  EXPECT_NE(error_of([&] { dds::Participant p(bad_file); })
                .find("DDS profiles file '/nonexistent/profiles.xml' cannot be read"),
            std::string::npos);
  dds::ParticipantOptions bad_domain;
  bad_domain.domain_id = 300;
  EXPECT_EQ(error_of([&] { dds::resolve(bad_domain); }),
            "ParticipantOptions::domain_id = 300 is outside [0, 232]");
  dds::ParticipantOptions bad_server;
  bad_server.discovery_server = "server.example:99999";
  EXPECT_NE(error_of([&] { dds::Participant p(bad_server); })
                .find("FLEXMDO_DISCOVERY_SERVER = 'server.example:99999' is not IPv4:port"),
            std::string::npos);
}

TEST(Profiles, DiscoveryServerMakesTheParticipantAClient) {
  dds::ParticipantOptions options;
  options.discovery_server = "127.0.0.1:11999";
  dds::Participant participant(options);
  const auto& d = participant.get()->get_qos().wire_protocol().builtin.discovery_config;
  EXPECT_EQ(d.discoveryProtocol, eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT);
  ASSERT_EQ(d.m_DiscoveryServers.size(), 1u);
  options.super_client = true;
  dds::Participant monitor(options);
  EXPECT_EQ(monitor.get()->get_qos().wire_protocol().builtin.discovery_config.discoveryProtocol,
            eprosima::fastrtps::rtps::DiscoveryProtocol_t::SUPER_CLIENT);
}

TEST(CallOptions, InvalidValuesAreNamed) {
  dds::CallOptions o;
  o.timeout_s = -1;
  EXPECT_EQ(error_of([&] { dds::validate(o); }), "CallOptions: timeout_s = -1 must be greater than 0");
  o = {};
  o.max_attempts = 0;
  EXPECT_EQ(error_of([&] { dds::validate(o); }),
            "CallOptions: max_attempts = 0 is outside the allowed range [1, 100]");
  o = {};
  o.accept_timeout_s = std::nan("");
  EXPECT_EQ(error_of([&] { dds::validate(o); }),
            "CallOptions: accept_timeout_s = NaN is not a finite number; give a finite value");
}

StructuralMatrices identity_matrices(unsigned n) {
  StructuralMatrices m;
  m.dof_count(n);
  m.dof_labels().resize(n);
  m.stiffness_si().assign(n * n, 0.0);
  m.mass_si().assign(n * n, 0.0);
  for (unsigned i = 0; i < n; ++i) {
    m.stiffness_si()[i + i * n] = 1e6;
    m.mass_si()[i + i * n] = 1.0;
  }
  return m;
}

TEST(ValidateMatrices, AcceptsAGoodPairAndNamesEachDefect) {
  EXPECT_NO_THROW(dds::validate_structural_matrices(identity_matrices(4), "M"));
  auto m = identity_matrices(3);
  m.stiffness_si()[1] = 5.0;  // (1, 0) without (0, 1)
  EXPECT_EQ(error_of([&] { dds::validate_structural_matrices(m, "M"); }),
            "M.stiffness_si is not symmetric: entry (1, 0) = 5 but (0, 1) = 0; allowed difference 0.01");
  m = identity_matrices(3);
  m.mass_si()[4] = -1.0;
  EXPECT_EQ(error_of([&] { dds::validate_structural_matrices(m, "M"); }),
            "M.mass_si diagonal entry 1 = -1 is negative; a mass matrix has a non-negative diagonal");
  m = identity_matrices(3);
  m.dof_count(0);
  EXPECT_EQ(error_of([&] { dds::validate_structural_matrices(m, "M"); }),
            "M.dof_count = 0 is outside [1, 5000]");
  m = identity_matrices(2);
  m.dof_labels()[1].station_id(-4);
  EXPECT_EQ(error_of([&] { dds::validate_structural_matrices(m, "M"); }),
            "M.dof_labels[1].station_id = -4 is negative; station ids count from 0 at the beam root");
}

TEST(StatusTracker, SeesAPublisherAndForgetsItWhenItStops) {
  dds::Participant participant;
  dds::StatusTracker tracker(participant);
  {
    dds::StatusPublisher status(participant, dds::make_identity("unit", "dds_unit_test"), "t");
    ASSERT_TRUE(tracker.wait_for("unit", 1, 5.0));
    const auto live = tracker.live("unit");
    ASSERT_EQ(live.size(), 1u);
    EXPECT_EQ(live[0].implementation(), "dds_unit_test");
    EXPECT_EQ(live[0].pid(), static_cast<int>(getpid()));
    EXPECT_TRUE(tracker.is_live(status.identity().instance_id));
  }
  // The destructor announced STOPPING and disposed the instance.
  const auto t0 = std::chrono::steady_clock::now();
  while (!tracker.live("unit").empty() &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(3)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(tracker.live("unit").empty());
}

// A worker of short requests flips busy/idle hundreds of times a second; each
// flip was a sample to every reader of flexmdo/status (a study: ~10 000).
TEST(StatusPublisher, BusyIdleFlipsAreCoalescedAndTheLastStateArrives) {
  dds::Participant participant;
  dds::StatusTracker tracker(participant);
  dds::StatusOptions o;  // period 0.5 s, min_interval 0.25 s
  dds::StatusPublisher status(participant, dds::make_identity("flips", "dds_unit_test"), "t", o);
  status.set_state(SERVICE_IDLE);
  ASSERT_TRUE(tracker.wait_for("flips", 1, 5.0));
  const std::uint64_t before = status.samples_written();
  const auto t0 = std::chrono::steady_clock::now();
  int flips = 0;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(1000)) {
    status.set_state(flips % 2 == 0 ? SERVICE_BUSY : SERVICE_IDLE);
    status.set_queue_length(static_cast<unsigned>(flips % 3));
    ++flips;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  status.set_state(SERVICE_BUSY);
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::uint64_t during = status.samples_written() - before;
  EXPECT_GT(flips, 300);
  // At most one sample per min_interval (and the one at once after a quiet spell).
  EXPECT_LE(during, static_cast<std::uint64_t>(elapsed_s / o.min_interval_s) + 2) << flips << " flips";
  EXPECT_GE(during, 2u) << "the changes must still be published while they go on";
  // The last state arrives within min_interval (plus delivery).
  const auto t1 = std::chrono::steady_clock::now();
  bool busy_seen = false;
  while (!busy_seen && std::chrono::steady_clock::now() - t1 < std::chrono::seconds(2)) {
    const auto live = tracker.live("flips");
    busy_seen = !live.empty() && live[0].state() == SERVICE_BUSY && live[0].queue_length() == static_cast<unsigned>((flips - 1) % 3);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(busy_seen) << "the last state (busy) did not arrive";
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), o.min_interval_s + 0.2);
  // A busy spell shorter than the interval still shows: busy, then idle.
  status.set_state(SERVICE_IDLE);
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  status.set_queue_length(7);  // after a quiet spell: at once, and an interval begins
  status.set_state(SERVICE_BUSY);
  std::this_thread::sleep_for(std::chrono::milliseconds(1));
  status.set_state(SERVICE_IDLE);
  std::vector<ServiceState> seen;
  const auto t2 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t2 < std::chrono::milliseconds(900)) {
    const auto live = tracker.live("flips");
    if (!live.empty() && (seen.empty() || seen.back() != live[0].state())) seen.push_back(live[0].state());
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_FALSE(seen.empty());
  EXPECT_NE(std::find(seen.begin(), seen.end(), SERVICE_BUSY), seen.end()) << "the 1 ms busy spell never showed";
  EXPECT_EQ(seen.back(), SERVICE_IDLE) << "the idle after it never came";
  // Stalled is published at once, however recent the last sample.
  const std::uint64_t n = status.samples_written();
  status.set_state(SERVICE_STALLED);
  EXPECT_EQ(status.samples_written(), n + 1);
  // No change: one heartbeat per period.
  const std::uint64_t quiet = status.samples_written();
  std::this_thread::sleep_for(std::chrono::milliseconds(1600));
  const std::uint64_t beats = status.samples_written() - quiet;
  EXPECT_GE(beats, 2u);
  EXPECT_LE(beats, 4u);
}

TEST(StatusOptions, MinIntervalMustNotExceedPeriod) {
  dds::Participant participant;
  dds::StatusOptions o;
  o.min_interval_s = 0.6;
  EXPECT_EQ(error_of([&] { dds::StatusPublisher s(participant, dds::make_identity("x", "y"), "t", o); }),
            "StatusOptions: min_interval_s = 0.6 is outside the allowed range [0, 0.5]");
}

TEST(StatusOptions, LeaseMustExceedPeriod) {
  dds::Participant participant;
  dds::StatusOptions o;
  o.period_s = 1.0;
  o.lease_s = 0.5;
  EXPECT_EQ(error_of([&] {
              dds::StatusPublisher s(participant, dds::make_identity("x", "y"), "t", o);
            }),
            "StatusOptions::lease_s = 0.5 must be greater than period_s = 1");
}

}  // namespace
}  // namespace flexmdo
