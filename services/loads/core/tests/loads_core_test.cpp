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

// A massless cantilever with a tip body of mass M and rotary inertia J
// about the bending slope's axis (a section's inertia_yy on a surface: its
// chordwise axis): one Hermite element is exact for it, so its two bending
// frequencies are those of the 2-DOF system K = EI/L^3 [12 -6L; -6L 4L^2],
// M = diag(M, J) (Blevins, a cantilever with a tip mass and rotary
// inertia). The section's inertia turns with the slope; with J = 0 the
// slope is massless, condensed, and 3 EI / (M L^3) is left.
TEST(Cantilever, ATipBodysRotaryInertiaTurnsWithTheBendingSlope) {
  const double length = 2, ei = 1e5, tip_kg = 10, j = 2;
  auto bending_hz = [&](double rotary) {
    Beam b = uniform_beam(BeamRole::RightWing, 1, length, 0, ei, 1e5, 0);
    for (Section& s : b.sections) s.inertia_xx_kg_m2 = 1e-3;  // torsion far above
    b.sections[0].mass_kg = 1;  // at the clamped root: carried by the frame
    b.sections[1].mass_kg = tip_kg;
    b.sections[1].inertia_yy_kg_m2 = rotary;
    std::vector<double> out;
    for (const auto& mode : clamped_modes(LinearModel(single_beam(b)))) {
      if (mode.description.find("bending") != std::string::npos) out.push_back(mode.frequency_hz);
    }
    return out;
  };
  const double k = ei / std::pow(length, 3);
  // det(K - w^2 M) = 0: M J w^4 - (12 k J + 4 k L^2 M) w^2 + 12 k^2 L^2 = 0.
  const double a = tip_kg * j, bq = -(12 * k * j + 4 * k * length * length * tip_kg), c = 12 * k * k * length * length;
  const double w1 = std::sqrt((-bq - std::sqrt(bq * bq - 4 * a * c)) / (2 * a));
  const double w2 = std::sqrt((-bq + std::sqrt(bq * bq - 4 * a * c)) / (2 * a));
  const auto with = bending_hz(j);
  ASSERT_EQ(with.size(), 2u);
  EXPECT_NEAR(with[0] / (w1 / (2 * M_PI)), 1.0, 1e-9) << with[0] << " Hz";
  EXPECT_NEAR(with[1] / (w2 / (2 * M_PI)), 1.0, 1e-9) << with[1] << " Hz";
  const auto without = bending_hz(0);
  ASSERT_EQ(without.size(), 1u);
  EXPECT_NEAR(without[0] / (std::sqrt(3 * k / tip_kg) / (2 * M_PI)), 1.0, 1e-9) << without[0] << " Hz";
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

TEST(UnsteadyStrips, TheKussnerFilteredGustMatchesItsOdeIntegratedByRk4) {
  // Closed form against z' = b (a u - z) integrated numerically (RK4,
  // 1e-5 s), for a 1-cos gust, during and after it.
  const double u = 10, h = 20, v = 100, rates[2] = {8.7, 66.7};
  const double period = 2 * h / v, dt = 1e-5;
  double z[2] = {0, 0}, t = 0, worst = 0;
  auto input = [&](double time) { return one_minus_cos(u, h, v * time); };
  for (int step = 1; t < 3 * period; ++step) {
    for (int k = 0; k < 2; ++k) {
      const double a = kKussner[k].amplitude, b = rates[k];
      auto f = [&](double tt, double zz) { return b * (a * input(tt) - zz); };
      const double k1 = f(t, z[k]), k2 = f(t + dt / 2, z[k] + dt / 2 * k1), k3 = f(t + dt / 2, z[k] + dt / 2 * k2),
                   k4 = f(t + dt, z[k] + dt * k3);
      z[k] += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    t = step * dt;
    if (step % 100 == 0) {
      worst = std::max(worst, std::abs(kussner_one_minus_cos(u, h, v, t, rates[0], rates[1]) - (z[0] + z[1])));
    }
  }
  EXPECT_LT(worst, 1e-6 * u);
  EXPECT_DOUBLE_EQ(kussner_one_minus_cos(u, h, v, 0.0, rates[0], rates[1]), 0.0);
  // A very long gust is seen almost unfiltered.
  EXPECT_NEAR(kussner_one_minus_cos(u, 5000, v, 50.0, rates[0], rates[1]), u, 1e-3 * u);
}

TEST(UnsteadyStrips, PlungeGustLoadFactorsMatchPrattAndWalkersAlleviationFactor) {
  // NACA TR 1206 (Pratt and Walker): a rigid aircraft in plunge with
  // unsteady lift (Wagner, Kussner) in a 1-cos gust of gradient 12.5 mean
  // chords reaches Delta n = K_g rho U V a S / (2 W), K_g = 0.88 mu / (5.3 + mu),
  // mu = 2 (W/S) / (rho c a g). Quasi-steady strips reach more.
  for (double mu : {10.0, 30.0, 100.0}) {
    Aircraft a = plunge_aircraft(12.5 * 3.0);
    const double mass = mu * 1.225 * 3.0 * 5.084 * 30.0 / 2;
    for (auto& s : a.beams[0].sections) s.mass_kg = mass / 3;
    a.aerodynamics.unsteady = true;
    a.options.output_rate_hz = 2000;
    const double kg = 0.88 * mu / (5.3 + mu);
    const double pratt = kg * 1.225 * 15.24 * 130 * 5.084 * 30 / (2 * mass * kGravity_m_per_s2);
    const double unsteady = analyze(a).motions[0].load_factor_max - 1;
    a.aerodynamics.unsteady = false;
    const double quasi_steady = analyze(a).motions[0].load_factor_max - 1;
    std::printf("  mu = %5.1f: Delta n unsteady %.4f, Pratt-Walker %.4f (%+.2f %%), quasi-steady %.4f\n", mu, unsteady,
                pratt, 100 * (unsteady / pratt - 1), quasi_steady);
    EXPECT_NEAR(unsteady / pratt, 1.0, 0.03) << "mu = " << mu;
    EXPECT_LT(unsteady, quasi_steady);
  }
}

TEST(RigidAircraft, LoadsComeFromForceSummationAndScaleWithTheLoadFactor) {
  // The plunge aircraft held rigid: strips lumped to nodes 0 / 1 / 2 (at 0,
  // 5, 10 m) take 24 / 52 / 24 % of the lift, the nodes 1/3 of the mass
  // each. So at load factor n the root cut carries shear (0.76 - 2/3) M g n
  // and, in beam axes (x span, z up), M_y = -sum s f = 0 (5 * 0.1867 = 10 *
  // 0.0933); a cut at 2.5 m the same shear and M_y = 0.2333 M g n.
  Aircraft a = plunge_aircraft(30);
  a.monitoring_stations = {{"mid_bay", "wing", 2.5, false}, {"root_cut", "wing", 0.0, false}};
  a.options.output_rate_hz = 2000;
  const AnalysisResult r = analyze(a);
  const double mg = 6000 * kGravity_m_per_s2;
  const LoadVector root = r.trim.loads[0];
  const double shear = 0.76 - 2.0 / 3.0, mid_moment = -(2.5 * (0.52 - 1.0 / 3.0) + 7.5 * (0.24 - 1.0 / 3.0));
  EXPECT_NEAR(root(domain::Fz), shear * mg, 1e-9 * mg);
  EXPECT_NEAR(root(domain::My), 0.0, 1e-9 * mg);
  ASSERT_EQ(r.motions.size(), 1u);
  const double n_max = r.motions[0].load_factor_max;
  EXPECT_NEAR(n_max - 1, 2.5486, 0.005 * 2.5486) << "peak load factor increment, closed form 2.5486";
  const auto& env = r.envelope[0].points;
  const auto max_of = [&](const std::vector<EnvelopePoint>& points, int q) {
    for (const auto& p : points) if (p.quantity == q && p.maximum) return p;
    return EnvelopePoint{};
  };
  EXPECT_NEAR(max_of(env, domain::Fz).value, shear * mg * n_max, 1e-6 * mg);
  EXPECT_NEAR(max_of(env, domain::Fz).load_factor, n_max, 1e-9);
  ASSERT_EQ(r.monitoring.size(), 2u);
  EXPECT_NEAR(r.monitoring[0].static_loads(domain::Fz), shear * mg, 1e-9 * mg);
  EXPECT_NEAR(r.monitoring[0].static_loads(domain::My), mid_moment * mg, 1e-9 * mg);
  EXPECT_NEAR(max_of(r.monitoring[0].envelope.points, domain::My).value, mid_moment * mg * n_max, 1e-6 * mg);
  for (int q = 0; q < 6; ++q) EXPECT_DOUBLE_EQ(r.monitoring[1].static_loads(q), root(q)) << "component " << q;
}

TEST(Stability, NeutralEigenvaluesAreNotInstabilities) {
  StateSpace ss;
  ss.a = ss.a_closed = Eigen::Vector3d(1e-10, -1.0, -3.0).asDiagonal();
  const Stability heading = stability(ss, 1e-6);
  EXPECT_TRUE(heading.stable) << heading.message;
  EXPECT_EQ(heading.neutral_count, 1);
  EXPECT_DOUBLE_EQ(heading.max_real_part_per_s, -1.0);
  EXPECT_NE(heading.message.find("1 neutral eigenvalue"), std::string::npos) << heading.message;
  ss.a_closed = Eigen::Vector3d(1e-10, 2e-3, -3.0).asDiagonal();
  const Stability growing = stability(ss, 1e-6);
  EXPECT_FALSE(growing.stable);
  EXPECT_NE(growing.message.find("UNSTABLE: a closed-loop eigenvalue has real part 0.002"), std::string::npos)
      << growing.message;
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

std::string example_file(const std::string& name) {
  const char* src = std::getenv("FLEXMDO_SOURCE_DIR");
  return std::string(src != nullptr ? src : ".") + "/examples/" + name;
}

std::string example() { return example_file("bizjet.yaml"); }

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

TEST(Bizjet, AUniformGustActsAsAnEqualChangeOfAngleOfAttack) {
  // Quasi-steady, without penetration delay, a vertical gust w is to every
  // strip, the tail's downwash from the wing included, what a pitch attitude
  // w / V is (and what a sink rate -w is): the same generalized forces.
  Aircraft a = read_case_file(example());
  a.options.penetration_delay = false;
  const LinearModel m(a);
  const double v = m.airspeed_m_per_s();
  const Eigen::VectorXd gust = m.gust_force().rowwise().sum();  // per m/s of gust on every strip
  const Eigen::VectorXd pitch = m.aero_stiffness().col(3) / v;  // per m/s-equivalent of attitude
  const Eigen::VectorXd sink = -m.aero_damping().col(1);        // per m/s of upward velocity, sign turned
  const double scale = gust.cwiseAbs().maxCoeff();
  EXPECT_LT((gust - pitch).cwiseAbs().maxCoeff(), 1e-12 * scale) << "pitch-moment row: gust " << gust(3)
                                                                  << ", attitude " << pitch(3);
  EXPECT_LT((gust - sink).cwiseAbs().maxCoeff(), 1e-12 * scale);
  // The tail sees the wing's downwash: its share of the gust force is (1 - d eps/d alpha) of the isolated tail's.
  Aircraft isolated = a;
  for (auto& b : isolated.beams) b.downwash_gradient = 0;
  const LinearModel mi(isolated);
  double tail = 0, tail_isolated = 0;
  for (std::size_t s = 0; s < m.strips().size(); ++s) {
    const BeamRole role = a.beams[m.strips()[s].beam].role;
    if (role != BeamRole::LeftHorizontalTail && role != BeamRole::RightHorizontalTail) continue;
    tail += m.gust_force()(1, s);
    tail_isolated += mi.gust_force()(1, s);
  }
  // A gust w gives a strip the angle w n_z / V: the wing's mean n_z (by lift
  // slope x area) over the tail's sets the downwash's share.
  double wing_nz = 0, wing_weight = 0, tail_nz = 0, tail_weight = 0;
  for (const auto& st : m.strips()) {
    const BeamRole role = a.beams[st.beam].role;
    const double w = st.area_m2 * st.lift_slope;
    if (role == BeamRole::LeftWing || role == BeamRole::RightWing) {
      wing_nz += w * st.normal.z();
      wing_weight += w;
    } else if (role == BeamRole::LeftHorizontalTail || role == BeamRole::RightHorizontalTail) {
      tail_nz += w * st.normal.z();
      tail_weight += w;
    }
  }
  const double expected = 1 - 0.35 * (wing_nz / wing_weight) / (tail_nz / tail_weight);
  EXPECT_NEAR(tail / tail_isolated, expected, 1e-12);
  EXPECT_GT(m.tail_downwash_delay_s(), 0.03);
  EXPECT_LT(m.tail_downwash_delay_s(), 0.06);  // about 6.5 m from the wing to the tail at 160 m/s
}

TEST(Bizjet, TheVortexLatticeCouplesTheSurfacesAndKeepsTheQuasiSteadyIdentities) {
  Aircraft a = read_case_file(example());
  a.aerodynamics.method = AeroMethod::VortexLattice;  // every other key at its default
  a.options.penetration_delay = false;
  const LinearModel m(a);
  EXPECT_EQ(m.aero_method(), AeroMethod::VortexLattice);
  // 35 strips x 4 chordwise panels, and the carry-through of wings (1.6 m) and tails (0.6 m).
  EXPECT_GT(static_cast<int>(m.strips().size()), 35 * 4);
  EXPECT_EQ(m.gust_force().cols(), static_cast<Eigen::Index>(m.strips().size()));
  const double v = m.airspeed_m_per_s();
  const Eigen::VectorXd gust = m.gust_force().rowwise().sum();
  const double scale = gust.cwiseAbs().maxCoeff();
  EXPECT_LT((gust - m.aero_stiffness().col(3) / v).cwiseAbs().maxCoeff(), 1e-11 * scale);
  EXPECT_LT((gust + m.aero_damping().col(1)).cwiseAbs().maxCoeff(), 1e-11 * scale);
  // Left and right lift alike to round-off at trim.
  const TrimResult t = trim(m);
  const Eigen::VectorXd n = m.normal_forces_N(t.q, Eigen::VectorXd::Zero(m.size()), t.controls,
                                              Eigen::VectorXd::Zero(static_cast<int>(m.strips().size())));
  double worst = 0, largest = 0;
  int pairs = 0;
  for (std::size_t i = 0; i < m.strips().size(); ++i) {
    for (std::size_t j = 0; j < m.strips().size(); ++j) {
      const Eigen::Vector3d pi = m.strips()[i].ac_point_m, pj = m.strips()[j].ac_point_m;
      if (pi.y() <= 1e-9 || std::abs(pi.x() - pj.x()) + std::abs(pi.y() + pj.y()) + std::abs(pi.z() - pj.z()) > 1e-9) continue;
      worst = std::max(worst, std::abs(n(int(i)) - n(int(j))));
      largest = std::max(largest, std::abs(n(int(i))));
      ++pairs;
    }
  }
  EXPECT_GT(pairs, 60);
  EXPECT_LT(worst, 1e-9 * largest);
  // Wing-tail interference from the lattice itself: the tail's share of a
  // uniform gust with the wings there, against the tails alone, gives the
  // downwash gradient; far behind an A = 8.4 wing of C_L_alpha ~ 4.8 it
  // would be 2 C_L_alpha / (pi A) = 0.36, at the tail somewhat less.
  Aircraft tails = a;
  for (auto& b : tails.beams) {
    if (b.role == BeamRole::LeftWing || b.role == BeamRole::RightWing) b.strips.clear();
  }
  const LinearModel mt(tails);
  auto tail_gust = [](const LinearModel& model) {  // the tails' lift in a uniform gust of 1 m/s
    const int ne = static_cast<int>(model.strips().size());
    const Eigen::VectorXd lift = model.normal_forces_N(Eigen::VectorXd::Zero(model.size()), Eigen::VectorXd::Zero(model.size()),
                                                       Eigen::Vector4d::Zero(), Eigen::VectorXd::Ones(ne)) -
                                 model.normal_forces_N(Eigen::VectorXd::Zero(model.size()), Eigen::VectorXd::Zero(model.size()),
                                                       Eigen::Vector4d::Zero(), Eigen::VectorXd::Zero(ne));
    double sum = 0;
    for (int e = 0; e < ne; ++e) {
      const BeamRole role = model.aircraft().beams[model.strips()[e].beam].role;
      if (role == BeamRole::LeftHorizontalTail || role == BeamRole::RightHorizontalTail) {
        sum += lift(e) * model.strips()[e].normal.z();
      }
    }
    return sum;
  };
  const double gradient = 1 - tail_gust(m) / tail_gust(mt);
  std::printf("  vortex lattice: downwash gradient at the tail %.3f (the strip model's case value 0.35)\n", gradient);
  EXPECT_GT(gradient, 0.15);
  EXPECT_LT(gradient, 0.40);
  // Trim, state space, LQR and the stability check run on it.
  const StateSpace ss = state_space(m, t);
  EXPECT_EQ(ss.aerodynamics, "vortex_lattice");
  EXPECT_TRUE(ss.lqr);
  EXPECT_TRUE(stability(ss).stable);
  EXPECT_LT(t.residual_norm, 1e-8);
}

TEST(Bizjet, ModesAreCutOffAtTheCutoffFrequencyWhenNoCountIsGiven) {
  Aircraft a = read_case_file(example());
  a.options.elastic_mode_count = 0;
  a.options.mode_cutoff_frequency_hz = 30;
  const LinearModel m(a);
  const TrimResult t = trim(m);
  const auto modes = free_modes(m);
  const StateSpace ss = state_space(m, t, &modes);
  int below = 0;
  for (const auto& mode : modes) if (mode.frequency_hz > 0.05 && mode.frequency_hz <= 30) ++below;
  EXPECT_EQ(ss.retained_modes, below);
  EXPECT_GT(below, 5);
  EXPECT_LE(ss.highest_retained_hz, 30.0);
  EXPECT_NE(ss.mode_selection.find("every mode up to mode_cutoff_frequency_hz = 30 Hz"), std::string::npos)
      << ss.mode_selection;
  EXPECT_EQ(ss.coordinates.cols(), 5 + below);
}

// A straight vertical tail stays in the plane of symmetry: a dihedral on
// it used to be ignored without a word; it is refused, pointing to the
// polyline that lays out a canted fin.
TEST(Bizjet, AVerticalTailDihedralIsRefusedPointingToThePolyline) {
  Aircraft a = read_case_file(example());
  for (auto& b : a.beams) {
    if (b.role == BeamRole::VerticalTail) b.dihedral_rad = 0.1;
  }
  try {
    LinearModel m(a);
    FAIL() << "a vertical tail's dihedral was accepted";
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'vertical_tail': dihedral_rad = 0.1"), std::string::npos) << what;
    EXPECT_NE(what.find("reference_axis_m"), std::string::npos) << what;
  }
}

TEST(Bizjet, ATrimOutsideTheLinearRangeIsAnErrorNamingTheCause) {
  Aircraft a = read_case_file(example());
  a.flight.air_density_kg_per_m3 = 1e-7;
  try {
    trim(LinearModel(a));
    FAIL() << "a trim at 1e-7 kg/m^3 was accepted";
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("trim: level flight needs an angle of attack of"), std::string::npos) << what;
    EXPECT_NE(what.find("density 1e-07 kg/m^3"), std::string::npos) << what;
    EXPECT_NE(what.find("flight.air_density_kg_per_m3"), std::string::npos) << what;
  }
}

TEST(Bizjet, FixedControlLoadsKeepTheElevatorAtTrim) {
  Aircraft a = read_case_file(example());
  a.gust.gradients_m = {107};
  a.gust.up_and_down = false;
  a.options.time_span_s = 4;
  a.options.output_rate_hz = 100;
  a.options.fixed_control_loads = true;
  const AnalysisResult r = analyze(a);
  ASSERT_TRUE(r.fixed_controls.has_value());
  const auto& fixed = r.fixed_controls->motions[0];
  EXPECT_DOUBLE_EQ(fixed.elevator_max_rad, r.trim.elevator_rad);
  EXPECT_DOUBLE_EQ(fixed.elevator_min_rad, r.trim.elevator_rad);
  EXPECT_GT(r.motions[0].elevator_max_rad - r.motions[0].elevator_min_rad, 1e-3);  // the control law acts
  // Both start from the same trim and see the same gust: equal until the control law has moved the elevator.
  const double closed_increment = r.motions[0].history(1, kLoadFactor) - 1;
  EXPECT_NEAR(fixed.history(1, kLoadFactor) - 1, closed_increment, 0.05 * closed_increment);
  EXPECT_GT(r.motions[0].load_factor_max, 1.5);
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
    if (p.quantity == domain::My && p.maximum) max_moment = p.value;
    if (p.quantity == domain::My && !p.maximum) static_moment = p.value;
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

// The exact discretisation against the RK4 reference (a step of 1.25e-4 s,
// 40 per output step): the example with its 30 modes, the shortest gust
// (H = 9 m, 22 output steps per gust period) and a long one, open and
// closed loop. The only error is the cubic hold of the gust within a step:
// 7e-6 of the largest state at 200 Hz for H = 9 m, 9e-7 for H = 50 m, and
// it falls 6.9-fold (H = 9 m) to 10-fold from 100 to 200 Hz: the hold is
// of fourth order where the gust is smooth, less in the steps where a
// strip's gust starts or ends (w'' jumps there).
TEST(Integrator, TheExactDiscretisationIsTheRk4Reference) {
  Aircraft a = read_case_file(example());
  const LinearModel model(a);
  const TrimResult t = trim(model);
  const StateSpace ss = state_space(model, t);
  const double v = model.airspeed_m_per_s();
  for (double gradient : {9.0, 50.0}) {
    for (bool closed : {true, false}) {
      GustCase g{gradient, 1, 10};
      IntegrationOptions io;
      io.time_span_s = 0.6;
      io.closed_loop = closed;
      io.output_rate_hz = 200;
      const Response ref = integrate_gust_rk4(ss, g, v, io, 1.25e-4);
      const double scale = ref.states.cwiseAbs().maxCoeff();
      const Response d200 = integrate_gust_discrete(ss, g, v, io);
      io.output_rate_hz = 100;
      const Response ref100 = integrate_gust_rk4(ss, g, v, io, 1.25e-4);
      const Response d100 = integrate_gust_discrete(ss, g, v, io);
      const double e200 = (d200.states - ref.states).cwiseAbs().maxCoeff() / scale;
      const double e100 = (d100.states - ref100.states).cwiseAbs().maxCoeff() / scale;
      std::printf("  H = %2.0f m, %s loop: discrete vs RK4 %.2e at 200 Hz, %.2e at 100 Hz\n", gradient,
                  closed ? "closed" : "open", e200, e100);
      EXPECT_LT(e200, 1e-5) << "H = " << gradient;
      EXPECT_GT(e100 / e200, 6.0) << "H = " << gradient;
      EXPECT_EQ(d200.stats.steps, static_cast<long>(d200.time_s.size()) - 1);
    }
  }
  // A system of another step is refused, not used.
  const DiscreteSystem other = discretise(ss.a_closed, ss.b_gust, 0.01);
  IntegrationOptions io;
  io.time_span_s = 0.1;
  EXPECT_THROW(integrate_gust_discrete(ss, GustCase{9, 1, 10}, v, io, &other), InvalidInput);
}

// The discrete integrator computes a step's gust inputs only while some
// strip is still inside the gust (after that, quasi-steady inputs are exactly
// zero and only x <- phi x remains); with unsteady strips (Kussner lag) the
// inputs decay and never end, so every step is forced. Both against RK4
// over a span 4 times the gust's passage, well past the cut-off.
TEST(Integrator, TheDiscreteResponseAfterTheGustHasPassedIsTheRk4Reference) {
  for (bool unsteady : {false, true}) {
    Aircraft a = read_case_file(example());
    a.aerodynamics.unsteady = unsteady;
    const LinearModel model(a);
    const TrimResult t = trim(model);
    const StateSpace ss = state_space(model, t);
    ASSERT_EQ(ss.kussner_rates_per_s.rows() == ss.b_gust.cols(), unsteady);
    const double v = model.airspeed_m_per_s();
    const GustCase g{20, 1, 10};
    IntegrationOptions io;
    io.output_rate_hz = 200;
    io.time_span_s = 4 * (2 * g.gradient_m / v) + 0.2;
    const Response ref = integrate_gust_rk4(ss, g, v, io, 1.25e-4);
    const Response d = integrate_gust_discrete(ss, g, v, io);
    const double scale = ref.states.cwiseAbs().maxCoeff();
    // The tail alone (after the last strip's gust has ended + 0.1 s), so a
    // wrong free decay cannot hide behind the peak's scale.
    const auto tail = static_cast<Eigen::Index>(std::ceil((2 * g.gradient_m / v + 0.2) * io.output_rate_hz));
    const double e = (d.states - ref.states).cwiseAbs().maxCoeff() / scale;
    const double tail_scale = ref.states.rightCols(ref.states.cols() - tail).cwiseAbs().maxCoeff();
    const double e_tail = (d.states - ref.states).rightCols(ref.states.cols() - tail).cwiseAbs().maxCoeff() / tail_scale;
    std::printf("  %s strips, H = 20 m over %.2f s: discrete vs RK4 %.2e (tail %.2e of the tail's largest state)\n",
                unsteady ? "unsteady" : "quasi-steady", io.time_span_s, e, e_tail);
    EXPECT_LT(e, 1e-5);
    EXPECT_LT(e_tail, 1e-4);
    EXPECT_GT(tail_scale, 1e-3 * scale);  // the tail is not negligible: the check means something
  }
}

// With many modes (here every mode up to 700 Hz) a stiff mode's states lie
// far below CVODE's scalar absolute tolerance (1e-9), which then controls
// nothing of them, while its spring loads (stiffness x a tiny displacement)
// are not small. Per-state tolerances from the discrete solution's peaks
// (cvode_absolute_tolerances, what analyze() gives CVODE) bring the loads
// at the default rtol 1e-6 close to a tight reference (rtol 1e-10).
TEST(Integrator, PerStateAbsoluteTolerancesControlTheStiffModesLoads) {
  Aircraft a = read_case_file(example());
  a.options.elastic_mode_count = 0;
  a.options.mode_cutoff_frequency_hz = 700;  // stiff modes enough to show it, in seconds not minutes
  const LinearModel model(a);
  const TrimResult t = trim(model);
  const StateSpace ss = state_space(model, t);
  ASSERT_GT(ss.highest_retained_hz, 500.0);
  const double v = model.airspeed_m_per_s();
  const GustCase g{40, 1, 10};
  IntegrationOptions io;
  io.time_span_s = 0.1;  // the gust's rise
  io.output_rate_hz = 200;
  IntegrationOptions tight = io;
  tight.relative_tolerance = 1e-10;
  tight.absolute_tolerance = 1e-13;
  tight.absolute_tolerances = cvode_absolute_tolerances(ss, g, v, tight);
  const Eigen::MatrixXd ref = ss.load_output * integrate_gust(ss, g, v, tight).states;
  // Each station's largest load difference over its largest load (stations
  // a symmetric gust does not load, below 1e-6 of the largest, left out).
  const double largest = ref.cwiseAbs().maxCoeff();
  const auto error = [&](const IntegrationOptions& o) {
    const Eigen::MatrixXd loads = ss.load_output * integrate_gust(ss, g, v, o).states;
    double worst = 0;
    for (Eigen::Index st = 0; st < ref.rows() / 6; ++st) {
      const double scale = ref.middleRows(6 * st, 6).cwiseAbs().maxCoeff();
      if (scale > 1e-6 * largest) {
        worst = std::max(worst, (loads - ref).middleRows(6 * st, 6).cwiseAbs().maxCoeff() / scale);
      }
    }
    return worst;
  };
  const double scalar = error(io);
  IntegrationOptions per_state = io;
  per_state.absolute_tolerances = cvode_absolute_tolerances(ss, g, v, io);
  const double vector = error(per_state);
  std::printf("  modes up to %.0f Hz, rtol 1e-6: loads within %.2e of rtol 1e-10 with atol 1e-9 for every state, "
              "%.2e per state\n", ss.highest_retained_hz, scalar, vector);
  EXPECT_LT(vector, 2e-6);
  EXPECT_LT(vector, 0.5 * scalar);
  EXPECT_LE(per_state.absolute_tolerances.maxCoeff(), io.absolute_tolerance);
  EXPECT_GE(per_state.absolute_tolerances.minCoeff(), 1e-6 * io.absolute_tolerance);
  // A wrong size is refused.
  IntegrationOptions bad = io;
  bad.absolute_tolerances = Eigen::VectorXd::Constant(3, 1e-9);
  EXPECT_THROW(integrate_gust(ss, g, v, bad), InvalidInput);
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
  // rigid: a rigid component (docs/case-file.md), a boolean.
  const std::string rigid_beam = good_beam + "      rigid: true\n";
  EXPECT_TRUE(read_case_text("aircraft:\n  name: a\n  beams:\n" + rigid_beam + tail, "case.yaml").beams.at(0).rigid);
  EXPECT_FALSE(read_case_text("aircraft:\n  name: a\n  beams:\n" + good_beam + tail, "case.yaml").beams.at(0).rigid);
  EXPECT_NE(error_of("aircraft:\n  name: a\n  beams:\n" + good_beam + "      rigid: maybe\n" + tail).find("rigid"),
            std::string::npos);
  EXPECT_EQ(error_of("aircraft:\n  name: a\n  wingspan_m: 3\n  beams:\n" + good_beam + tail),
            "case.yaml:3: unknown key 'wingspan_m' in aircraft (allowed here: beams, description, name, nastran_bulk_data, "
            "reference_grid)");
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
  // The new keys: cutoff, stability tolerance, aerodynamics, monitoring
  // stations (the texts add lines from line 11).
  const std::string head = "aircraft:\n  name: a\n  beams:\n" + good_beam + tail;
  auto expect_error = [&](const std::string& added, const std::string& message) {
    const std::string what = error_of(head + added);
    EXPECT_NE(what.find(message), std::string::npos) << "expected '" << message << "' in: " << what;
  };
  expect_error("loads_options: {mode_cutoff_frequency_hz: -5}\n",
               "case.yaml:11: loads_options.mode_cutoff_frequency_hz = -5 must be in (0, 1e12] Hz");
  expect_error("loads_options: {stability_tolerance_per_s: 1}\n",
               "case.yaml:11: loads_options.stability_tolerance_per_s = 1 must be in [0, 0.01] 1/s");
  const std::string stations = "monitoring_stations:\n  - {name: root, beam: w, station_m: 0}\n";
  EXPECT_EQ(read_case_text(head + stations, "case.yaml").monitoring_stations.at(0).name, "root");
  expect_error("monitoring_stations:\n  - {name: root, beam: fin, station_m: 0}\n",
               "case.yaml:12: monitoring_stations[0] 'root': beam = 'fin' is not a beam of the aircraft; beams: w");
  expect_error("monitoring_stations:\n  - {name: tip, beam: w, station_m: 1}\n", "station_m = 1 is outside [0, 1)");
  expect_error(stations + "  - {name: root, beam: w, station_m: 0.5}\n",
               "case.yaml:13: monitoring_stations[1].name = 'root' is already used by monitoring_stations[0]");
  expect_error("monitoring_stations:\n  - {name: r, beam: w, station_m: 0, axes: wind}\n",
               "monitoring_stations[0].axes = 'wind'; allowed: beam");
  EXPECT_EQ(read_case_text(head + "aerodynamics: {method: vortex_lattice}\n", "case.yaml").aerodynamics.method,
            AeroMethod::VortexLattice);
  expect_error("aerodynamics: {method: doublet_lattice}\n",
               "case.yaml:11: aerodynamics.method = 'doublet_lattice'; allowed: strip, vortex_lattice");
  expect_error("aerodynamics: {method: vortex_lattice, chordwise_panels: 2.5}\n",
               "case.yaml:11: aerodynamics.chordwise_panels = 2.5 must be a whole number in [1, 50]");
  expect_error("aerodynamics: {method: vortex_lattice, panels: 4}\n", "unknown key 'panels'");
  expect_error("aerodynamics: {method: vortex_lattice, unsteady: true}\n",
               "aerodynamics.unsteady = true needs method: strip");
  // Issue 15: a key given twice, a CS-25 key left out, a negative point-mass
  // inertia and a chord of 1e-300 were accepted.
  expect_error("loads_options: {time_span_s: 5}\nloads_options: {time_span_s: 1e9}\n",
               "case.yaml:12: key loads_options is given twice (first at line 11); keep one");
  expect_error("loads_options: {time_span_s: 5, time_span_s: 6}\n",
               "case.yaml:11: key loads_options.time_span_s is given twice (first at line 11)");
  const std::string cs25_gust = "gust: {max_landing_mass_kg: 9, max_takeoff_mass_kg: 10, max_zero_fuel_mass_kg: 8}\n";
  const std::string no_altitude = "aircraft:\n  name: a\n  beams:\n" + good_beam +
                                  "flight: {true_airspeed_m_per_s: 100, altitude_m: 0}\n" + cs25_gust;
  EXPECT_NE(error_of(no_altitude).find("missing key gust.max_operating_altitude_m"), std::string::npos)
      << error_of(no_altitude);
  std::string bad_mass = good_beam + "      point_masses:\n        - {station_m: 0.5, mass_kg: 5, inertia_yy_kg_m2: -2}\n";
  EXPECT_NE(error_of("aircraft:\n  name: a\n  beams:\n" + bad_mass + tail)
                .find("point_masses[0].inertia_yy_kg_m2 = -2 must be in [0, 1e9] kg m^2"),
            std::string::npos) << error_of("aircraft:\n  name: a\n  beams:\n" + bad_mass + tail);
  std::string off_beam = good_beam + "      point_masses:\n        - {station_m: 42, mass_kg: 5}\n";
  EXPECT_NE(error_of("aircraft:\n  name: a\n  beams:\n" + off_beam + tail)
                .find("point_masses[0].station_m = 42 is off the beam: allowed [0, 1] m"),
            std::string::npos) << error_of("aircraft:\n  name: a\n  beams:\n" + off_beam + tail);
  std::string thin = good_beam + "      strips: [{span_station_m: 0.5, span_width_m: 1, chord_m: 1.0e-300, lift_slope_per_rad: 5}]\n";
  EXPECT_NE(error_of("aircraft:\n  name: a\n  beams:\n" + thin + tail).find("strips[0]: chord_m = 1e-300 is outside the allowed range [0.001, 100]"),
            std::string::npos) << error_of("aircraft:\n  name: a\n  beams:\n" + thin + tail);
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
  // summed outboard: the same discrete equilibrium, so equal to round-off,
  // with every mass, c.g. offset and inertia of the example (each section a
  // rigid body on its node, turning with every rotation). Only structural
  // damping is left out: its forces are internal, the spring forces do not
  // hold them. The identity is algebraic at each output instant (q'' from
  // the equations at the states), so any integrator's states serve.
  Aircraft a = read_case_file(example());
  a.gust.gradients_m = {40};
  a.gust.up_and_down = false;
  a.options.time_span_s = 0.4;
  a.options.output_rate_hz = 50;
  a.options.structural_damping_ratio = 0;
  a.options.elastic_mode_count = 0;
  a.options.mode_cutoff_frequency_hz = 1e12;  // every mode
  a.options.force_summation_check = true;
  a.options.integrator = Integrator::Discrete;
  bool inertias = false, offsets = false;
  for (const auto& b : a.beams) {
    for (const auto& s : b.sections) {
      inertias = inertias || s.inertia_yy_kg_m2 > 0 || s.inertia_zz_kg_m2 > 0;
      offsets = offsets || s.cg_offset_y_m != 0 || s.cg_offset_z_m != 0;
    }
  }
  ASSERT_TRUE(inertias && offsets) << "the example no longer has what this test is about";
  const AnalysisResult all = analyze(a);
  ASSERT_EQ(all.force_summation_difference.size(), a.beams.size());
  for (std::size_t b = 0; b < a.beams.size(); ++b) {
    EXPECT_LT(all.force_summation_difference[b], 1e-9) << a.beams[b].name;
  }
  // The same identity with unsteady strips: force summation then takes each
  // strip's lagged angle from the Wagner states and the Kussner-filtered gust.
  Aircraft unsteady = a;
  unsteady.aerodynamics.unsteady = true;
  unsteady.options.time_span_s = 0.2;  // the gust's rise
  const AnalysisResult lagged = analyze(unsteady);
  ASSERT_TRUE(lagged.state_space.unsteady);
  for (std::size_t b = 0; b < a.beams.size(); ++b) {
    EXPECT_LT(lagged.force_summation_difference[b], 1e-9) << "unsteady, " << a.beams[b].name;
  }
  // A fin canted 0.5 rad to starboard: a vertical gust then loads it and
  // rolls the aircraft, whose lift the roll turns (force summation turns
  // the trimmed lift, as the linear model's follower stiffness does).
  Aircraft canted = a;
  for (auto& b : canted.beams) {
    if (b.role != BeamRole::VerticalTail) continue;
    const double cant = 0.5, length = b.sections.back().station_m;
    const Eigen::Vector3d axis(std::sin(b.sweep_rad) * std::cos(cant), std::sin(cant), std::cos(b.sweep_rad) * std::cos(cant));
    b.reference_axis_m = {b.attach_m, b.attach_m + length * axis};
    b.sweep_rad = 0;
  }
  const AnalysisResult leaning = analyze(canted);
  // Dynamic root loads: the upright fin carries round-off (its difference
  // is then relative to 1e-3 of the largest beam's), the canted one a share.
  std::size_t fin = 0, wing = 0;
  for (std::size_t b = 0; b < a.beams.size(); ++b) {
    if (a.beams[b].role == BeamRole::VerticalTail) fin = b;
    if (a.beams[b].role == BeamRole::RightWing) wing = b;
  }
  auto largest_root_load = [](const AnalysisResult& r, std::size_t b) { return r.root_histories[0][b].cwiseAbs().maxCoeff(); };
  EXPECT_LT(largest_root_load(all, fin), 1e-9 * largest_root_load(all, wing));
  EXPECT_GT(largest_root_load(leaning, fin), 1e-2 * largest_root_load(leaning, wing));
  for (std::size_t b = 0; b < a.beams.size(); ++b) {
    EXPECT_LT(leaning.force_summation_difference[b], 1e-9) << "canted fin, " << a.beams[b].name;
  }
  // The shipped Nastran aircraft (CONM2s, CBARs, RBE2 arms: the deck's own
  // assembly and load recovery) under the same gust and options.
  Aircraft deck = read_case_file(example_file("stick-aircraft.yaml"));
  ASSERT_TRUE(deck.stick.has_value());
  deck.gust = a.gust;
  deck.options = a.options;
  const AnalysisResult nastran = analyze(deck);
  ASSERT_EQ(nastran.force_summation_difference.size(), deck.beams.size());
  for (std::size_t b = 0; b < deck.beams.size(); ++b) {
    EXPECT_LT(nastran.force_summation_difference[b], 1e-9) << "Nastran aircraft, " << deck.beams[b].name;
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

namespace flexmdo::loads {
namespace {

// A down gust's response is the exact negative of the up gust's (linear,
// from the trimmed state): the sweep integrates one of each pair, and the
// other agrees with its own integration to CVODE's tolerance.
TEST(Bizjet, ADownGustIsTheExactNegativeOfTheUpGust) {
  Aircraft a = read_case_file(example());
  a.gust.gradients_m = {30.0};
  a.gust.up_and_down = true;
  const AnalysisResult r = analyze(a, 1);
  ASSERT_EQ(r.gusts.size(), 2u);
  ASSERT_EQ(r.cvode.size(), 2u);
  EXPECT_GT(r.cvode[0].steps, 100);
  EXPECT_TRUE(r.cvode[1].mirrored);
  EXPECT_EQ(r.cvode[1].steps, 0);
  // Against its own integration: the same to the integrator's tolerance.
  const LinearModel model(a);
  const StateSpace ss = state_space(model, r.trim);
  const Response up = integrate_gust(ss, r.gusts[0], model.airspeed_m_per_s(), {});
  const Response down = integrate_gust(ss, r.gusts[1], model.airspeed_m_per_s(), {});
  const double scale = up.states.cwiseAbs().maxCoeff();
  EXPECT_LT((up.states + down.states).cwiseAbs().maxCoeff(), 1e-9 * scale);
}

// The analysis on two threads is the one-thread analysis bit for bit (the
// model's projections and the gusts split over threads, each product whole
// on one; the sweep's next gust's loads computed on the second thread while
// this gust's are reduced, in a buffer of their own), and a mirrored gust's
// loads, kept as its partner's with the sign flipped where used, are exactly
// the partner's negated.
TEST(Bizjet, TwoThreadsGiveTheOneThreadAnalysisBitForBit) {
  const Aircraft a = read_case_file(example());
  const LinearModel one(a, 1), two(a, 2);
  EXPECT_TRUE(one.mass() == two.mass());
  EXPECT_TRUE(one.stiffness() == two.stiffness());
  EXPECT_TRUE(one.aero_stiffness() == two.aero_stiffness());
  const AnalysisResult r1 = analyze(a, 1), r2 = analyze(a, 2);
  ASSERT_EQ(r1.envelope.size(), r2.envelope.size());
  for (std::size_t s = 0; s < r1.envelope.size(); ++s) {
    for (std::size_t p = 0; p < r1.envelope[s].points.size(); ++p) {
      const auto &x = r1.envelope[s].points[p], &y = r2.envelope[s].points[p];
      EXPECT_EQ(x.value, y.value) << "station " << s << " point " << p;
      EXPECT_TRUE(x.correlated == y.correlated);
      EXPECT_EQ(x.gust, y.gust);
      EXPECT_EQ(x.time_s, y.time_s);
    }
  }
  ASSERT_EQ(r1.root_histories.size(), r1.gusts.size());
  int mirrored = 0;
  for (std::size_t g = 0; g < r1.gusts.size(); ++g) {
    ASSERT_EQ(r1.root_histories[g].size(), r2.root_histories[g].size());
    for (std::size_t b = 0; b < r1.root_histories[g].size(); ++b) {
      EXPECT_TRUE(r1.root_histories[g][b] == r2.root_histories[g][b]) << "gust " << g << " root " << b;
    }
    if (!r1.cvode[g].mirrored) continue;
    ++mirrored;
    ASSERT_GT(g, 0u);
    for (std::size_t b = 0; b < r1.root_histories[g].size(); ++b) {
      EXPECT_TRUE(r1.root_histories[g][b] == -r1.root_histories[g - 1][b]) << "gust " << g << " root " << b;
    }
  }
  EXPECT_GE(mirrored, 1);
}

// The envelope's round-off floor (docs/loads.md, "The envelope's round-off
// floor"). A vertical gust on the symmetric example leaves the lateral loads
// (Fy, Mx, Mz) at zero but for round-off (about 1e-13 of the loads that
// act): their extremes are taken at the sweep's first instant, where those
// of a quantity without
// any dynamic increment (the fuselage's axial force) already are, so their
// correlated loads (design load cases downstream) are those of that
// instant. Independent of round-off: the same aircraft with one section's
// mass changed by 1e-12 of itself has every envelope point at the same gust
// and instant (without the floor, 130 points move).
TEST(Bizjet, SteadyQuantitiesTakeTheFirstInstantAndRoundOffMovesNoEnvelopePoint) {
  Aircraft a = read_case_file(example());
  const AnalysisResult r = analyze(a, 1);
  double force = 0, moment = 0;
  for (std::size_t s = 0; s < r.envelope.size(); ++s) {
    for (const auto& p : r.envelope[s].points) {
      double& scale = p.quantity < 3 ? force : moment;
      scale = std::max(scale, std::abs(p.value));
    }
  }
  ASSERT_GT(force, 1e4);
  ASSERT_GT(moment, 1e5);
  const LinearModel model(a);
  int fuselage_stations = 0;
  std::size_t root = r.envelope.size();  // the aft fuselage's root station
  for (std::size_t s = 0; s < r.envelope.size(); ++s) {
    const LoadStation& st = model.stations()[s];
    if (st.node == 0 && a.beams[static_cast<std::size_t>(st.beam)].role == BeamRole::AftFuselage) root = s;
    if (!is_fuselage(a.beams[static_cast<std::size_t>(st.beam)].role)) continue;
    ++fuselage_stations;
    const auto& pts = r.envelope[s].points;  // max and min of Fx, Fy, Fz, Mx, My, Mz
    const EnvelopePoint& axial = pts[0];
    EXPECT_EQ(axial.gust, 0);
    EXPECT_EQ(axial.time_s, r.time_s.front());
    for (int c : {1, 3, 5}) {
      for (int m = 0; m < 2; ++m) {
        const EnvelopePoint& p = pts[static_cast<std::size_t>(2 * c + m)];
        ASSERT_EQ(p.quantity, c);
        EXPECT_LT(std::abs(p.value), 1e-12 * (c < 3 ? force : moment)) << "station " << s << " quantity " << c;
        EXPECT_EQ(p.gust, 0) << "station " << s << " quantity " << c;
        EXPECT_EQ(p.time_s, r.time_s.front()) << "station " << s << " quantity " << c;
        EXPECT_TRUE(p.correlated == axial.correlated) << "station " << s << " quantity " << c;
      }
    }
  }
  EXPECT_GE(fuselage_stations, 10);
  // The aft fuselage root's vertical shear and pitch moment act: their extremes lie within the gusts.
  ASSERT_LT(root, r.envelope.size());
  for (int p : {4, 5, 8, 9}) EXPECT_GT(r.envelope[root].points[static_cast<std::size_t>(p)].time_s, 0.05) << "point " << p;

  // A change at round-off level moves no envelope point.
  for (auto& b : a.beams) {
    if (b.role == BeamRole::ForeFuselage) b.sections[1].mass_kg *= 1 + 1e-12;
  }
  const AnalysisResult q = analyze(a, 1);
  ASSERT_EQ(q.envelope.size(), r.envelope.size());
  int moved = 0;
  for (std::size_t s = 0; s < r.envelope.size(); ++s) {
    for (std::size_t p = 0; p < r.envelope[s].points.size(); ++p) {
      const auto &x = r.envelope[s].points[p], &y = q.envelope[s].points[p];
      const double scale = x.quantity < 3 ? force : moment;
      if (x.gust != y.gust || x.time_s != y.time_s) ++moved;
      EXPECT_LT(std::abs(x.value - y.value), 1e-9 * scale) << "station " << s << " point " << p;
      EXPECT_LT((x.correlated - y.correlated).cwiseAbs().maxCoeff(), 1e-9 * std::max(force, moment)) << "station " << s << " point " << p;
    }
  }
  EXPECT_EQ(moved, 0);
}

}  // namespace
}  // namespace flexmdo::loads
