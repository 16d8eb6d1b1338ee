// flexmdo-loads serve as its own process over loopback DDS: a request with
// the example aircraft is answered with its load set, the same load set is on
// the live topic for a monitor that joins afterwards, and a bad request is
// answered with an error naming the member while serving goes on.
#include "loads_node.hpp"
#include "flexmdo/translate/loads.hpp"
#include "process.hpp"

#include "flexmdo/dds/request_reply.hpp"
#include "flexmdo/dds/topics.hpp"
#include "flexmdo/loads/case_file.hpp"

#include <gtest/gtest.h>

namespace flexmdo {
namespace {

using LoadsClient = dds::RequestClient<LoadsRequestPubSubType, LoadsReplyPubSubType>;

loads::Aircraft small_example() {
  const char* src = std::getenv("FLEXMDO_SOURCE_DIR");
  loads::Aircraft a = loads::read_case_file(std::string(src != nullptr ? src : ".") + "/examples/bizjet.yaml");
  a.gust.gradients_m = {30, 90};
  a.options.time_span_s = 3;
  return a;
}

TEST(LoadsService, AnswersPublishesAndSurvivesBadRequests) {
  testing::ChildProcess service({testing::bin("flexmdo-loads"), "serve"});
  ASSERT_TRUE(service.wait_for_output("serving as", 20)) << service.output();
  dds::Participant participant;
  dds::StatusTracker tracker(participant);
  LoadsClient client(participant, dds::service_topics("loads"), dds::make_identity("test", "loads_service_test"),
                     tracker);
  dds::CallOptions call;
  call.timeout_s = 120;
  const loads::Aircraft aircraft = small_example();
  LoadsRequest req = translate::to_idl(aircraft);
  req.header().study_id("study-7");
  req.header().outer_iteration(2);
  const LoadsReply rep = client.call(req, call);
  ASSERT_EQ(rep.status().code(), REPLY_OK) << rep.status().message();
  const LoadSet& set = rep.load_set();
  EXPECT_EQ(set.study_id(), "study-7");
  EXPECT_EQ(set.outer_iteration(), 2);
  EXPECT_TRUE(set.stable());
  ASSERT_EQ(set.components().size(), 7u);
  // The same numbers as the in-process analysis.
  const loads::AnalysisResult local = loads::analyze(aircraft);
  const LoadSet expected = translate::to_idl(aircraft, local, "study-7", 2);
  const auto& aft = set.components()[1];
  EXPECT_EQ(aft.beam_name(), "aft_fuselage");
  EXPECT_NEAR(aft.static_loads()[0].bending_moment_y_N_m(),
              expected.components()[1].static_loads()[0].bending_moment_y_N_m(), 1e-6);
  EXPECT_EQ(aft.envelope().size(), expected.components()[1].envelope().size());

  // A monitor that joins now still gets the load set (durable topic).
  dds::Reader<LoadSetPubSubType> monitor(participant, dds::kLoadSetTopic, dds::profile::kStateReader);
  auto live = monitor.take_data(10);
  ASSERT_TRUE(live.has_value());
  EXPECT_EQ(live->study_id(), "study-7");
  EXPECT_EQ(live->components()[1].static_loads()[0].bending_moment_y_N_m(),
            aft.static_loads()[0].bending_moment_y_N_m());

  LoadsRequest bad = req;
  bad.beams()[4].strips()[1].lift_slope_per_rad(std::nan(""));
  const LoadsReply error = client.call(bad, call);
  EXPECT_EQ(error.status().code(), REPLY_INVALID_REQUEST);
  EXPECT_NE(error.status().message().find("strips[1]: lift_slope_per_rad = NaN is not a finite number"),
            std::string::npos) << error.status().message();
  const LoadsReply again = client.call(req, call);
  EXPECT_EQ(again.status().code(), REPLY_OK);

  // A Nastran aircraft travels as its deck: the service's loads are the
  // in-process analysis's; a deck with a bad card is refused naming it.
  const char* src = std::getenv("FLEXMDO_SOURCE_DIR");
  loads::Aircraft deck = loads::read_case_file(std::string(src != nullptr ? src : ".") + "/examples/stick-aircraft.yaml");
  deck.gust.gradients_m = {30};
  deck.options.time_span_s = 2;
  const LoadsReply nastran = client.call(translate::to_idl(deck), call);
  ASSERT_EQ(nastran.status().code(), REPLY_OK) << nastran.status().message();
  const LoadSet here = translate::to_idl(deck, loads::analyze(deck), "", 0);
  EXPECT_NEAR(nastran.load_set().components()[2].static_loads()[0].bending_moment_y_N_m(),
              here.components()[2].static_loads()[0].bending_moment_y_N_m(), 1e-6);
  LoadsRequest broken = translate::to_idl(deck);
  std::string text = broken.nastran_bulk_data();
  text.insert(text.rfind("ENDDATA"), "CBAR,9999,77,1,101,0.,1.,0.\n");  // before ENDDATA, or it is not read
  broken.nastran_bulk_data(text);
  const LoadsReply refused = client.call(broken, call);
  EXPECT_EQ(refused.status().code(), REPLY_INVALID_REQUEST);
  EXPECT_NE(refused.status().message().find("CBAR 9999: PID = 77 has no PBAR"), std::string::npos)
      << refused.status().message();
  EXPECT_TRUE(service.running());
  EXPECT_EQ(service.stop(), 0);
}

}  // namespace
}  // namespace flexmdo
