// One to_idl / from_idl per IDL type (flexmdo::translate). Every field gets
// a distinct value; each IDL field is checked by its own name against the
// domain field it must carry (so a swap of two fields in both directions
// fails), and the round trip must give back every value.
#include "flexmdo/translate/idl.hpp"
#include "flexmdo/util/errors.hpp"

#include <gtest/gtest.h>

namespace flexmdo {
namespace {

using namespace translate;

domain::PlyMaterial distinct_ply() { return {"ply-A", 101, 102, 103, 0.104, 105, 106, 107, 108, 109, 110, 111}; }
domain::CoreMaterial distinct_core() { return {"core-B", 201, 202, 203, 204, 205}; }
domain::EquivalentPanel distinct_equivalent() {
  return {301, 302, 303, 304, 305, 0.306, 307, 308, 309, 310, 0.311, 312, 313, 314};
}

TEST(Translate, PlyMaterialCarriesEveryFieldByName) {
  const auto a = distinct_ply();
  const flexmdo::PlyMaterial x = to_idl(a);
  EXPECT_EQ(x.material_name(), "ply-A");
  EXPECT_EQ(x.e11_Pa(), 101);
  EXPECT_EQ(x.e22_Pa(), 102);
  EXPECT_EQ(x.g12_Pa(), 103);
  EXPECT_EQ(x.nu12(), 0.104);
  EXPECT_EQ(x.density_kg_per_m3(), 105);
  EXPECT_EQ(x.ply_thickness_m(), 106);
  EXPECT_EQ(x.tensile_strength_1_Pa(), 107);
  EXPECT_EQ(x.compressive_strength_1_Pa(), 108);
  EXPECT_EQ(x.tensile_strength_2_Pa(), 109);
  EXPECT_EQ(x.compressive_strength_2_Pa(), 110);
  EXPECT_EQ(x.shear_strength_12_Pa(), 111);
  const auto b = from_idl(x);
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.e1_Pa, a.e1_Pa);
  EXPECT_EQ(b.e2_Pa, a.e2_Pa);
  EXPECT_EQ(b.g12_Pa, a.g12_Pa);
  EXPECT_EQ(b.nu12, a.nu12);
  EXPECT_EQ(b.density_kg_per_m3, a.density_kg_per_m3);
  EXPECT_EQ(b.ply_thickness_m, a.ply_thickness_m);
  EXPECT_EQ(b.xt_Pa, a.xt_Pa);
  EXPECT_EQ(b.xc_Pa, a.xc_Pa);
  EXPECT_EQ(b.yt_Pa, a.yt_Pa);
  EXPECT_EQ(b.yc_Pa, a.yc_Pa);
  EXPECT_EQ(b.s12_Pa, a.s12_Pa);
}

TEST(Translate, CoreMaterialCarriesEveryFieldByName) {
  const auto a = distinct_core();
  const flexmdo::CoreMaterial x = to_idl(a);
  EXPECT_EQ(x.material_name(), "core-B");
  EXPECT_EQ(x.e_Pa(), 201);
  EXPECT_EQ(x.g_Pa(), 202);
  EXPECT_EQ(x.density_kg_per_m3(), 203);
  EXPECT_EQ(x.compressive_strength_Pa(), 204);
  EXPECT_EQ(x.shear_strength_Pa(), 205);
  const auto b = from_idl(x);
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.e_Pa, a.e_Pa);
  EXPECT_EQ(b.g_Pa, a.g_Pa);
  EXPECT_EQ(b.density_kg_per_m3, a.density_kg_per_m3);
  EXPECT_EQ(b.compressive_strength_Pa, a.compressive_strength_Pa);
  EXPECT_EQ(b.shear_strength_Pa, a.shear_strength_Pa);
}

