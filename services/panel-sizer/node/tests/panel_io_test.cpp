// The panel translators field by field: every member gets a value of its
// own (1, 2, 3, ...), so a swap of two members, in one direction or in
// both, changes a compared value and fails (issue 13: the earlier
// round-trip test compared derived matrices only).
#include "panel_io.hpp"

#include <gtest/gtest.h>

namespace flexmdo::panel {
namespace {

PanelSpec distinct_spec() {
  PanelSpec p;
  p.id = "P-distinct";
  p.width_m = 1.5;
  p.frame_pitch_m = 2.5;
  p.load_cases = {{"case-a", 101.0, 102.0, 103.0}, {"case-b", 201.0, 202.0, 203.0}};
  p.ply = {"ply-x", 1e9, 2e9, 3e9, 0.31, 1501.0, 1.1e-4, 4e8, 5e8, 6e7, 7e7, 8e7};
  p.core = {"core-y", 9e7, 1.1e7, 71.0, 1.2e6, 1.3e6};
  return p;
}

TEST(PanelTranslator, SpecTravelsFieldByField) {
  const PanelSpec a = distinct_spec();
  for (Concept concept : {Concept::Sandwich, Concept::Stiffened}) {
    const flexmdo::PanelSpec x = to_idl(a, concept);
    EXPECT_EQ(x.concept(), concept == Concept::Stiffened ? flexmdo::CONCEPT_FOAM_FILLED_STIFFENED
                                                         : flexmdo::CONCEPT_FOAM_FILLED_SANDWICH);
    const PanelSpec b = from_idl(x);
    EXPECT_EQ(b.id, a.id);
    EXPECT_EQ(b.width_m, a.width_m);
    EXPECT_EQ(b.frame_pitch_m, a.frame_pitch_m);
    ASSERT_EQ(b.load_cases.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_EQ(b.load_cases[k].name, a.load_cases[k].name);
      EXPECT_EQ(b.load_cases[k].nx_N_per_m, a.load_cases[k].nx_N_per_m);
      EXPECT_EQ(b.load_cases[k].ny_N_per_m, a.load_cases[k].ny_N_per_m);
      EXPECT_EQ(b.load_cases[k].nxy_N_per_m, a.load_cases[k].nxy_N_per_m);
    }
    EXPECT_EQ(b.ply.name, a.ply.name);
    EXPECT_EQ(b.ply.e1_Pa, a.ply.e1_Pa);
    EXPECT_EQ(b.ply.e2_Pa, a.ply.e2_Pa);
    EXPECT_EQ(b.ply.g12_Pa, a.ply.g12_Pa);
    EXPECT_EQ(b.ply.nu12, a.ply.nu12);
    EXPECT_EQ(b.ply.density_kg_per_m3, a.ply.density_kg_per_m3);
    EXPECT_EQ(b.ply.ply_thickness_m, a.ply.ply_thickness_m);
    EXPECT_EQ(b.ply.xt_Pa, a.ply.xt_Pa);
    EXPECT_EQ(b.ply.xc_Pa, a.ply.xc_Pa);
    EXPECT_EQ(b.ply.yt_Pa, a.ply.yt_Pa);
    EXPECT_EQ(b.ply.yc_Pa, a.ply.yc_Pa);
    EXPECT_EQ(b.ply.s12_Pa, a.ply.s12_Pa);
    EXPECT_EQ(b.core.name, a.core.name);
    EXPECT_EQ(b.core.e_Pa, a.core.e_Pa);
    EXPECT_EQ(b.core.g_Pa, a.core.g_Pa);
    EXPECT_EQ(b.core.density_kg_per_m3, a.core.density_kg_per_m3);
    EXPECT_EQ(b.core.compressive_strength_Pa, a.core.compressive_strength_Pa);
    EXPECT_EQ(b.core.shear_strength_Pa, a.core.shear_strength_Pa);
  }
}

TEST(PanelTranslator, SandwichDesignAndItsEquivalentPanelTravelFieldByField) {
  PanelDesign a;
  a.id = "P-design";
  a.status = SizingStatus::Feasible;
  a.message = "a message";
  a.facing_layup_deg = {0, 45, -45, 90};
  a.facing_thickness_m = 4.4e-4;
  a.height_m = 0.0123;
  a.mass_per_area_kg_per_m2 = 3.21;
  a.mass_per_length_kg_per_m = 4.32;
  a.reserve_factors = {{"tsai_hill", 1.7, "case-a"}, {"panel_buckling", 1.0005, "case-b"}};
  a.evaluations = 77;
  auto& e = a.equivalent;
  e.skin_thickness_m = 1e-3;
  e.core_thickness_m = 2e-3;
  e.skin_e1_Pa = 3e10;
  e.skin_e2_Pa = 4e10;
  e.skin_g12_Pa = 5e9;
  e.skin_nu12 = 0.26;
  e.skin_density_kg_per_m3 = 1507;
  e.core_e1_Pa = 8e7;
  e.core_e2_Pa = 9e7;
  e.core_g12_Pa = 1.1e7;
  e.core_nu12 = 0.12;
  e.core_density_kg_per_m3 = 73;
  e.core_transverse_shear_Pa = 1.4e7;
  e.mass_per_area_kg_per_m2 = 3.33;
  const PanelDesign b = from_idl(to_idl(a));
  EXPECT_EQ(b.id, a.id);
  EXPECT_EQ(b.status, a.status);
  EXPECT_EQ(b.message, a.message);
  EXPECT_EQ(b.facing_layup_deg, a.facing_layup_deg);
  EXPECT_EQ(b.facing_thickness_m, a.facing_thickness_m);
  EXPECT_EQ(b.height_m, a.height_m);
  EXPECT_EQ(b.mass_per_area_kg_per_m2, a.mass_per_area_kg_per_m2);
  EXPECT_EQ(b.mass_per_length_kg_per_m, a.mass_per_length_kg_per_m);
  ASSERT_EQ(b.reserve_factors.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(b.reserve_factors[k].constraint, a.reserve_factors[k].constraint);
    EXPECT_EQ(b.reserve_factors[k].value, a.reserve_factors[k].value);
    EXPECT_EQ(b.reserve_factors[k].load_case, a.reserve_factors[k].load_case);
  }
  EXPECT_EQ(b.limiting, "panel_buckling");  // the smallest reserve factor's constraint
  EXPECT_EQ(b.evaluations, a.evaluations);
  const auto& f = b.equivalent;
  EXPECT_EQ(f.skin_thickness_m, e.skin_thickness_m);
  EXPECT_EQ(f.core_thickness_m, e.core_thickness_m);
  EXPECT_EQ(f.skin_e1_Pa, e.skin_e1_Pa);
  EXPECT_EQ(f.skin_e2_Pa, e.skin_e2_Pa);
  EXPECT_EQ(f.skin_g12_Pa, e.skin_g12_Pa);
  EXPECT_EQ(f.skin_nu12, e.skin_nu12);
  EXPECT_EQ(f.skin_density_kg_per_m3, e.skin_density_kg_per_m3);
  EXPECT_EQ(f.core_e1_Pa, e.core_e1_Pa);
  EXPECT_EQ(f.core_e2_Pa, e.core_e2_Pa);
  EXPECT_EQ(f.core_g12_Pa, e.core_g12_Pa);
  EXPECT_EQ(f.core_nu12, e.core_nu12);
  EXPECT_EQ(f.core_density_kg_per_m3, e.core_density_kg_per_m3);
  EXPECT_EQ(f.core_transverse_shear_Pa, e.core_transverse_shear_Pa);
  EXPECT_EQ(f.mass_per_area_kg_per_m2, e.mass_per_area_kg_per_m2);
  // The design's own core thickness is the equivalent panel's (the IDL keeps one).
  EXPECT_EQ(to_idl(a).equivalent().core_thickness_m(), e.core_thickness_m);
}

}  // namespace
}  // namespace flexmdo::panel
