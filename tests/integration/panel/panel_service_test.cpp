// flexmdo-panel-sizer serve as its own process, with two workers: a batch
// of examples/panels.yaml is sized exactly as in-process, batches spread over
// the workers, a bad batch is answered with an error naming the panel and
// field, and serving goes on; a worker of two threads sizes a request's
// panels at once.
#include "panel_node.hpp"
#include "process.hpp"

#include "flexmdo/dds/request_reply.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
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

// A worker of --threads 2 sizes a request's panels at once (the sum of the
// panels' own solve times exceeds the call's wall time; with one thread it
// cannot), each design the same as a worker of one thread gives, in the
// request's order.
TEST(PanelService, AWorkerOfTwoThreadsSizesARequestsPanelsAtOnce) {
  const char* src = std::getenv("FLEXMDO_SOURCE_DIR");
  panel::PanelBatch batch = panel::read_panels_file(std::string(src ? src : ".") + "/examples/panels.yaml");
  // 15 stiffened panels (1 to 3 ms each): the batch six times, loads scaled.
  panel::PanelBatch big;
  big.options = batch.options;
  for (int copy = 0; copy < 6; ++copy) {
    for (const auto& p : batch.panels) {
      panel::PanelSpec q = p;
      q.id = p.id + "-" + std::to_string(copy);
      for (auto& c : q.load_cases) {
        c.nx_N_per_m *= 1 + 0.3 * copy;
        c.nxy_N_per_m *= 1 + 0.2 * copy;
      }
      big.panels.push_back(q);
      big.concepts.push_back(domain::PanelConcept::Stiffened);
    }
  }
  auto concurrency = [&](int threads, std::vector<PanelDesign>& designs) {
    testing::ChildProcess worker({testing::bin("flexmdo-panel-sizer"), "serve", "--threads", std::to_string(threads)});
    EXPECT_TRUE(worker.wait_for_output("serving as", 20));
    dds::Participant participant;
    dds::StatusTracker tracker(participant);
    PanelClient client(participant, dds::service_topics("panel-sizer"), dds::make_identity("test", "panel_service_test"),
                       tracker);
    EXPECT_TRUE(tracker.wait_for("panel-sizer", 1, 10));
    double most = 0;
    for (int call = 0; call < 3; ++call) {
      const auto t0 = std::chrono::steady_clock::now();
      const PanelBatchReply rep = client.call(panel::to_request(big));
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      EXPECT_EQ(rep.status().code(), REPLY_OK) << rep.status().message();
      double busy = 0;
      for (const auto& d : rep.designs()) busy += d.solve_time_s();
      most = std::max(most, busy / wall);
      designs = rep.designs();
    }
    EXPECT_EQ(worker.stop(), 0);
    return most;
  };
  std::vector<PanelDesign> one, two;
  const double serial = concurrency(1, one);
  const double threaded = concurrency(2, two);
  EXPECT_LE(serial, 1.0) << "one thread: the panels' solve times add up to more than the call took";
  EXPECT_GT(threaded, 1.4) << "two threads: the panels were not sized at once";
  ASSERT_EQ(one.size(), big.panels.size());
  ASSERT_EQ(two.size(), big.panels.size());
  int feasible = 0;  // the long keel panels at the higher loads cannot be stiffened: an answer too
  for (std::size_t i = 0; i < big.panels.size(); ++i) {
    EXPECT_EQ(two[i].panel_id(), big.panels[i].id);
    EXPECT_EQ(two[i].design_status(), one[i].design_status()) << big.panels[i].id;
    EXPECT_EQ(two[i].mass_per_length_kg_per_m(), one[i].mass_per_length_kg_per_m()) << big.panels[i].id;
    EXPECT_EQ(two[i].stiffener_spacing_m(), one[i].stiffener_spacing_m()) << big.panels[i].id;
    const auto direct = panel::size_stiffened(big.panels[i], big.options).design;
    EXPECT_EQ(two[i].design_status() == DESIGN_FEASIBLE, direct.status == domain::SizingStatus::Feasible);
    EXPECT_EQ(two[i].mass_per_length_kg_per_m(), direct.mass_per_length_kg_per_m) << big.panels[i].id;
    feasible += two[i].design_status() == DESIGN_FEASIBLE;
  }
}

}  // namespace
}  // namespace flexmdo