TEST(Translate, EquivalentPanelCarriesEveryFieldByName) {
  const auto a = distinct_equivalent();
  const flexmdo::EquivalentPanel q = to_idl(a, "P7");
  EXPECT_EQ(q.panel_id(), "P7");
  EXPECT_EQ(q.skin_thickness_m(), 301);
  EXPECT_EQ(q.core_thickness_m(), 302);
  EXPECT_EQ(q.skin_e1_Pa(), 303);
  EXPECT_EQ(q.skin_e2_Pa(), 304);
  EXPECT_EQ(q.skin_g12_Pa(), 305);
  EXPECT_EQ(q.skin_nu12(), 0.306);
  EXPECT_EQ(q.skin_density_kg_per_m3(), 307);
  EXPECT_EQ(q.core_e1_Pa(), 308);
  EXPECT_EQ(q.core_e2_Pa(), 309);
  EXPECT_EQ(q.core_g12_Pa(), 310);
  EXPECT_EQ(q.core_nu12(), 0.311);
  EXPECT_EQ(q.core_density_kg_per_m3(), 312);
  EXPECT_EQ(q.core_g13_Pa(), 313);
  EXPECT_EQ(q.core_g23_Pa(), 313);
  EXPECT_EQ(q.mass_per_area_kg_per_m2(), 314);
  const auto b = from_idl(q);
  EXPECT_EQ(b.skin_thickness_m, a.skin_thickness_m);
  EXPECT_EQ(b.core_thickness_m, a.core_thickness_m);
  EXPECT_EQ(b.skin_e1_Pa, a.skin_e1_Pa);
  EXPECT_EQ(b.skin_e2_Pa, a.skin_e2_Pa);
  EXPECT_EQ(b.skin_g12_Pa, a.skin_g12_Pa);
  EXPECT_EQ(b.skin_nu12, a.skin_nu12);
  EXPECT_EQ(b.skin_density_kg_per_m3, a.skin_density_kg_per_m3);
  EXPECT_EQ(b.core_e1_Pa, a.core_e1_Pa);
  EXPECT_EQ(b.core_e2_Pa, a.core_e2_Pa);
  EXPECT_EQ(b.core_g12_Pa, a.core_g12_Pa);
  EXPECT_EQ(b.core_nu12, a.core_nu12);
  EXPECT_EQ(b.core_density_kg_per_m3, a.core_density_kg_per_m3);
  EXPECT_EQ(b.core_transverse_shear_Pa, a.core_transverse_shear_Pa);
  EXPECT_EQ(b.mass_per_area_kg_per_m2, a.mass_per_area_kg_per_m2);
}

TEST(Translate, PanelSpecCarriesLoadCasesMaterialsAndConcept) {
  domain::PanelSpec a;
  a.id = "S1-P3";
  a.width_m = 0.41;
  a.frame_pitch_m = 0.52;
  a.load_cases = {{"gust+", 11, 12, 13}, {"gust-", 21, 22, 23}};
  a.ply = distinct_ply();
  a.core = distinct_core();
  const flexmdo::PanelSpec x = to_idl(a, domain::PanelConcept::Stiffened);
  EXPECT_EQ(x.panel_id(), "S1-P3");
  EXPECT_EQ(x.concept(), flexmdo::CONCEPT_FOAM_FILLED_STIFFENED);
  EXPECT_EQ(x.width_m(), 0.41);
  EXPECT_EQ(x.frame_pitch_m(), 0.52);
  ASSERT_EQ(x.load_cases().size(), 2u);
  EXPECT_EQ(x.load_cases()[1].load_case_name(), "gust-");
  EXPECT_EQ(x.load_cases()[1].nx_N_per_m(), 21);
  EXPECT_EQ(x.load_cases()[1].ny_N_per_m(), 22);
  EXPECT_EQ(x.load_cases()[1].nxy_N_per_m(), 23);
  EXPECT_EQ(x.ply().e11_Pa(), 101);
  EXPECT_EQ(x.core().g_Pa(), 202);
  const auto b = from_idl(x);
  EXPECT_EQ(b.id, a.id);
  EXPECT_EQ(b.width_m, a.width_m);
  EXPECT_EQ(b.frame_pitch_m, a.frame_pitch_m);
  ASSERT_EQ(b.load_cases.size(), 2u);
  EXPECT_EQ(b.load_cases[0].name, "gust+");
  EXPECT_EQ(b.load_cases[0].nx_N_per_m, 11);
  EXPECT_EQ(b.load_cases[0].ny_N_per_m, 12);
  EXPECT_EQ(b.load_cases[0].nxy_N_per_m, 13);
  EXPECT_EQ(b.ply.s12_Pa, a.ply.s12_Pa);
  EXPECT_EQ(b.core.shear_strength_Pa, a.core.shear_strength_Pa);
  EXPECT_EQ(from_idl(x.concept()), domain::PanelConcept::Stiffened);
  EXPECT_EQ(from_idl(to_idl(domain::PanelConcept::Sandwich)), domain::PanelConcept::Sandwich);
}

