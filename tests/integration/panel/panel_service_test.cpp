// flexmdo-panel-sizer serve as its own process, with two workers: a batch
// of examples/panels.yaml is sized exactly as in-process, batches spread over
// the workers, a bad batch is answered with an error naming the panel and
// field, and serving goes on.
#include "panel_node.hpp"
#include "process.hpp"

#include "flexmdo/dds/request_reply.hpp"

#include <gtest/gtest.h>

#include <map>

namespace flexmdo {
namespace {

using PanelClient = dds::RequestClient<PanelBatchRequestPubSubType, PanelBatchReplyPubSubType>;

TEST(PanelService, SizesBatchesOverTwoWorkersAndSurvivesBadOnes) {
  testing::ChildProcess a({testing::bin("flexmdo-panel-sizer"), "serve"});
  testing::ChildProcess b({testing::bin("flexmdo-panel-sizer"), "serve"});
  ASSERT_TRUE(a.wait_for_output("serving as", 20) && b.wait_for_output("serving as", 20));
  const char* src = std::getenv("FLEXMDO_SOURCE_DIR");
  const panel::PanelBatch batch = panel::read_panels_file(std::string(src ? src : ".") + "/examples/panels.yaml");
  dds::Participant participant;
  dds::StatusTracker tracker(participant);
  PanelClient client(participant, dds::service_topics("panel-sizer"), dds::make_identity("test", "panel_service_test"),
                     tracker);
  ASSERT_TRUE(tracker.wait_for("panel-sizer", 2, 10));
  std::vector<std::future<PanelBatchReply>> futures;
  for (int i = 0; i < 6; ++i) futures.push_back(client.call_async(panel::to_request(batch)));
  ASSERT_EQ(batch.panels.size(), 5u);
  std::map<std::string, int> workers;
  const auto expected = panel::size_sandwich(batch.panels[2], batch.options);
  for (auto& f : futures) {
    const PanelBatchReply rep = f.get();
    ASSERT_EQ(rep.status().code(), REPLY_OK) << rep.status().message();
    ASSERT_EQ(rep.designs().size(), batch.panels.size());
    EXPECT_EQ(rep.designs()[2].panel_id(), "P7-keel");
    EXPECT_EQ(rep.designs()[2].design_status(), DESIGN_FEASIBLE);
    EXPECT_DOUBLE_EQ(rep.designs()[2].mass_per_length_kg_per_m(), expected.mass_per_length_kg_per_m);
    EXPECT_GT(rep.designs()[2].solve_time_s(), 0.0);
    workers[rep.header().sender_instance()]++;
  }
  EXPECT_EQ(workers.size(), 2u);

  PanelBatchRequest bad = panel::to_request(batch);
  bad.panels()[1].load_cases()[0].nxy_N_per_m(std::nan(""));
  const PanelBatchReply error = client.call(bad);
  EXPECT_EQ(error.status().code(), REPLY_INVALID_REQUEST);
  EXPECT_NE(error.status().message().find("panels[1]: panel 'P4-side' load_cases[0] '1g': nxy_N_per_m = NaN"),
            std::string::npos) << error.status().message();
  PanelBatchRequest stiffened = panel::to_request(batch);
  stiffened.panels()[0].concept(CONCEPT_FOAM_FILLED_STIFFENED);
  const PanelBatchReply s = client.call(stiffened);
  ASSERT_EQ(s.status().code(), REPLY_OK) << s.status().message();
  EXPECT_EQ(s.designs()[0].concept(), CONCEPT_FOAM_FILLED_STIFFENED);
  EXPECT_EQ(s.designs()[0].design_status(), DESIGN_FEASIBLE) << s.designs()[0].message();
  EXPECT_GT(s.designs()[0].stiffener_spacing_m(), 0.0);
  PanelBatchRequest bad_concept = panel::to_request(batch);
  bad_concept.panels()[0].concept(static_cast<PanelConcept>(7));
  EXPECT_EQ(client.call(bad_concept).status().code(), REPLY_INVALID_REQUEST);
  EXPECT_EQ(client.call(panel::to_request(batch)).status().code(), REPLY_OK);
  EXPECT_EQ(a.stop(), 0);
  EXPECT_EQ(b.stop(), 0);
}

}  // namespace
}  // namespace flexmdo
