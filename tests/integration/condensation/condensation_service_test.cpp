// flexmdo-condensation serve as its own process: the reply equals the
// in-process condensation exactly, carries labelled matrices that pass the
// checks, bad requests are answered naming the section and panel and the
// service goes on; then flexmdo-condensation-beam serves the same request in
// its place with nothing else changed, names itself, and agrees with the
// shell model.
#include "condensation_node.hpp"
#include "process.hpp"

#include "flexmdo/dds/request_reply.hpp"

#include <gtest/gtest.h>

namespace flexmdo {
namespace {

using Client = dds::RequestClient<CondensationRequestPubSubType, CondensationReplyPubSubType>;

EquivalentPanel panel(double skin_e, int index) {
  EquivalentPanel e;
  e.panel_id("P" + std::to_string(index));
  e.skin_thickness_m(0.5e-3);
  e.core_thickness_m(12e-3);
  e.skin_e1_Pa(skin_e);
  e.skin_e2_Pa(0.8 * skin_e);
  e.skin_g12_Pa(4e9);
  e.skin_nu12(0.05);
  e.skin_density_kg_per_m3(1561);
  e.core_e1_Pa(75e6);
  e.core_e2_Pa(75e6);
  e.core_g12_Pa(24e6);
  e.core_g13_Pa(24e6);
  e.core_g23_Pa(24e6);
  e.core_nu12(0.3);
  e.core_density_kg_per_m3(52);
  e.mass_per_area_kg_per_m2(2 * 0.5e-3 * 1561 + 12e-3 * 52);
  return e;
}

CondensationRequest request() {
  CondensationRequest r;
  auto& g = r.geometry();
  g.length_m(7.1);
  g.panel_count(12);
  g.profile_station_m({0, 7.1});
  g.half_width_m({0.8, 0.8});
  g.half_height_m({0.8, 0.8});
  for (int i = 0; i <= 10; ++i) r.master_station_m().push_back(0.71 * i);
  for (double start : {0.0, 3.0}) {
    SectionPanels s;
    s.start_station_m(start);
    s.frame_pitch_m(start == 0 ? 3.0 : 4.1);
    s.frame_mass_kg(0.8);
    for (int p = 0; p < 12; ++p) s.panels().push_back(panel(start == 0 ? 45e9 : 40e9, p + 1));
    r.sections().push_back(s);
  }
  r.elements_across_panel(2);
  r.max_element_length_m(0.15);
  return r;
}

TEST(CondensationService, ServesCheckedMatricesAndCanBeSwappedForTheBeamImplementation) {
  dds::Participant participant;
  dds::StatusTracker tracker(participant);
  Client client(participant, dds::service_topics("condensation"), dds::make_identity("test", "condensation_service_test"),
                tracker);
  const CondensationRequest req = request();
  CondensationReply local;
  condensation::condense(req, condensation::Implementation::Shell, local);
  CondensationReply shell;
  {
    testing::ChildProcess service({testing::bin("flexmdo-condensation"), "serve"});
    ASSERT_TRUE(service.wait_for_output("serving as", 20));
    shell = client.call(req);
    ASSERT_EQ(shell.status().code(), REPLY_OK) << shell.status().message();
    EXPECT_EQ(shell.matrices().implementation(), "flexmdo-condensation");
    EXPECT_EQ(shell.matrices().dof_count(), 50u);
    EXPECT_TRUE(shell.checks_passed()) << shell.checks_report();
    EXPECT_EQ(shell.matrices().stiffness_si(), local.matrices().stiffness_si());
    EXPECT_EQ(shell.matrices().mass_si(), local.matrices().mass_si());
    EXPECT_EQ(shell.matrices().dof_labels()[0].station_id(), 1);
    EXPECT_EQ(shell.matrices().dof_labels()[0].kind(), DOF_TRANSLATION_Y);
    EXPECT_EQ(shell.matrices().dof_labels()[49].station_id(), 10);
    EXPECT_EQ(shell.matrices().dof_labels()[49].kind(), DOF_ROTATION_Z);
    // Bad input is named and the service goes on.
    CondensationRequest bad = req;
    bad.sections()[1].panels()[2].skin_e1_Pa(-1);
    const auto e1 = client.call(bad);
    EXPECT_EQ(e1.status().code(), REPLY_INVALID_REQUEST);
    EXPECT_NE(e1.status().message().find("section 2 panel 3 'P3': skin_e1_Pa = -1"), std::string::npos)
        << e1.status().message();
    bad = req;
    bad.master_station_m().pop_back();
    const auto e2 = client.call(bad);
    EXPECT_EQ(e2.status().code(), REPLY_INVALID_REQUEST);
    EXPECT_NE(e2.status().message().find("master stations must run from 0"), std::string::npos) << e2.status().message();
    EXPECT_EQ(client.call(req).status().code(), REPLY_OK);
    EXPECT_EQ(service.stop(), 0);
  }
  // The alternate implementation in its place, nothing else changed.
  testing::ChildProcess beam({testing::bin("flexmdo-condensation-beam"), "serve"});
  ASSERT_TRUE(beam.wait_for_output("serving as", 20));
  dds::CallOptions call;
  call.discovery_timeout_s = 20;
  const CondensationReply b = client.call(req, call);
  ASSERT_EQ(b.status().code(), REPLY_OK) << b.status().message();
  EXPECT_EQ(b.matrices().implementation(), "flexmdo-condensation-beam");
  ASSERT_EQ(b.matrices().dof_count(), 50u);
  EXPECT_TRUE(b.checks_passed()) << b.checks_report();
  for (std::size_t i = 0; i < 50; ++i) {
    const double ks = shell.matrices().stiffness_si()[i * 50 + i], kb = b.matrices().stiffness_si()[i * 50 + i];
    EXPECT_NEAR(kb, ks, 0.06 * ks) << "diagonal " << i;
  }
  EXPECT_NEAR(b.frequencies_hz()[0], shell.frequencies_hz()[0], 0.05 * shell.frequencies_hz()[0]);
  EXPECT_NEAR(b.structural_mass_kg(), shell.structural_mass_kg(), 1e-6 * shell.structural_mass_kg());
  EXPECT_EQ(beam.stop(), 0);
}

}  // namespace
}  // namespace flexmdo