TEST(Translate, SizedPanelsOfBothConceptsRoundTrip) {
  domain::SizedPanel a;
  a.design.id = "P2";
  a.design.status = domain::SizingStatus::Feasible;
  a.design.message = "ok";
  a.design.facing_layup_deg = {45, -45, 0};
  a.design.facing_thickness_m = 0.0011;
  a.design.height_m = 0.0207;
  a.design.mass_per_area_kg_per_m2 = 4.5;
  a.design.mass_per_length_kg_per_m = 1.8;
  a.design.reserve_factors = {{"tsai_hill", 1.7, "gust+"}, {"panel_buckling", 1.0004, "gust-"}};
  a.design.evaluations = 37;
  a.design.equivalent = distinct_equivalent();
  const flexmdo::PanelDesign x = to_idl(a, 0.25e-3);
  EXPECT_EQ(x.concept(), flexmdo::CONCEPT_FOAM_FILLED_SANDWICH);
  EXPECT_EQ(x.design_status(), flexmdo::DESIGN_FEASIBLE);
  EXPECT_EQ(x.mass_per_area_kg_per_m2(), 4.5);
  EXPECT_EQ(x.mass_per_length_kg_per_m(), 1.8);
  EXPECT_EQ(x.height_m(), 0.0207);
  EXPECT_EQ(x.facing_thickness_m(), 0.0011);
  EXPECT_EQ(x.iterations(), 37);
  EXPECT_EQ(x.reserve_factors()[1].constraint_name(), "panel_buckling");
  EXPECT_EQ(x.reserve_factors()[1].driving_load_case(), "gust-");
  EXPECT_TRUE(x.reserve_factors()[1].active());
  EXPECT_FALSE(x.reserve_factors()[0].active());
  EXPECT_EQ(x.equivalent().panel_id(), "P2");
  const auto b = from_idl(x);
  EXPECT_FALSE(b.stiffened);
  EXPECT_EQ(b.design.id, "P2");
  EXPECT_EQ(b.design.message, "ok");
  EXPECT_EQ(b.design.facing_layup_deg, a.design.facing_layup_deg);
  EXPECT_EQ(b.design.mass_per_area_kg_per_m2, 4.5);
  EXPECT_EQ(b.design.mass_per_length_kg_per_m, 1.8);
  EXPECT_EQ(b.design.limiting, "panel_buckling");
  EXPECT_EQ(b.design.reserve_factors[0].value, 1.7);
  EXPECT_DOUBLE_EQ(b.design.core_thickness_m, 0.0207 - 2 * 0.0011);
  EXPECT_EQ(b.design.equivalent.core_density_kg_per_m3, 312);

  a.stiffened = true;
  a.geometry.skin_layup_deg = a.design.facing_layup_deg;
  a.geometry.stiffener_plies = 3;
  a.geometry.spacing_m = 0.09;
  a.geometry.flange_width_m = 0.02;
  a.geometry.web_height_m = 0.0207 - 0.0011 - 3 * 0.25e-3;
  const flexmdo::PanelDesign y = to_idl(a, 3 * 0.25e-3);
  EXPECT_EQ(y.concept(), flexmdo::CONCEPT_FOAM_FILLED_STIFFENED);
  EXPECT_DOUBLE_EQ(y.stiffener_thickness_m(), 0.75e-3);
  EXPECT_EQ(y.stiffener_spacing_m(), 0.09);
  EXPECT_EQ(y.stiffener_width_m(), 0.02);
  EXPECT_EQ(y.stiffener_layup_deg().size(), 3u);
  const auto c = from_idl(y);
  EXPECT_TRUE(c.stiffened);
  EXPECT_EQ(c.geometry.stiffener_plies, 3);
  EXPECT_EQ(c.geometry.spacing_m, 0.09);
  EXPECT_EQ(c.geometry.flange_width_m, 0.02);
  EXPECT_NEAR(c.geometry.web_height_m, a.geometry.web_height_m, 1e-15);
  EXPECT_EQ(c.geometry.skin_layup_deg, a.geometry.skin_layup_deg);
}

TEST(Translate, StructuralMatricesKeepLabelsAndColumnMajorEntries) {
  domain::StructuralMatrices a;
  a.component = "aft_fuselage";
  a.labels = {{1, 0.5, domain::DofKind::TranslationY}, {2, 1.5, domain::DofKind::RotationX}};
  a.stiffness.resize(2, 2);
  a.stiffness << 11, 12, 21, 22;  // (row, column) distinct: a transposition fails
  a.mass.resize(2, 2);
  a.mass << 1, 2, 3, 4;
  a.source = "flexmdo-condensation";
  const flexmdo::StructuralMatrices x = to_idl(a);
  EXPECT_EQ(x.component_name(), "aft_fuselage");
  EXPECT_EQ(x.dof_count(), 2u);
  EXPECT_EQ(x.dof_labels()[1].station_id(), 2);
  EXPECT_EQ(x.dof_labels()[1].station_m(), 1.5);
  EXPECT_EQ(x.dof_labels()[1].kind(), flexmdo::DOF_ROTATION_X);
  EXPECT_EQ(x.stiffness_si()[1], 21);  // entry (1, 0) at [1 + 0 * 2]
  EXPECT_EQ(x.stiffness_si()[2], 12);
  EXPECT_EQ(x.mass_si()[1], 3);
  EXPECT_TRUE(x.root_held());
  EXPECT_EQ(x.implementation(), "flexmdo-condensation");
  const auto b = from_idl(x);
  EXPECT_EQ(b.component, a.component);
  EXPECT_EQ(b.labels[0].station_id, 1);
  EXPECT_EQ(b.labels[0].station_m, 0.5);
  EXPECT_EQ(b.labels[0].kind, domain::DofKind::TranslationY);
  EXPECT_EQ(b.stiffness, a.stiffness);
  EXPECT_EQ(b.mass, a.mass);
  EXPECT_EQ(b.source, a.source);
  for (int k = 0; k < 6; ++k) {
    const auto kind = static_cast<domain::DofKind>(k);
    EXPECT_EQ(from_idl(to_idl(kind)), kind);
  }
  EXPECT_EQ(to_idl(domain::DofKind::TranslationZ), flexmdo::DOF_TRANSLATION_Z);
  EXPECT_EQ(to_idl(domain::DofKind::RotationZ), flexmdo::DOF_ROTATION_Z);
}

