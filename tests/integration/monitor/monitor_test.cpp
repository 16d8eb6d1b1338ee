// flexmdo-monitor against real services: `services` lists them with kind
// and implementation and does not list itself (it only subscribes); a
// monitor started after a load set was published (mid-study) prints it at
// once (durable topic); `echo` prints status samples as JSON; an unknown
// topic is refused naming the allowed ones.
#include "loads_node.hpp"
#include "flexmdo/translate/loads.hpp"
#include "process.hpp"

#include "flexmdo/dds/request_reply.hpp"
#include "flexmdo/loads/case_file.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sstream>

namespace flexmdo {
namespace {

std::string source(const std::string& rel) {
  const char* src = std::getenv("FLEXMDO_SOURCE_DIR");
  return std::string(src ? src : ".") + "/" + rel;
}

std::string monitor(const std::vector<std::string>& args, int expected_exit = 0) {
  std::vector<std::string> argv = {testing::bin("flexmdo-monitor")};
  argv.insert(argv.end(), args.begin(), args.end());
  testing::ChildProcess m(argv);
  EXPECT_EQ(m.wait(60), expected_exit) << m.output();
  return m.output();
}

TEST(Monitor, ListsServicesAndShowsTheCurrentLoadSetToALateJoiner) {
  testing::ChildProcess loads({testing::bin("flexmdo-loads"), "serve", "--threads", "2"});
  testing::ChildProcess panels({testing::bin("flexmdo-panel-sizer"), "serve"});
  ASSERT_TRUE(loads.wait_for_output("serving as", 20) && panels.wait_for_output("serving as", 20));

  const std::string listed = monitor({"services", "--wait-s", "5"});
  EXPECT_NE(listed.find("flexmdo-loads"), std::string::npos) << listed;
  EXPECT_NE(listed.find("flexmdo-panel-sizer"), std::string::npos) << listed;
  EXPECT_NE(listed.find("2 live services"), std::string::npos) << listed;

  // A study step: the loads of the example, iteration 2 of study "monitor-test".
  {
    dds::Participant participant;
    dds::StatusTracker tracker(participant);
    dds::RequestClient<LoadsRequestPubSubType, LoadsReplyPubSubType> client(
        participant, dds::service_topics("loads"), dds::make_identity("test", "monitor_test"), tracker);
    LoadsRequest req = translate::to_idl(loads::read_case_file(source("examples/bizjet.yaml")));
    req.header().study_id("monitor-test");
    req.header().outer_iteration(2);
    dds::CallOptions call;
    call.timeout_s = 120;
    ASSERT_EQ(client.call(req, call).status().code(), REPLY_OK);
  }
  // Started after the load set was published: it is shown at once.
  const auto t0 = std::chrono::steady_clock::now();
  const std::string late = monitor({"loads", "--count", "1", "--timeout-s", "20"});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 15);
  EXPECT_NE(late.find("study 'monitor-test' iteration 2, aircraft bizjet, stable"), std::string::npos) << late;
  EXPECT_NE(late.find("aft_fuselage"), std::string::npos) << late;
  EXPECT_NE(late.find("envelope"), std::string::npos) << late;
  const std::string as_json = monitor({"echo", "flexmdo/loads/load_set", "--count", "1", "--timeout-s", "20"});
  const auto j = nlohmann::json::parse(as_json.substr(0, as_json.find('\n')));
  EXPECT_EQ(j["study_id"], "monitor-test");
  EXPECT_EQ(j["outer_iteration"], 2);

  const std::string status = monitor({"echo", "flexmdo/status", "--count", "1", "--timeout-s", "10"});
  EXPECT_NE(status.find("\"service_kind\""), std::string::npos) << status;
  const std::string refused = monitor({"echo", "flexmdo/nothing", "--count", "1", "--timeout-s", "1"}, 2);
  EXPECT_NE(refused.find("allowed: flexmdo/status"), std::string::npos) << refused;
  // Monitors never appear as services (they publish nothing).
  EXPECT_NE(monitor({"services", "--wait-s", "5"}).find("2 live services"), std::string::npos);
  EXPECT_EQ(loads.stop(), 0);
  EXPECT_EQ(panels.stop(), 0);
}

}  // namespace
}  // namespace flexmdo
