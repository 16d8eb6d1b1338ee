// Loads core against independent references: CS-25 numbers, Euler-Bernoulli
// and torsion closed forms, the rigid plunge gust closed form, Riccati
// solutions known in closed form, equilibrium, and integrator convergence.
#include "flexmdo/loads/analysis.hpp"
#include "flexmdo/loads/case_file.hpp"
#include "flexmdo/loads/gust.hpp"
#include "flexmdo/util/errors.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace flexmdo::loads {
namespace {

// A uniform beam of `sections` elements: mass per length m, EI, GJ, polar
// inertia per length ip; lumped: half masses at the ends.
Beam uniform_beam(BeamRole role, int elements, double length, double m, double ei, double gj, double ip) {
  Beam b;
  b.name = "beam";
  b.role = role;
  const double dl = length / elements;
  for (int i = 0; i <= elements; ++i) {
    Section s;
    s.station_m = i * dl;
    const double share = (i == 0 || i == elements) ? 0.5 : 1.0;
    s.mass_kg = m * dl * share;
    s.inertia_xx_kg_m2 = ip * dl * share;
    s.inertia_yy_kg_m2 = s.inertia_zz_kg_m2 = 0;
    s.ei_normal_N_m2 = s.ei_y_N_m2 = s.ei_z_N_m2 = ei;
    s.gj_N_m2 = gj;
    b.sections.push_back(s);
  }
  return b;
}

Aircraft single_beam(const Beam& b) {
  Aircraft a;
  a.name = "cantilever";
  a.beams = {b};
  a.flight.true_airspeed_m_per_s = 100;
  a.gust.design_velocity_eas_m_per_s = 10;
  a.options.control_law = ControlLaw::None;
  return a;
}

TEST(Cs25Gust, AlleviationFactorAndDesignVelocityMatchTheLoadsKernelCase) {
  const double fg = cs25_alleviation_factor(0.992378, 1.0, 0.891492, 8046.72, 0.0);
  EXPECT_NEAR(fg, 0.916476, 1e-6);  // the reference is given to 6 digits
  const double u = cs25_design_gust_velocity_eas_m_per_s(cs25_reference_gust_velocity_eas_m_per_s(0), fg, 23);
  EXPECT_NEAR(u / 70.0, 0.1730, 5e-5);
  EXPECT_NEAR(cs25_reference_gust_velocity_eas_m_per_s(3000), 14.668, 5e-4);
  EXPECT_NEAR(cs25_reference_gust_velocity_eas_m_per_s(12192), 9.493, 5e-4);
  EXPECT_DOUBLE_EQ(cs25_alleviation_factor(0.992378, 1.0, 0.891492, 8046.72, 8046.72), 1.0);
  EXPECT_DOUBLE_EQ(one_minus_cos(10, 50, 50), 10);
  EXPECT_DOUBLE_EQ(one_minus_cos(10, 50, 100), 0);
}

TEST(Atmosphere, IsaDensityMatchesTheStandardTable) {
  EXPECT_NEAR(isa_density_kg_per_m3(0), 1.2250, 1e-4);
  EXPECT_NEAR(isa_density_kg_per_m3(6096), 0.6527, 2e-4);   // 20 000 ft
  EXPECT_NEAR(isa_density_kg_per_m3(11000), 0.36392, 1e-4);
}

TEST(Cantilever, BendingAndTorsionFrequenciesMatchClosedForms) {
  const double length = 5, m = 20, ei = 2e6, gj = 5e5, ip = 0.8;
  const Aircraft a = single_beam(uniform_beam(BeamRole::RightWing, 40, length, m, ei, gj, ip));
  const LinearModel model(a);
  const auto modes = clamped_modes(model);
  std::vector<double> bending, torsion;
  for (const auto& mode : modes) {
    (mode.description.find("torsion") != std::string::npos ? torsion : bending).push_back(mode.frequency_hz);
  }
  const double beta2[3] = {3.51602, 22.0345, 61.6972};
  for (int i = 0; i < 3; ++i) {
    const double exact = beta2[i] * std::sqrt(ei / (m * std::pow(length, 4))) / (2 * M_PI);
    EXPECT_NEAR(bending[i] / exact, 1.0, 0.01) << "bending mode " << i + 1 << ": " << bending[i]
                                                << " Hz, Euler-Bernoulli " << exact << " Hz";
  }
  for (int i = 0; i < 3; ++i) {
    const double exact = (2 * i + 1) * M_PI / 2 * std::sqrt(gj / (ip * length * length)) / (2 * M_PI);
    EXPECT_NEAR(torsion[i] / exact, 1.0, 0.01) << "torsion mode " << i + 1;
  }
}

TEST(Cantilever, LumpedMassErrorMatchesThePublishedConvergence) {
  // Physics notes 4.2: lumped translational masses, rotations condensed:
  // first-mode error -2.79 % with 4 elements, -0.457 % with 10, -0.115 % with 20.
  const double expected[3][2] = {{4, -2.79}, {10, -0.457}, {20, -0.115}};
  for (const auto& [elements, error_percent] : expected) {
    const Aircraft a = single_beam(uniform_beam(BeamRole::RightWing, int(elements), 1, 1, 1, 1, 1));
    const auto modes = clamped_modes(LinearModel(a));
    double f1 = 0;
    for (const auto& mode : modes) {
      if (mode.description.find("bending") != std::string::npos) {
        f1 = mode.frequency_hz;
        break;
      }
    }
    const double exact = 3.51602 / (2 * M_PI);
    EXPECT_NEAR(100 * (f1 / exact - 1), error_percent, 0.02) << elements << " elements";
  }
}

// Rigid wing of area 30 m^2, 6000 kg, plunge only.
Aircraft plunge_aircraft(double h) {
  Beam w;
  w.name = "wing";
  w.role = BeamRole::RightWing;
  for (int i = 0; i <= 2; ++i) {
    Section s;
    s.station_m = 5.0 * i;
    s.mass_kg = 2000;
    s.inertia_xx_kg_m2 = 10;
    s.ei_normal_N_m2 = 1e9;
    s.gj_N_m2 = 1e9;
    w.sections.push_back(s);
  }
  for (int k = 0; k < 5; ++k) {
    Strip st;
    st.span_station_m = 1 + 2.0 * k;
    st.span_width_m = 2;
    st.chord_m = 3;
    st.lift_slope_per_rad = 5.084;
    st.ref_axis_chord_fraction = 0.25;
    w.strips.push_back(st);
  }
  Aircraft a;
  a.name = "plunge";
  a.beams = {w};
  a.flight.true_airspeed_m_per_s = 130;
  a.flight.air_density_kg_per_m3 = 1.225;
  a.gust.gradients_m = {h};
  a.gust.up_and_down = false;
  a.gust.design_velocity_eas_m_per_s = 15.24;
  a.options.include_elastic = false;
  a.options.rigid_dofs = {false, true, false, false, false};
  a.options.control_law = ControlLaw::None;
  a.options.penetration_delay = false;
  a.options.time_span_s = 1.6;
  a.options.output_rate_hz = 20000;
  a.options.cvode_relative_tolerance = 1e-9;
  a.options.cvode_absolute_tolerance = 1e-12;
  return a;
}

TEST(PlungeGust, PeakLoadFactorsMatchTheClosedForm) {
  const double gradients[4] = {9, 30, 60, 107};
  const double peaks[4] = {2.9395, 2.5486, 2.1379, 1.6997};
  for (int i = 0; i < 4; ++i) {
    const Aircraft a = plunge_aircraft(gradients[i]);
    const LinearModel model(a);
    const TrimResult t = trim(model);
    const StateSpace ss = state_space(model, t);
    ASSERT_GE(ss.plunge_velocity_state, 0);
    const auto gust = gust_cases(a).front();
    IntegrationOptions io;
    io.time_span_s = a.options.time_span_s;
    io.output_rate_hz = a.options.output_rate_hz;
    io.relative_tolerance = 1e-9;
    io.absolute_tolerance = 1e-12;
    io.closed_loop = false;
    const Response r = integrate_gust(ss, gust, 130, io);
    double peak = 0;
    for (std::size_t k = 0; k < r.time_s.size(); ++k) {
      const Eigen::VectorXd dx = ss.a * r.states.col(k) + ss.b_gust * gust_inputs(ss, gust, 130, r.time_s[k]);
      peak = std::max(peak, dx(ss.plunge_velocity_state) / kGravity_m_per_s2);
    }
    std::printf("  H = %5.1f m: peak load factor increment %.4f, closed form %.4f (%+.3f %%)\n", gradients[i], peak,
                peaks[i], 100 * (peak / peaks[i] - 1));
    EXPECT_NEAR(peak / peaks[i], 1.0, 0.005) << "H = " << gradients[i] << " m: peak " << peak
                                             << ", closed form " << peaks[i];
  }
}

TEST(Riccati, ScalarAndDoubleIntegratorMatchClosedForms) {
  Eigen::MatrixXd a(1, 1), b(1, 1), q(1, 1), r(1, 1);
  a << 0.7;
  b << 2.0;
  q << 3.0;
  r << 0.5;
  const auto s = solve_care(a, b, q, r);
  const double exact = 0.5 * (0.7 + std::sqrt(0.49 + 4.0 * 3.0 / 0.5)) / 4.0;
  EXPECT_TRUE(s.converged);
  EXPECT_NEAR(s.x(0, 0), exact, 1e-12);

  Eigen::MatrixXd a2(2, 2), b2(2, 1), q2 = Eigen::MatrixXd::Identity(2, 2), r2(1, 1);
  a2 << 0, 1, 0, 0;
  b2 << 0, 1;
  r2 << 1;
  CareResult c;
  const Eigen::MatrixXd k = lqr_gain(a2, b2, q2, r2, &c);
  Eigen::MatrixXd x_exact(2, 2);
  x_exact << std::sqrt(3.0), 1, 1, std::sqrt(3.0);
  EXPECT_LT((c.x - x_exact).norm(), 1e-10) << c.x;
  EXPECT_LT(c.residual, 1e-12);
  const Eigen::MatrixXd closed = a2 - b2 * k;
  Eigen::EigenSolver<Eigen::MatrixXd> es(closed);
  for (int i = 0; i < 2; ++i) EXPECT_LT(es.eigenvalues()(i).real(), 0);
}

std::string example() {
  const char* src = std::getenv("FLEXMDO_SOURCE_DIR");
  return std::string(src != nullptr ? src : ".") + "/examples/bizjet.yaml";
}

TEST(Bizjet, TrimBalancesWeightAndPitchingMoment) {
  const LinearModel model(read_case_file(example()));
  const TrimResult t = trim(model);
  EXPECT_LT(t.residual_norm, 1e-8);
  // Vertical balance: lift plus the vertical part of the thrust tilted with the attitude.
  const double vertical = t.lift_N + t.thrust_N * t.angle_of_attack_rad;
  EXPECT_NEAR(vertical / t.weight_N, 1.0, 1e-8) << "lift " << t.lift_N << " N, weight " << t.weight_N << " N";
  EXPECT_NEAR(t.thrust_N, model.total_drag_N(), 1e-9 * t.thrust_N);
  EXPECT_GT(std::abs(t.elevator_rad), 0.0);
  EXPECT_LT(std::abs(t.angle_of_attack_rad), 0.2);
}

TEST(Bizjet, RootLoadsBalanceTheOutboardLoads) {
  // Spring forces (stiffness x relative deformation) at each beam root against
  // the sum of the aerodynamic and gravity loads outboard (force summation).
  const LinearModel model(read_case_file(example()));
  const TrimResult t = trim(model);
  const auto summed = model.force_summation(t.q, t.controls);
  const Eigen::VectorXd spring = model.load_recovery() * t.q;
  int checked = 0;
  for (std::size_t s = 0; s < model.stations().size(); ++s) {
    const auto& st = model.stations()[s];
    if (st.node + 1 == static_cast<int>(model.aircraft().beams[st.beam].sections.size())) continue;
    const LoadVector stiff = LinearModel::stiff_components(is_fuselage(model.aircraft().beams[st.beam].role));
    const double scale = summed[s].cwiseAbs().maxCoeff();
    for (int c = 0; c < 6; ++c) {
      if (stiff(c) == 0) continue;
      EXPECT_NEAR(spring(6 * s + c), summed[s](c), 1e-6 * scale)
          << model.aircraft().beams[st.beam].name << " station " << st.node << " component " << c;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(Bizjet, FrequenciesAreInTheUsualRangeAndTheClosedLoopIsStable) {
  const AnalysisResult r = [] {
    Aircraft a = read_case_file(example());
    a.gust.gradients_m = {50};
    a.gust.up_and_down = false;
    a.options.time_span_s = 2;
    return analyze(a);
  }();
  EXPECT_GE(r.first_wing_bending_hz, 3.0);
  EXPECT_LE(r.first_wing_bending_hz, 8.0);
  EXPECT_GE(r.first_fuselage_bending_hz, 5.0);
  EXPECT_LE(r.first_fuselage_bending_hz, 15.0);
  EXPECT_TRUE(r.stability.stable) << r.stability.message;
  EXPECT_LT(r.max_trim_equilibrium_error, 1e-6);
  // An up gust raises the wing root bending moment above its 1 g value.
  std::size_t wing_station = 0;
  {
    const LinearModel m(read_case_file(example()));
    for (std::size_t s = 0; s < m.stations().size(); ++s) {
      if (m.aircraft().beams[m.stations()[s].beam].role == BeamRole::RightWing && m.stations()[s].node == 0) {
        wing_station = s;
      }
    }
  }
  const auto& wing_root = r.envelope[wing_station];
  double static_moment = 0, max_moment = 0;
  for (const auto& p : wing_root.points) {
    if (p.quantity == kMomentY && p.maximum) max_moment = p.value;
    if (p.quantity == kMomentY && !p.maximum) static_moment = p.value;
  }
  EXPECT_GT(max_moment, static_moment);
}

TEST(Integrator, CvodeConvergesToTheRk4ReferenceAndRk4AtFourthOrder) {
  Aircraft a = read_case_file(example());
  a.options.elastic_mode_count = 6;
  const LinearModel model(a);
  const TrimResult t = trim(model);
  const StateSpace ss = state_space(model, t);
  GustCase g{30, 1, 10};
  IntegrationOptions io;
  io.time_span_s = 1.0;
  io.output_rate_hz = 50;
  const double v = model.airspeed_m_per_s();
  const Response ref = integrate_gust_rk4(ss, g, v, io, 1.25e-4);
  const Response coarse = integrate_gust_rk4(ss, g, v, io, 4e-3);
  const Response fine = integrate_gust_rk4(ss, g, v, io, 2e-3);
  const double e_coarse = (coarse.states - ref.states).cwiseAbs().maxCoeff();
  const double e_fine = (fine.states - ref.states).cwiseAbs().maxCoeff();
  const double order = std::log2(e_coarse / e_fine);
  EXPECT_NEAR(order, 4.0, 0.4) << "RK4 errors " << e_coarse << " and " << e_fine;
  const double scale = ref.states.cwiseAbs().maxCoeff();
  double previous = 1e300;
  for (double rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    io.relative_tolerance = rtol;
    io.absolute_tolerance = rtol * 1e-3 * scale;
    const Response c = integrate_gust(ss, g, v, io);
    const double e = (c.states - ref.states).cwiseAbs().maxCoeff() / scale;
    EXPECT_LT(e, previous) << "rtol " << rtol;
    EXPECT_LT(e, 1000 * rtol) << "rtol " << rtol;
    previous = e;
  }
}

TEST(CaseFile, ErrorsNameFileLineAndKey) {
  auto error_of = [](const std::string& text) {
    try {
      read_case_text(text, "case.yaml");
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string good_beam =
      "    - name: w\n      role: right_wing\n      sections:\n"
      "        - {station_m: 0, mass_kg: 10, inertia_xx_kg_m2: 1, ei_normal_N_m2: 1e6, gj_N_m2: 1e6}\n"
      "        - {station_m: 1, mass_kg: 10, inertia_xx_kg_m2: 1, ei_normal_N_m2: 1e6, gj_N_m2: 1e6}\n";
  const std::string tail = "flight: {true_airspeed_m_per_s: 100, altitude_m: 0}\ngust: {design_velocity_eas_m_per_s: 10}\n";
  EXPECT_NO_THROW(read_case_text("aircraft:\n  name: a\n  beams:\n" + good_beam + tail, "case.yaml"));
  EXPECT_EQ(error_of("aircraft:\n  name: a\n  wingspan_m: 3\n  beams:\n" + good_beam + tail),
            "case.yaml:3: unknown key 'wingspan_m' in aircraft (allowed here: beams, description, name)");
  EXPECT_NE(error_of("aircraft:\n  name: a\n  beams:\n" + good_beam + "flight: {altitude_m: 0}\n"
                     "gust: {design_velocity_eas_m_per_s: 10}\n").find("case.yaml:9: missing key flight.true_airspeed_m_per_s"),
            std::string::npos);
  std::string bad_role = good_beam;
  bad_role.replace(bad_role.find("right_wing"), 10, "canard");
  EXPECT_NE(error_of("aircraft:\n  name: a\n  beams:\n" + bad_role + tail).find("role = 'canard' is not a beam role"),
            std::string::npos);
  std::string negative = good_beam;
  negative.replace(negative.find("mass_kg: 10"), 11, "mass_kg: -3");
  EXPECT_NE(error_of("aircraft:\n  name: a\n  beams:\n" + negative + tail)
                .find("beams[0] 'w' sections[0]: mass_kg = -3 must be greater than 0"),
            std::string::npos);
  std::string nan = good_beam;
  nan.replace(nan.find("gj_N_m2: 1e6"), 12, "gj_N_m2: .nan");
  EXPECT_NE(error_of("aircraft:\n  name: a\n  beams:\n" + nan + tail).find("gj_N_m2 = .nan is not finite"),
            std::string::npos);
}

}  // namespace
}  // namespace flexmdo::loads

namespace flexmdo::loads {
namespace {

Aircraft override_variant() {
  Aircraft a = read_case_file(example());
  for (auto& b : a.beams) {
    if (b.role != BeamRole::AftFuselage) continue;
    for (auto& s : b.sections) {
      s.inertia_xx_kg_m2 -= s.mass_kg * (s.cg_offset_y_m * s.cg_offset_y_m + s.cg_offset_z_m * s.cg_offset_z_m);
      s.cg_offset_y_m = s.cg_offset_z_m = 0;
      s.inertia_yy_kg_m2 = s.inertia_zz_kg_m2 = 0;
    }
  }
  return a;
}

TEST(Override, TheBeamsOwnMatricesAsAnOverrideGiveTheSameAircraft) {
  Aircraft a = override_variant();
  const LinearModel own(a);
  MatrixOverride ov = own.aft_fuselage_matrices();
  ov.source = "test";
  EXPECT_EQ(ov.labels.size(), 5u * (a.beams[1].sections.size() - 1));
  a.aft_fuselage_override = ov;
  const LinearModel replaced(a);
  EXPECT_EQ(replaced.aft_fuselage_source(), "test");
  ASSERT_EQ(own.size(), replaced.size());
  EXPECT_NEAR(replaced.total_mass_kg(), own.total_mass_kg(), 1e-9 * own.total_mass_kg());
  EXPECT_LT((own.mass() - replaced.mass()).norm(), 1e-9 * own.mass().norm());
  EXPECT_LT((own.stiffness() - replaced.stiffness()).norm(), 1e-9 * own.stiffness().norm());
  const TrimResult t1 = trim(own), t2 = trim(replaced);
  EXPECT_NEAR(t1.elevator_rad, t2.elevator_rad, 1e-9);
  for (std::size_t s = 0; s < own.stations().size(); ++s) {
    const LoadVector stiff = LinearModel::stiff_components(is_fuselage(a.beams[own.stations()[s].beam].role));
    for (int c = 0; c < 6; ++c) {
      if (stiff(c) == 0) continue;
      EXPECT_NEAR(t1.loads[s](c), t2.loads[s](c), 1e-6 * (1 + std::abs(t1.loads[s](c)))) << "station " << s << " component " << c;
    }
  }
  const auto f1 = free_modes(own), f2 = free_modes(replaced);
  for (int i = 5; i < 12; ++i) EXPECT_NEAR(f1[i].frequency_hz, f2[i].frequency_hz, 1e-7 * f1[i].frequency_hz);
}

TEST(Override, StifferAftFuselageDeflectsLessAndBadLabelsAreNamed) {
  Aircraft a = override_variant();
  MatrixOverride ov = LinearModel(a).aft_fuselage_matrices();
  ov.stiffness *= 4.0;
  Aircraft stiff = a;
  stiff.aft_fuselage_override = ov;
  // Four times the stiffness: the aft fuselage's own deflection at 1 g
  // falls to a quarter (the tails' loads barely change).
  auto tip_deflection_m = [](const Aircraft& x) {
    const LinearModel m(x);
    const TrimResult t = trim(m);
    for (int k = 0; k < m.size(); ++k)
      if (m.dofs()[k].label == "aft_fuselage/10/u_z") return t.q(k);
    return 0.0;
  };
  const double ratio = tip_deflection_m(stiff) / tip_deflection_m(a);
  EXPECT_NEAR(ratio, 0.25, 0.03) << "deflection ratio " << ratio;
  MatrixOverride bad = ov;
  bad.labels[3].station_m += 0.5;
  a.aft_fuselage_override = bad;
  try {
    LinearModel m(a);
    FAIL() << "a label at the wrong station was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("aft_fuselage_override.labels[3].station_m"), std::string::npos) << e.what();
  }
  bad = ov;
  bad.mass.conservativeResize(5, 5);
  a.aft_fuselage_override = bad;
  try {
    LinearModel m(a);
    FAIL() << "a wrong-size mass matrix was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("both must be 50x50"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flexmdo::loads

namespace flexmdo::loads {
namespace {

TEST(DynamicLoads, ForceSummationEqualsTheModeDisplacementMethodWithAllModes) {
  // Spring forces from all modes against external minus inertial forces
  // summed outboard: the same discrete equilibrium, so equal to round-off
  // (without structural damping, whose forces the spring forces leave out,
  // and without the sections' rotary inertias, which act on the rigid-body
  // rotations only: docs/loads.md).
  Aircraft a = read_case_file(example());
  for (auto& b : a.beams) {
    for (auto& s : b.sections) {
      s.inertia_yy_kg_m2 = s.inertia_zz_kg_m2 = 0;
      if (is_fuselage(b.role)) {  // a vertical c.g. offset moves the c.g. along x in pitch: no elastic DOF there
        s.inertia_xx_kg_m2 -= s.mass_kg * s.cg_offset_z_m * s.cg_offset_z_m;
        s.cg_offset_z_m = 0;
      }
    }
  }
  a.gust.gradients_m = {40};
  a.gust.up_and_down = false;
  a.options.time_span_s = 0.4;
  a.options.output_rate_hz = 50;
  a.options.structural_damping_ratio = 0;
  a.options.elastic_mode_count = 0;
  a.options.force_summation_check = true;
  const AnalysisResult all = analyze(a);
  ASSERT_EQ(all.force_summation_difference.size(), a.beams.size());
  for (std::size_t b = 0; b < a.beams.size(); ++b) {
    // Lifting surfaces agree to round-off; the aft fuselage, which carries
    // the tails, to 5e-4 (an open point, see docs/loads.md).
    EXPECT_LT(all.force_summation_difference[b], is_fuselage(a.beams[b].role) ? 1e-3 : 1e-5) << a.beams[b].name;
  }
  // With 6 modes the mode displacement method is off, force summation is not.
  a.options.elastic_mode_count = 6;
  const AnalysisResult few = analyze(a);
  double largest = 0;
  for (double d : few.force_summation_difference) largest = std::max(largest, d);
  EXPECT_GT(largest, 1e-3);
}

}  // namespace
}  // namespace flexmdo::loads
