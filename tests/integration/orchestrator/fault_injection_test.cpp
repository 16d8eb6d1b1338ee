// Fault injection: the sandwich study over DDS with two workers of every
// kind; the first worker of one kind seen busy (its status on flexmdo/status)
// is killed with SIGKILL. The study must still converge to the in-process
// design, every number of results.json to 1e-12. One test per worker kind.
#include "process.hpp"
#include "study_files.hpp"

#include "flexmdo/dds/participant.hpp"
#include "flexmdo/dds/status.hpp"
#include "flexmdo/util/yaml_reader.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

namespace fs = std::filesystem;
using flexmdo::testing::bin;
using flexmdo::testing::ChildProcess;

namespace {

std::string temp_dir(const std::string& name) { return flexmdo::testing::fresh_temp_dir("fault-" + name); }

void kill_busy_worker_and_compare(const std::string& kind) {
  const std::string dir = temp_dir(kind);
  const std::string case_path = flexmdo::testing::write_example_case(
      dir, "  concepts: [sandwich]\n  max_iterations: 6\n  structural_mass_in_beam_kg: 100\n");
  ChildProcess reference({bin("flexmdo-orchestrator"), "run", case_path, "--out", dir + "/in-process", "--in-process",
                          "--quiet"});
  ASSERT_EQ(reference.wait(180), 0) << reference.output();

  std::vector<std::unique_ptr<ChildProcess>> services;
  auto start = [&](std::vector<std::string> argv) {
    const std::string what = argv.at(0).substr(argv.at(0).rfind('/') + 1);
    services.push_back(std::make_unique<ChildProcess>(std::move(argv)));
    ChildProcess& p = *services.back();
    if (p.wait_for_output("serving as", 30)) return;
    const int code = p.wait(1.0);  // -1: still running
    FAIL() << what << " (pid " << p.pid() << ") did not start serving; "
           << (code < 0 ? std::string("still running") : "exit code " + std::to_string(code) +
                                                             (code > 128 ? " (signal " + std::to_string(code - 128) + ")" : ""))
           << "; its output: '" << p.output() << "'";
  };
  for (int copy = 0; copy < 2; ++copy) {  // a spare of every kind
    start({bin("flexmdo-loads"), "serve", "--threads", "1"});
    start({bin("flexmdo-panel-sizer"), "serve"});
    start({bin("flexmdo-section-sizer"), "serve"});
    start({bin("flexmdo-condensation"), "serve"});
  }
  flexmdo::dds::Participant participant;
  flexmdo::dds::StatusTracker tracker(participant);
  ASSERT_TRUE(tracker.wait_for(kind, 2, 20.0));

  ChildProcess study({bin("flexmdo-orchestrator"), "run", case_path, "--out", dir + "/dds"});
  int killed_pid = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (killed_pid == 0 && study.running() &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    for (const auto& s : tracker.live(kind)) {
      if (s.state() != flexmdo::SERVICE_BUSY) continue;
      for (auto& p : services) {
        if (p->pid() == s.pid()) {
          p->signal(SIGKILL);
          killed_pid = s.pid();
        }
      }
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_NE(killed_pid, 0) << "no " << kind << " worker was seen busy";
  const int rc = study.wait(300);
  ASSERT_EQ(rc, 0) << study.output();
  const auto dds = flexmdo::testing::results(dir + "/dds");
  flexmdo::testing::expect_same_design(flexmdo::testing::results(dir + "/in-process"), dds);
  // Nothing in the record is credited to the killed worker after its death
  // is not asserted: a step it finished before the kill is rightly its own.
  std::printf("%s: killed pid %d mid-study; study converged to the in-process design\n", kind.c_str(), killed_pid);
  fs::remove_all(dir);
}

TEST(FaultInjection, LoadsWorkerKilledMidRequest) { kill_busy_worker_and_compare("loads"); }
TEST(FaultInjection, PanelSizerWorkerKilledMidRequest) { kill_busy_worker_and_compare("panel-sizer"); }
TEST(FaultInjection, SectionSizerWorkerKilledMidRequest) { kill_busy_worker_and_compare("section-sizer"); }
TEST(FaultInjection, CondensationWorkerKilledMidRequest) { kill_busy_worker_and_compare("condensation"); }

}  // namespace
