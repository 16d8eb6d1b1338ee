// The disciplines' request translators (section.idl, condensation.idl):
// every member a distinct value, checked by name after the round trip, so
// a swap of two members in both directions fails.
#include "flexmdo/translate/condensation.hpp"
#include "flexmdo/translate/section.hpp"
#include "flexmdo/util/errors.hpp"

#include <gtest/gtest.h>

namespace flexmdo {
namespace {

section::SectionJob distinct_job() {
  section::SectionJob j;
  j.outline = {7.1, 12, {0, 2.5, 7.5}, {0.81, 0.72, 0.33}, {0.91, 0.76, 0.36}};
  j.loads.source = "test";
  j.loads.station_m = {0, 7.1};
  j.loads.cases = {{"1g", {{1, 2, 3, 4, 5, 6}, {7, 8, 9, 10, 11, 12}}},
                   {"max My", {{13, 14, 15, 16, 17, 18}, {19, 20, 21, 22, 23, 24}}}};
  auto& o = j.options;
  o.concept = domain::PanelConcept::Stiffened;
  o.min_frame_pitch_m = 0.11;
  o.max_frame_pitch_m = 0.77;
  o.frame.model = section::FrameModel::Shanley;
  o.frame.fixed_mass_kg = 1.3;
  o.frame.shanley_coefficient = 1.0 / 15000;
  o.frame.depth_m = 0.071;
  o.frame.web_thickness_m = 1.7e-3;
  o.frame.modulus_Pa = 46e9;
  o.frame.density_kg_per_m3 = 1562;
  o.ply = {"ply-A", 101e9, 102e9, 5e9, 0.04, 1501, 2.1e-4, 6e8, 5e8, 4e8, 3e8, 9e7};
  o.core = {"core-B", 91e6, 35e6, 71, 1.2e6, 0.9e6};
  o.scan_points = 7;
  o.refine_evaluations = 8;
  o.pitch_tolerance_m = 3e-3;
  o.tie_tolerance = 2e-3;
  o.max_stiffness_iterations = 5;
  o.stiffness_tolerance = 0.04;
  o.preferred_frame_pitch_m = {0.31, 0.42};
  o.preferred_pitch_tolerance = 4e-3;
  o.keep_preferred_layout = true;
  j.safety_factor = 1.6;
  return j;
}

TEST(TranslateRequests, SectionRequestCarriesEveryMember) {
  const section::SectionJob a = distinct_job();
  const flexmdo::SectionRequest x = translate::to_idl(a);
  EXPECT_EQ(x.concept(), flexmdo::CONCEPT_FOAM_FILLED_STIFFENED);
  EXPECT_EQ(x.frame_model(), flexmdo::FRAME_SHANLEY);
  EXPECT_EQ(x.min_frame_pitch_m(), 0.11);
  EXPECT_EQ(x.max_frame_pitch_m(), 0.77);
  EXPECT_EQ(x.frame_mass_kg(), 1.3);
  EXPECT_EQ(x.frame_depth_m(), 0.071);
  EXPECT_EQ(x.frame_web_thickness_m(), 1.7e-3);
  EXPECT_EQ(x.frame_modulus_Pa(), 46e9);
  EXPECT_EQ(x.frame_density_kg_per_m3(), 1562);
  EXPECT_EQ(x.scan_points(), 7);
  EXPECT_EQ(x.refine_evaluations(), 8);
  EXPECT_EQ(x.safety_factor(), 1.6);
  ASSERT_EQ(x.load_cases().size(), 4u);  // 2 cases x 2 stations
  const section::SectionJob b = translate::from_idl(x);
  EXPECT_EQ(b.outline.length_m, a.outline.length_m);
  EXPECT_EQ(b.outline.panel_count, a.outline.panel_count);
  EXPECT_EQ(b.outline.profile_station_m, a.outline.profile_station_m);
  EXPECT_EQ(b.outline.half_width_m, a.outline.half_width_m);
  EXPECT_EQ(b.outline.half_height_m, a.outline.half_height_m);
  ASSERT_EQ(b.loads.station_m, a.loads.station_m);
  ASSERT_EQ(b.loads.cases.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(b.loads.cases[c].name, a.loads.cases[c].name);
    for (std::size_t s = 0; s < 2; ++s) {
      for (int q = 0; q < 6; ++q) {
        const auto k = static_cast<domain::LoadComponent>(q);
        EXPECT_EQ(b.loads.cases[c].at_station[s][k], a.loads.cases[c].at_station[s][k]) << c << " " << s << " " << q;
      }
    }
  }
  const auto& o = b.options;
  const auto& p = a.options;
  EXPECT_EQ(o.concept, p.concept);
  EXPECT_EQ(o.min_frame_pitch_m, p.min_frame_pitch_m);
  EXPECT_EQ(o.max_frame_pitch_m, p.max_frame_pitch_m);
  EXPECT_EQ(o.frame.model, p.frame.model);
  EXPECT_EQ(o.frame.fixed_mass_kg, p.frame.fixed_mass_kg);
  EXPECT_EQ(o.frame.shanley_coefficient, p.frame.shanley_coefficient);
  EXPECT_EQ(o.frame.depth_m, p.frame.depth_m);
  EXPECT_EQ(o.frame.web_thickness_m, p.frame.web_thickness_m);
  EXPECT_EQ(o.frame.modulus_Pa, p.frame.modulus_Pa);
  EXPECT_EQ(o.frame.density_kg_per_m3, p.frame.density_kg_per_m3);
  EXPECT_EQ(o.ply.e1_Pa, p.ply.e1_Pa);
  EXPECT_EQ(o.ply.s12_Pa, p.ply.s12_Pa);
  EXPECT_EQ(o.core.g_Pa, p.core.g_Pa);
  EXPECT_EQ(o.core.shear_strength_Pa, p.core.shear_strength_Pa);
  EXPECT_EQ(o.scan_points, p.scan_points);
  EXPECT_EQ(o.refine_evaluations, p.refine_evaluations);
  EXPECT_EQ(o.pitch_tolerance_m, p.pitch_tolerance_m);
  EXPECT_EQ(o.tie_tolerance, p.tie_tolerance);
  EXPECT_EQ(o.max_stiffness_iterations, p.max_stiffness_iterations);
  EXPECT_EQ(o.stiffness_tolerance, p.stiffness_tolerance);
  EXPECT_EQ(o.preferred_frame_pitch_m, p.preferred_frame_pitch_m);
  EXPECT_EQ(o.preferred_pitch_tolerance, p.preferred_pitch_tolerance);
  EXPECT_EQ(o.keep_preferred_layout, p.keep_preferred_layout);
  EXPECT_EQ(b.safety_factor, a.safety_factor);
}

TEST(TranslateRequests, ABadSectionRequestMemberIsNamed) {
  flexmdo::SectionRequest x = translate::to_idl(distinct_job());
  x.frame_model(static_cast<flexmdo::FrameModel>(3));
  try {
    translate::from_idl(x);
    FAIL() << "accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("frame_model = 3"), std::string::npos) << e.what();
  }
}

TEST(TranslateRequests, CondensationRequestBecomesItsShellModel) {
  flexmdo::CondensationRequest r;
  const domain::FuselageOutline outline{7.1, 12, {0, 7.1}, {0.8, 0.35}, {0.9, 0.4}};
  r.geometry(translate::to_idl(outline, 14.0));
  r.master_station_m({0, 3.0, 7.1});
  r.elements_across_panel(3);
  r.max_element_length_m(0.13);
  flexmdo::SectionPanels s;
  s.start_station_m(0);
  s.frame_pitch_m(7.1);
  s.frame_mass_kg(2.5);
  domain::EquivalentPanel e{1e-3, 9e-3, 60e9, 50e9, 4e9, 0.05, 1500, 80e6, 70e6, 30e6, 0.2, 75, 31e6, 4.3};
  for (int k = 0; k < 12; ++k) {
    e.core_thickness_m = (9 + k) * 1e-3;  // one panel from another
    s.panels().push_back(translate::to_idl(e, "P" + std::to_string(k + 1)));
  }
  r.sections().push_back(s);
  const condensation::ShellModelSpec spec = translate::from_idl(r);
  EXPECT_EQ(spec.outline.length_m, 7.1);
  EXPECT_EQ(spec.outline.half_width_m, outline.half_width_m);
  EXPECT_EQ(spec.outline.half_height_m, outline.half_height_m);
  EXPECT_EQ(spec.master_station_m, r.master_station_m());
  EXPECT_EQ(spec.elements_per_panel, 3);
  EXPECT_EQ(spec.max_element_length_m, 0.13);
  ASSERT_EQ(spec.sections.size(), 1u);
  EXPECT_EQ(spec.sections[0].start_m, 0);
  EXPECT_EQ(spec.sections[0].end_m, 7.1);
  EXPECT_EQ(spec.sections[0].frame_mass_kg, 2.5);
  ASSERT_EQ(spec.sections[0].panels.size(), 12u);
  // Panel 12's A and D are those of its own equivalent (not another panel's).
  e.core_thickness_m = 20e-3;
  const auto& p = spec.sections[0].panels[11];
  EXPECT_TRUE(p.a.isApprox(domain::membrane_stiffness(e), 1e-14));
  EXPECT_TRUE(p.d.isApprox(domain::bending_stiffness(e), 1e-14));
  const double d = e.core_thickness_m + e.skin_thickness_m;
  EXPECT_DOUBLE_EQ(p.transverse_shear_N_per_m, e.core_transverse_shear_Pa * d * d / e.core_thickness_m);
  EXPECT_EQ(p.mass_per_area_kg_per_m2, 4.3);
}

}  // namespace
}  // namespace flexmdo
