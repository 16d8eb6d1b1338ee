// flexmdo-bench-dds: what DDS costs on this host.
//  - request/reply round trip of a 1 KB payload to a flexmdo-echo process (p50, p99);
//  - one-way throughput of 1 MB and 8 MB samples (write + acknowledgement by a
//    reader in another process);
//  over UDP on 127.0.0.1 (the default) and SHM (+UDP), open and with DDS Security
//  (deploy/security init: authentication, access control, everything
//  encrypted), beside memcpy of the same bytes in one process (the physical limit). Prints a table, writes
//  build/bench/dds.json. Not a test: nothing here passes or fails on time.
#include "echo_node.hpp"
#include "process.hpp"

#include "flexmdo/dds/request_reply.hpp"
#include "flexmdo/dds/topics.hpp"

#include <nlohmann/json.hpp>

#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

namespace flexmdo {
namespace {

using Clock = std::chrono::steady_clock;
using EchoClient = dds::RequestClient<EchoRequestPubSubType, EchoReplyPubSubType>;

std::string bin_dir() {
  return std::filesystem::canonical("/proc/self/exe").parent_path().string();
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5));
  return v[k];
}

nlohmann::json round_trip(const std::string& profile, int calls) {
  const std::vector<std::string> env = {"FLEXMDO_DDS_PROFILE=" + profile};
  testing::ChildProcess server({bin_dir() + "/flexmdo-echo", "serve"}, env);
  if (!server.wait_for_output("serving as", 10)) throw std::runtime_error("echo server did not start");
  dds::ParticipantOptions o;
  o.participant_profile = profile;
  dds::Participant participant(o);
  dds::StatusTracker tracker(participant);
  EchoClient client(participant, dds::service_topics("echo"),
                    dds::make_identity("bench", "flexmdo-bench-dds"), tracker);
  EchoRequest req;
  req.payload().assign(128, 1.25);  // 1 KiB
  for (int i = 0; i < 50; ++i) client.call(req);  // warm up
  std::vector<double> us;
  for (int i = 0; i < calls; ++i) {
    const auto t0 = Clock::now();
    client.call(req);
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  return {{"profile", profile}, {"payload_bytes", 1024}, {"calls", calls},
          {"p50_us", percentile(us, 0.5)}, {"p99_us", percentile(us, 0.99)},
          {"max_us", percentile(us, 1.0)}};
}

nlohmann::json throughput(const std::string& profile, unsigned dofs, int samples) {
  const std::vector<std::string> env = {"FLEXMDO_DDS_PROFILE=" + profile};
  testing::ChildProcess sink({bin_dir() + "/flexmdo-echo", "subscribe-matrices", "--count",
                              std::to_string(samples), "--timeout-s", "120"},
                             env);
  dds::ParticipantOptions o;
  o.participant_profile = profile;
  dds::Participant participant(o);
  dds::Writer<MatrixSnapshotPubSubType> writer(participant, dds::kMatrixSnapshotTopic,
                                               dds::profile::kStateWriter);
  if (!writer.wait_for_matched(1, 10)) throw std::runtime_error("sink did not match");
  MatrixSnapshot sample;
  sample.snapshot_id("bench");
  sample.matrices(echo::make_test_matrices(dofs));
  sample.checksum(echo::matrices_checksum(sample.matrices()));
  const double bytes = 16.0 * dofs * dofs;
  std::vector<double> seconds;
  for (int i = 0; i < samples; ++i) {
    const auto t0 = Clock::now();
    writer.write(sample);
    if (!writer.wait_for_acknowledgments(30)) throw std::runtime_error("no acknowledgement in 30 s");
    seconds.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  sink.wait(30);
  double total = 0;
  for (double s : seconds) total += s;
  const std::string out = sink.output();
  return {{"profile", profile}, {"sample_bytes", bytes}, {"samples", samples},
          {"median_ms", 1e3 * percentile(seconds, 0.5)},
          {"throughput_MB_per_s", bytes * samples / total / 1e6},
          {"sink_report", out.substr(0, out.find('\n'))}};
}

nlohmann::json memcpy_rate(std::size_t bytes, int repeats) {
  std::vector<char> a(bytes, 1), b(bytes, 0);
  std::memcpy(b.data(), a.data(), bytes);
  const auto t0 = Clock::now();
  for (int i = 0; i < repeats; ++i) {
    a[static_cast<std::size_t>(i) % bytes] = static_cast<char>(i);
    std::memcpy(b.data(), a.data(), bytes);
  }
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  volatile char sink = b[bytes / 2];
  (void)sink;
  return {{"sample_bytes", bytes}, {"throughput_MB_per_s", bytes * static_cast<double>(repeats) / s / 1e6}};
}

}  // namespace
}  // namespace flexmdo