TEST(Translate, OutOfRangeWireEnumsAreNamed) {
  try {
    from_idl(static_cast<flexmdo::DofKind>(9), "M.dof_labels[3].kind");
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "M.dof_labels[3].kind = 9 is outside [0, 5]");
  }
  EXPECT_THROW(from_idl(static_cast<flexmdo::PanelConcept>(2)), InvalidInput);
  EXPECT_THROW(from_idl(static_cast<flexmdo::LoadQuantity>(-1)), InvalidInput);
  flexmdo::StructuralMatrices short_sample;
  short_sample.dof_count(2);
  short_sample.stiffness_si({1, 2, 3});
  EXPECT_THROW(from_idl(short_sample), InvalidInput);
}

TEST(Translate, OutlineAndRootLoadsByName) {
  domain::FuselageOutline o{7.1, 12, {0, 2, 7.1}, {0.8, 0.7, 0.3}, {0.9, 0.75, 0.35}};
  const flexmdo::FuselageGeometry g = to_idl(o, 14.2);
  EXPECT_EQ(g.start_station_m(), 14.2);
  EXPECT_EQ(g.length_m(), 7.1);
  EXPECT_EQ(g.panel_count(), 12);
  EXPECT_EQ(g.half_width_m()[1], 0.7);
  EXPECT_EQ(g.half_height_m()[1], 0.75);
  const auto back = from_idl(g);
  EXPECT_EQ(back.profile_station_m, o.profile_station_m);
  EXPECT_EQ(back.half_width_m, o.half_width_m);
  EXPECT_EQ(back.half_height_m, o.half_height_m);

  const domain::InternalLoads l{1, 2, 3, 4, 5, 6};  // Fx Fy Fz Mx My Mz
  const flexmdo::RootLoadCase r = to_idl(l, "1g", 0.25);
  EXPECT_EQ(r.load_case_name(), "1g");
  EXPECT_EQ(r.station_m(), 0.25);
  EXPECT_EQ(r.axial_x_N(), 1);
  EXPECT_EQ(r.shear_y_N(), 2);
  EXPECT_EQ(r.shear_z_N(), 3);
  EXPECT_EQ(r.torsion_x_N_m(), 4);
  EXPECT_EQ(r.bending_moment_y_N_m(), 5);
  EXPECT_EQ(r.bending_moment_z_N_m(), 6);
  const flexmdo::StationLoads s = to_idl(l, 0.5);
  EXPECT_EQ(s.shear_x_N(), 1);
  EXPECT_EQ(s.shear_y_N(), 2);
  EXPECT_EQ(s.shear_z_N(), 3);
  EXPECT_EQ(s.torsion_N_m(), 4);
  EXPECT_EQ(s.bending_moment_y_N_m(), 5);
  EXPECT_EQ(s.bending_moment_z_N_m(), 6);
  for (const domain::InternalLoads& m : {from_idl(r), from_idl(s)}) {
    for (int c = 0; c < 6; ++c) EXPECT_EQ(m[static_cast<domain::LoadComponent>(c)], c + 1.0);
  }
  // The wire's LoadQuantity order differs from the canonical one.
  EXPECT_EQ(to_idl(domain::Mx), flexmdo::LOAD_TORSION);
  EXPECT_EQ(to_idl(domain::My), flexmdo::LOAD_BENDING_Y);
  EXPECT_EQ(from_idl(flexmdo::LOAD_BENDING_Z), domain::Mz);
  for (int c = 0; c < 6; ++c) {
    const auto comp = static_cast<domain::LoadComponent>(c);
    EXPECT_EQ(from_idl(to_idl(comp)), comp);
  }
}

}  // namespace
}  // namespace flexmdo
