// The loads translator: a request built from an aircraft comes back as the
// same aircraft; bad members are named in the error.
#include "loads_node.hpp"
#include "flexmdo/translate/loads.hpp"

#include "flexmdo/loads/case_file.hpp"
#include "flexmdo/util/errors.hpp"

#include <gtest/gtest.h>

namespace flexmdo::loads {
namespace {

Aircraft example(const std::string& name = "bizjet.yaml") {
  const char* src = std::getenv("FLEXMDO_SOURCE_DIR");
  return read_case_file(std::string(src != nullptr ? src : ".") + "/examples/" + name);
}

// A polyline axis travels point by point (its x, y and z all differ, so a
// swap of two coordinates shows), and the model built from it is the same.
TEST(LoadsTranslator, APolylineAxisTravelsPointByPoint) {
  const Aircraft a = example("kinked-wing.yaml");
  const Aircraft b = translate::from_idl(translate::to_idl(a));
  ASSERT_EQ(a.beams.size(), b.beams.size());
  int polylines = 0;
  for (std::size_t k = 0; k < a.beams.size(); ++k) {
    EXPECT_EQ(a.beams[k].reference_axis_m, b.beams[k].reference_axis_m) << a.beams[k].name;
    polylines += a.beams[k].reference_axis_m.empty() ? 0 : 1;
  }
  EXPECT_EQ(polylines, 2);
  const LinearModel ma(a), mb(b);
  EXPECT_DOUBLE_EQ((ma.stiffness() - mb.stiffness()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_DOUBLE_EQ((ma.mass() - mb.mass()).cwiseAbs().maxCoeff(), 0.0);
}

TEST(LoadsTranslator, RequestRoundTripKeepsTheAircraft) {
  const Aircraft a = example();
  const Aircraft b = translate::from_idl(translate::to_idl(a));
  ASSERT_EQ(a.beams.size(), b.beams.size());
  const LinearModel ma(a), mb(b);
  EXPECT_EQ(ma.size(), mb.size());
  EXPECT_DOUBLE_EQ((ma.mass() - mb.mass()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_DOUBLE_EQ((ma.stiffness() - mb.stiffness()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_DOUBLE_EQ((ma.aero_stiffness() - mb.aero_stiffness()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(a.options.elastic_mode_count, b.options.elastic_mode_count);
  EXPECT_EQ(a.gust.gradients_m, b.gust.gradients_m);
}

// Every member of a section, strip, beam, flight and gust its own value, so
// any swap of two same-typed members (the translator fills sections and
// strips positionally) changes a compared value.
TEST(LoadsTranslator, SectionsStripsFlightAndGustTravelFieldByFieldWithDistinctValues) {
  Aircraft a = example();
  Beam& w = a.beams.at(2);
  w.attach_m = Eigen::Vector3d(1.25, 2.5, 3.75);
  w.sweep_rad = 0.11;
  w.dihedral_rad = 0.12;
  w.incidence_rad = 0.013;
  w.downwash_gradient = 0.14;
  Section& sec = w.sections.at(1);
  sec = {sec.station_m, 21.0, 0.022, 0.023, 24.0, 25.0, 26.0, 2.7e7, 2.8e7, 2.9e7, 3.1e7};
  Strip& st = w.strips.at(1);
  st = {st.span_station_m, st.span_width_m, 1.53, 5.04, 0.055, -0.056, 0.0057, 0.38, 0.59};
  a.flight = {171.0, 7201.0, 0.61, 0.33};
  a.gust.design_velocity_eas_m_per_s = 0;
  a.gust.max_landing_mass_kg = 7001;
  a.gust.max_takeoff_mass_kg = 8002;
  a.gust.max_zero_fuel_mass_kg = 6003;
  a.gust.max_operating_altitude_m = 12004;
  a.gust.duration_s = 0;
  a.gust.gradients_m = {11, 22, 33};
  a.gust.up_and_down = false;
  const Aircraft b = translate::from_idl(translate::to_idl(a));
  const Beam& v = b.beams.at(2);
  EXPECT_EQ(v.name, w.name);
  EXPECT_EQ(v.role, w.role);
  EXPECT_EQ(v.attach_m, w.attach_m);
  EXPECT_EQ(v.sweep_rad, w.sweep_rad);
  EXPECT_EQ(v.dihedral_rad, w.dihedral_rad);
  EXPECT_EQ(v.incidence_rad, w.incidence_rad);
  EXPECT_EQ(v.downwash_gradient, w.downwash_gradient);
  const Section& s2 = v.sections.at(1);
  EXPECT_EQ(s2.station_m, sec.station_m);
  EXPECT_EQ(s2.mass_kg, sec.mass_kg);
  EXPECT_EQ(s2.cg_offset_y_m, sec.cg_offset_y_m);
  EXPECT_EQ(s2.cg_offset_z_m, sec.cg_offset_z_m);
  EXPECT_EQ(s2.inertia_xx_kg_m2, sec.inertia_xx_kg_m2);
  EXPECT_EQ(s2.inertia_yy_kg_m2, sec.inertia_yy_kg_m2);
  EXPECT_EQ(s2.inertia_zz_kg_m2, sec.inertia_zz_kg_m2);
  EXPECT_EQ(s2.ei_y_N_m2, sec.ei_y_N_m2);
  EXPECT_EQ(s2.ei_z_N_m2, sec.ei_z_N_m2);
  EXPECT_EQ(s2.ei_normal_N_m2, sec.ei_normal_N_m2);
  EXPECT_EQ(s2.gj_N_m2, sec.gj_N_m2);
  const Strip& t2 = v.strips.at(1);
  EXPECT_EQ(t2.span_station_m, st.span_station_m);
  EXPECT_EQ(t2.span_width_m, st.span_width_m);
  EXPECT_EQ(t2.chord_m, st.chord_m);
  EXPECT_EQ(t2.lift_slope_per_rad, st.lift_slope_per_rad);
  EXPECT_EQ(t2.cl0, st.cl0);
  EXPECT_EQ(t2.cm0, st.cm0);
  EXPECT_EQ(t2.cd0, st.cd0);
  EXPECT_EQ(t2.ref_axis_chord_fraction, st.ref_axis_chord_fraction);
  EXPECT_EQ(t2.control_effectiveness, st.control_effectiveness);
  EXPECT_EQ(b.flight.true_airspeed_m_per_s, a.flight.true_airspeed_m_per_s);
  EXPECT_EQ(b.flight.altitude_m, a.flight.altitude_m);
  EXPECT_EQ(b.flight.air_density_kg_per_m3, a.flight.air_density_kg_per_m3);
  EXPECT_EQ(b.flight.thrust_line_z_m, a.flight.thrust_line_z_m);
  EXPECT_EQ(b.gust.gradients_m, a.gust.gradients_m);
  EXPECT_EQ(b.gust.up_and_down, a.gust.up_and_down);
  EXPECT_EQ(b.gust.max_landing_mass_kg, a.gust.max_landing_mass_kg);
  EXPECT_EQ(b.gust.max_takeoff_mass_kg, a.gust.max_takeoff_mass_kg);
  EXPECT_EQ(b.gust.max_zero_fuel_mass_kg, a.gust.max_zero_fuel_mass_kg);
  EXPECT_EQ(b.gust.max_operating_altitude_m, a.gust.max_operating_altitude_m);
  EXPECT_EQ(b.gust.design_velocity_eas_m_per_s, a.gust.design_velocity_eas_m_per_s);
  EXPECT_EQ(b.gust.duration_s, a.gust.duration_s);
}

TEST(LoadsTranslator, NewOptionsAndMonitoringStationsTravelFieldByField) {
  Aircraft a = example();
  a.options.mode_cutoff_frequency_hz = 37.5;
  a.options.stability_tolerance_per_s = 2.5e-7;
  a.options.fixed_control_loads = true;
  a.options.elastic_mode_count = 0;
  a.monitoring_stations = {{"wing_cut", "right_wing", 1.25, false}, {"aft_cut", "aft_fuselage", 3.5, true}};
  a.aerodynamics = {AeroMethod::VortexLattice, 3, 2, false};
  const Aircraft b = translate::from_idl(translate::to_idl(a));
  EXPECT_EQ(b.aerodynamics.method, AeroMethod::VortexLattice);
  EXPECT_EQ(b.aerodynamics.chordwise_panels, 3);
  EXPECT_EQ(b.aerodynamics.spanwise_panels_per_strip, 2);
  EXPECT_FALSE(b.aerodynamics.carry_through);
  Aircraft lagged = example();
  lagged.aerodynamics.unsteady = true;
  EXPECT_TRUE(translate::from_idl(translate::to_idl(lagged)).aerodynamics.unsteady);
  EXPECT_FALSE(translate::from_idl(translate::to_idl(example())).aerodynamics.unsteady);
  EXPECT_DOUBLE_EQ(b.options.mode_cutoff_frequency_hz, 37.5);
  EXPECT_DOUBLE_EQ(b.options.stability_tolerance_per_s, 2.5e-7);
  EXPECT_TRUE(b.options.fixed_control_loads);
  EXPECT_EQ(b.options.elastic_mode_count, 0);
  ASSERT_EQ(b.monitoring_stations.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(b.monitoring_stations[k].name, a.monitoring_stations[k].name);
    EXPECT_EQ(b.monitoring_stations[k].beam, a.monitoring_stations[k].beam);
    EXPECT_DOUBLE_EQ(b.monitoring_stations[k].station_m, a.monitoring_stations[k].station_m);
    EXPECT_EQ(b.monitoring_stations[k].body_axes, a.monitoring_stations[k].body_axes);
  }
  LoadsRequest r = translate::to_idl(a);
  r.aerodynamics().chordwise_panels(0);
  try {
    translate::from_idl(r);
    FAIL() << "0 chordwise panels were accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("aerodynamics: chordwise_panels = 0 must be a whole number in [1, 50]"),
              std::string::npos) << e.what();
  }
  r = translate::to_idl(a);
  r.monitoring_stations()[1].beam_name("tail_boom");
  try {
    translate::from_idl(r);
    FAIL() << "a monitoring station on an unknown beam was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("monitoring_stations[1] 'aft_cut': beam = 'tail_boom' is not a beam"),
              std::string::npos) << e.what();
  }
}

TEST(LoadsTranslator, TheLoadSetCarriesLoadFactorsAndMonitoringStations) {
  Aircraft a = example();
  a.gust.gradients_m = {30};
  a.options.time_span_s = 1.5;
  a.monitoring_stations = {{"wing_cut", "right_wing", 1.25, false}};
  const AnalysisResult r = analyze(a);
  const LoadSet set = translate::to_idl(a, r, "study", 2);
  ASSERT_EQ(set.gusts().size(), 2u);
  EXPECT_DOUBLE_EQ(set.gusts()[0].load_factor_max(), r.motions[0].load_factor_max);
  EXPECT_DOUBLE_EQ(set.gusts()[1].load_factor_min(), r.motions[1].load_factor_min);
  EXPECT_GT(set.gusts()[0].load_factor_max(), 1.5);
  ASSERT_EQ(set.monitoring().size(), 1u);
  EXPECT_EQ(set.monitoring()[0].name(), "wing_cut");
  EXPECT_DOUBLE_EQ(set.monitoring()[0].static_loads().bending_moment_y_N_m(), r.monitoring[0].static_loads(domain::My));
  EXPECT_EQ(set.monitoring()[0].envelope().size(), 12u);
  EXPECT_EQ(set.aerodynamic_method(), "strip");
}

TEST(LoadsTranslator, BadMembersAreNamed) {
  auto error_of = [](const LoadsRequest& r) {
    try {
      translate::from_idl(r);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  LoadsRequest r = translate::to_idl(example());
  r.beams()[1].sections()[2].mass_kg(-5);
  EXPECT_NE(error_of(r).find("LoadsRequest: beams[1] 'aft_fuselage' sections[2]: mass_kg = -5 must be greater than 0"),
            std::string::npos) << error_of(r);
  r = translate::to_idl(example());
  r.flight().true_airspeed_m_per_s(std::nan(""));
  EXPECT_NE(error_of(r).find("true_airspeed_m_per_s = NaN is not a finite number"), std::string::npos) << error_of(r);
  r = translate::to_idl(example());
  r.beams()[2].sections().resize(1);
  EXPECT_NE(error_of(r).find("has 1 section(s); a beam needs at least 2"), std::string::npos) << error_of(r);
  r = translate::to_idl(example());
  r.beams()[3].strips()[0].chord_m(0);
  EXPECT_NE(error_of(r).find("strips[0]: chord_m = 0 is outside the allowed range [0.001, 100]"), std::string::npos) << error_of(r);
}

TEST(LoadsTranslator, AftFuselageOverrideTravelsWithItsLabels) {
  Aircraft a = example();
  MatrixOverride ov = LinearModel(a).aft_fuselage_matrices();
  ov.source = "flexmdo-condensation";
  a.aft_fuselage_override = ov;
  const LoadsRequest r = translate::to_idl(a);
  ASSERT_EQ(r.aft_fuselage_override().size(), 1u);
  EXPECT_EQ(r.aft_fuselage_override()[0].dof_count(), ov.labels.size());
  const Aircraft b = translate::from_idl(r);
  ASSERT_TRUE(b.aft_fuselage_override.has_value());
  EXPECT_EQ(b.aft_fuselage_override->source, "flexmdo-condensation");
  EXPECT_DOUBLE_EQ((b.aft_fuselage_override->stiffness - ov.stiffness).cwiseAbs().maxCoeff(), 0.0);
  const AnalysisResult result = [&] {
    Aircraft c = b;
    c.gust.gradients_m = {40};
    c.gust.up_and_down = false;
    c.options.time_span_s = 1;
    return analyze(c);
  }();
  const LoadSet set = translate::to_idl(b, result, "s", 0);
  EXPECT_EQ(set.aft_fuselage_matrices_source(), "flexmdo-condensation");
  // Each envelope point names its quantity right: the correlated value of
  // that quantity is the extreme itself.
  for (const auto& e : set.components()[1].envelope()) {
    const double v = e.quantity() == LOAD_BENDING_Y ? e.correlated().bending_moment_y_N_m()
                   : e.quantity() == LOAD_TORSION   ? e.correlated().torsion_N_m()
                   : e.quantity() == LOAD_SHEAR_Z   ? e.correlated().shear_z_N()
                                                    : 0.0;
    if (e.quantity() == LOAD_BENDING_Y || e.quantity() == LOAD_TORSION || e.quantity() == LOAD_SHEAR_Z) {
      const int q = e.quantity() == LOAD_BENDING_Y ? domain::My : e.quantity() == LOAD_TORSION ? domain::Mx : domain::Fz;
      bool found = false;
      for (std::size_t st = 0; st < result.envelope.size() && !found; ++st) {
        for (const auto& p : result.envelope[st].points) {
          if (p.quantity == q && p.maximum == e.is_maximum() && p.value == v) found = true;
        }
      }
      EXPECT_TRUE(found) << "envelope value " << v << " of quantity " << static_cast<int>(e.quantity());
    }
  }

  LoadsRequest bad = r;
  bad.aft_fuselage_override()[0].dof_labels()[7].station_id(40);
  try {
    translate::from_idl(bad);
    FAIL() << "a label outside the beam was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("LoadsRequest: aft_fuselage_override.labels[7].station_id = 40 is outside [1, 10]"),
              std::string::npos) << e.what();
  }
  bad = r;
  bad.aft_fuselage_override()[0].stiffness_si()[3] = std::nan("");
  try {
    translate::from_idl(bad);
    FAIL() << "NaN accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("LoadsRequest.aft_fuselage_override[0].stiffness_si[3]"), std::string::npos) << e.what();
  }
}


// A Nastran aircraft travels as its deck written back (bulk data text),
// the reference GRID and the chains: the model built from it is the same.
TEST(LoadsTranslator, ANastranAircraftTravelsAsItsDeck) {
  const Aircraft a = example("stick-aircraft.yaml");
  const auto request = translate::to_idl(a);
  EXPECT_FALSE(request.nastran_bulk_data().empty());
  EXPECT_EQ(request.reference_grid(), 1);
  const Aircraft b = translate::from_idl(request);
  ASSERT_TRUE(b.stick.has_value());
  ASSERT_EQ(b.beams.size(), a.beams.size());
  for (std::size_t k = 0; k < a.beams.size(); ++k) EXPECT_EQ(b.beams[k].grids, a.beams[k].grids) << a.beams[k].name;
  const LinearModel ma(a), mb(b);
  ASSERT_EQ(ma.size(), mb.size());
  EXPECT_LE((ma.stiffness() - mb.stiffness()).cwiseAbs().maxCoeff(), 1e-12 * ma.stiffness().cwiseAbs().maxCoeff());
  EXPECT_LE((ma.mass() - mb.mass()).cwiseAbs().maxCoeff(), 1e-12 * ma.mass().cwiseAbs().maxCoeff());
  EXPECT_LE((ma.load_recovery() - mb.load_recovery()).cwiseAbs().maxCoeff(),
            1e-12 * ma.load_recovery().cwiseAbs().maxCoeff());
}
}  // namespace
}  // namespace flexmdo::loads