int main() {
  using namespace flexmdo;
  if (std::getenv("FLEXMDO_DOMAIN_ID") == nullptr) setenv("FLEXMDO_DOMAIN_ID", "77", 1);
  utsname u{};
  uname(&u);
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  nlohmann::json result;
  result["machine"] = {{"host", host}, {"kernel", u.release}, {"cores", std::thread::hardware_concurrency()}};
  // Secure profiles of a throw-away study CA (deploy/security init).
  const std::string sec = (std::filesystem::temp_directory_path() / ("flexmdo-bench-sec-" + std::to_string(getpid()))).string();
  const std::string init = std::string(FLEXMDO_SOURCE_TREE) + "/deploy/security init " + sec + " >/dev/null";
  std::vector<std::pair<std::string, std::string>> profiles = {
      {"UDP 127.0.0.1 (default)", "flexmdo_loopback"}, {"SHM+UDP (opt-in)", "flexmdo_loopback_shm"}};
  if (std::system(init.c_str()) == 0) {
    const std::string files = std::string(FLEXMDO_SOURCE_TREE) + "/deploy/profiles/qos.xml:" + FLEXMDO_SOURCE_TREE +
                              "/deploy/profiles/loopback.xml:" + sec + "/profiles.xml";
    setenv("FLEXMDO_DDS_PROFILES", files.c_str(), 1);
    profiles.push_back({"secure UDP 127.0.0.1", "flexmdo_secure_echo"});
  } else {
    std::printf("deploy/security init failed: the secure rows are left out\n");
  }
  std::printf("flexmdo-bench-dds (%s, %u cores)\n\n", u.release, std::thread::hardware_concurrency());
  std::printf("%-16s %-22s %12s %12s %14s\n", "transport", "measurement", "p50 / median", "p99",
              "throughput");
  for (const auto& [label, profile] : profiles) {
    auto rt = round_trip(profile, 2000);
    result["round_trip"].push_back(rt);
    std::printf("%-16s %-22s %9.1f us %9.1f us %14s\n", label.c_str(), "1 KB request/reply",
                rt["p50_us"].get<double>(), rt["p99_us"].get<double>(), "");
    for (auto [dofs, n, name] : {std::tuple{256u, 40, "1 MB one-way"}, std::tuple{724u, 15, "8 MB one-way"}}) {
      auto tp = throughput(profile, dofs, n);
      result["throughput"].push_back(tp);
      std::printf("%-16s %-22s %9.2f ms %12s %9.0f MB/s\n", label.c_str(), name,
                  tp["median_ms"].get<double>(), "", tp["throughput_MB_per_s"].get<double>());
    }
  }
  for (auto [bytes, name] : {std::pair{std::size_t{1} << 20, "1 MB memcpy"}, std::pair{std::size_t{8386816}, "8 MB memcpy"}}) {
    auto m = memcpy_rate(bytes, 200);
    result["memcpy"].push_back(m);
    std::printf("%-16s %-22s %12s %12s %9.0f MB/s\n", "in-process", name, "", "",
                m["throughput_MB_per_s"].get<double>());
  }
  std::filesystem::remove_all(sec);
  std::filesystem::create_directories(FLEXMDO_BENCH_DIR);
  const std::string path = std::string(FLEXMDO_BENCH_DIR) + "/dds.json";
  std::ofstream(path) << result.dump(2) << "\n";
  std::printf("\nwrote %s\n", path.c_str());
  return 0;
}
