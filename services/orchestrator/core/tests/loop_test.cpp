// The loop's arithmetic against closed forms: spring-mass frequencies,
// flexibilities, mass bookkeeping, and the convergence test at its limits.
#include "flexmdo/orchestrator/loop.hpp"

#include "flexmdo/util/errors.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace flexmdo::orchestrator;

namespace {

// Two springs k in series from a wall, two masses m: the classic chain.
Eigen::MatrixXd chain_stiffness(double k1, double k2) {
  Eigen::MatrixXd k(2, 2);
  k << k1 + k2, -k2, -k2, k2;
  return k;
}

IterationState state(double mass, double load, std::vector<double> lengths) {
  IterationState s;
  s.structural_mass_kg = mass;
  s.root_loads = {load, load, load, 10 * load, 10 * load, 10 * load};
  s.section_lengths_m = std::move(lengths);
  return s;
}

}  // namespace

TEST(Frequencies, TwoMassChainMatchesClosedForm) {
  const double k = 4.0e5, m = 12.0;
  const auto f = natural_frequencies_hz(chain_stiffness(k, k), m * Eigen::MatrixXd::Identity(2, 2), 2);
  // omega^2 = (3 -+ sqrt 5) / 2 k / m
  const double w1 = std::sqrt((3 - std::sqrt(5.0)) / 2 * k / m), w2 = std::sqrt((3 + std::sqrt(5.0)) / 2 * k / m);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_NEAR(f[0], w1 / (2 * M_PI), 1e-10 * f[0]);
  EXPECT_NEAR(f[1], w2 / (2 * M_PI), 1e-10 * f[1]);
}

TEST(StructureChange, FlexibilityAndFrequencyChangeOfAStifferSpring) {
  // One spring 4 % stiffer: flexibility 1/k falls by 1 - 1/1.04; sqrt(k) frequency up by sqrt(1.04) - 1.
  Eigen::MatrixXd k0(1, 1), k1(1, 1), m(1, 1);
  k0 << 1e6;
  k1 << 1.04e6;
  m << 3.0;
  const auto c = structure_change(natural_frequencies_hz(k0, m, 1), natural_frequencies_hz(k1, m, 1), k0, k1, 1);
  EXPECT_NEAR(c.frequency_change, std::sqrt(1.04) - 1, 1e-12);
  EXPECT_NEAR(c.stiffness_change, 1 - 1 / 1.04, 1e-12);
  EXPECT_DOUBLE_EQ(c.change(), c.stiffness_change);
  // In the chain, stiffening the outer spring changes the tip flexibility
  // 1/k1 + 1/k2 but not the flexibility at the first mass, 1/k1.
  const auto d = structure_change({}, {}, chain_stiffness(1e6, 1e6), chain_stiffness(1e6, 2e6), 4);
  EXPECT_NEAR(d.stiffness_change, (2e-6 - 1.5e-6) / 2e-6, 1e-12);
  EXPECT_EQ(d.frequency_change, 0.0);
  EXPECT_NEAR(structure_change({}, {}, chain_stiffness(1e6, 1e6), chain_stiffness(1e6, 2e6), 4, {0}).stiffness_change, 0.0, 1e-14);
  EXPECT_THROW(structure_change({}, {}, k0, chain_stiffness(1, 1), 1), flexmdo::InvalidInput);
}

TEST(MatrixCheck, DefiniteSemiDefiniteAndIndefinite) {
  const Eigen::MatrixXd m = Eigen::MatrixXd::Identity(2, 2);
  const auto held = check_matrices(chain_stiffness(1e6, 1e6), m);
  EXPECT_TRUE(held.stiffness_ok && held.mass_ok) << held.message;
  EXPECT_NEAR(held.min_stiffness_eigenvalue_ratio, (3 - std::sqrt(5.0)) / (3 + std::sqrt(5.0)), 1e-12);
  EXPECT_EQ(held.message.rfind("K positive definite (", 0), 0u) << held.message;  // a held chain: definite
  const auto free = check_matrices(chain_stiffness(0, 1e6), m);  // a free-free pair: a rigid mode
  EXPECT_TRUE(free.stiffness_ok) << free.message;
  EXPECT_NEAR(free.min_stiffness_eigenvalue_ratio, 0, 1e-12);
  EXPECT_EQ(free.message.rfind("K positive semi-definite (", 0), 0u) << free.message;
  const auto negative = check_matrices(chain_stiffness(-1e6, 1e6), m);
  EXPECT_FALSE(negative.stiffness_ok);
  EXPECT_NE(negative.message.find("NOT positive semi-definite"), std::string::npos);
  Eigen::MatrixXd singular_mass = m;
  singular_mass(1, 1) = 0;
  EXPECT_FALSE(check_matrices(chain_stiffness(1e6, 1e6), singular_mass).mass_ok);
  Eigen::MatrixXd asymmetric = chain_stiffness(1e6, 1e6);
  asymmetric(0, 1) *= 1.01;
  EXPECT_FALSE(check_matrices(asymmetric, m).stiffness_ok);
  Eigen::MatrixXd nan = m;
  nan(0, 0) = std::nan("");
  EXPECT_FALSE(check_matrices(chain_stiffness(1, 1), nan).mass_ok);
}

TEST(Mass, CombinedHeaveMassIsBeamMinusStructurePlusCondensed) {
  // Two stations, rows TZ at 0 and 2: the heave mass is the sum of those entries.
  Eigen::MatrixXd own = Eigen::MatrixXd::Zero(4, 4), cond = Eigen::MatrixXd::Zero(4, 4);
  own.diagonal() << 600, 50, 400, 20;
  own(0, 2) = own(2, 0) = 10;
  cond.diagonal() << 15, 1, 12, 0.5;
  const std::vector<int> heave = {0, 2};
  EXPECT_DOUBLE_EQ(heave_mass_kg(own, heave), 1020);
  const Eigen::MatrixXd total = combine_mass(own, heave, 120, cond);
  EXPECT_NEAR(heave_mass_kg(total, heave), 1020 - 120 + 27, 1e-9);
  EXPECT_NEAR(total(1, 1), 50 * (1 - 120.0 / 1020) + 1, 1e-12);
  EXPECT_THROW(combine_mass(own, heave, 1020, cond), flexmdo::InvalidInput);
  EXPECT_THROW(combine_mass(own, heave, -1, cond), flexmdo::InvalidInput);
  EXPECT_THROW(combine_mass(own, heave, 0, Eigen::MatrixXd::Zero(2, 2)), flexmdo::InvalidInput);
}

TEST(Convergence, EachCriterionAtItsTolerance) {
  StudyOptions o;
  o.mass_tolerance = 0.01;
  o.root_load_tolerance = 0.02;
  o.layout_tolerance_m = 0.05;
  const auto a = state(100, 1000, {3.5, 3.6});
  EXPECT_TRUE(check_convergence(a, a, o).converged);
  // Mass: 0.9 % converged, 1.1 % not.
  EXPECT_TRUE(check_convergence(a, state(100.9, 1000, {3.5, 3.6}), o).converged);
  const auto heavy = check_convergence(a, state(101.2, 1000, {3.5, 3.6}), o);
  EXPECT_FALSE(heavy.converged);
  EXPECT_NEAR(heavy.mass_change, 1.2 / 101.2, 1e-12);
  // Root loads: one moment 3 % off.
  auto b = a;
  b.root_loads.my_N_m *= 1.03;
  const auto loads = check_convergence(a, b, o);
  EXPECT_FALSE(loads.converged);
  EXPECT_NEAR(loads.root_load_change, 0.03 / 1.03, 1e-12);
  // A load near zero is measured against 5 % of the largest of its group, not itself.
  auto c = a, d = a;
  c.root_loads.fx_N = 0;
  d.root_loads.fx_N = 0.5;  // 0.5 N against 5 % of 1000 N: 1 %
  EXPECT_TRUE(check_convergence(c, d, o).converged);
  // Layout: a length change of 6 cm, and a changed section count.
  EXPECT_FALSE(check_convergence(a, state(100, 1000, {3.44, 3.66}), o).layout_stable);
  const auto count = check_convergence(a, state(100, 1000, {7.1}), o);
  EXPECT_FALSE(count.layout_stable);
  EXPECT_TRUE(std::isinf(count.layout_change_m));
  EXPECT_NE(count.summary.find("section count 2 -> 1"), std::string::npos) << count.summary;
}

TEST(Convergence, TwoDesignsInTurnAreTold) {
  StudyOptions o;  // mass 1 %, layout 2 cm
  // The kinked-wing example's sandwich loop: 49.13, 41.48, 49.17 kg, one
  // section; the loads each design was sized for are the other's.
  auto heavy = state(49.13, 1.904e5, {7.1}), light = state(41.48, 1.887e5, {7.1}), again = state(49.17, 1.904e5, {7.1});
  EXPECT_TRUE(designs_alternate(heavy, light, again, o));
  // The loads do not enter: the same with the loads 5 % apart.
  again.root_loads.my_N_m *= 1.05;
  EXPECT_TRUE(designs_alternate(heavy, light, again, o));
  // Converging, not alternating: the last design is the same as well.
  EXPECT_FALSE(designs_alternate(heavy, state(49.3, 1.9e5, {7.1}), again, o));
  // Still moving: 1.2 % from two iterations before.
  EXPECT_FALSE(designs_alternate(heavy, light, state(49.13 * 1.012, 1.9e5, {7.1}), o));
  // The layout counts: the same mass in another layout is another design.
  EXPECT_FALSE(designs_alternate(state(80, 1e5, {3.5, 3.6}), state(79, 1e5, {3.5, 3.6}), state(80, 1e5, {3.5, 3.65}), o));
  EXPECT_TRUE(designs_alternate(state(80, 1e5, {3.5, 3.6}), state(80, 1e5, {7.1}), state(80, 1e5, {3.5, 3.61}), o));
}

TEST(Options, ValidationNamesKeyAndRange) {
  StudyOptions o;
  o.mass_tolerance = 1.5;
  try {
    validate(o, "case.yaml");
    FAIL();
  } catch (const flexmdo::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("study.mass_tolerance = 1.5 is outside (0, 1)"), std::string::npos) << e.what();
  }
  o = {};
  o.max_iterations = 0;
  EXPECT_THROW(validate(o, "case.yaml"), flexmdo::InvalidInput);
  o = {};
  EXPECT_NO_THROW(validate(o, "case.yaml"));
}

TEST(Decide, TheLoopsTransitions) {
  StudyOptions o;
  o.max_iterations = 4;
  o.loads_reuse_tolerance = 0.005;
  IterationOutcome x;
  x.iteration = 1;
  x.matrix_message = "K positive definite";
  // Converged and stable: stop.
  x.converged = true;
  auto d = decide(x, o);
  EXPECT_TRUE(d.stop);
  EXPECT_EQ(d.verdict, Verdict::Converged);
  EXPECT_EQ(d.message, "converged in 2 iterations");
  // Converged, closed loop unstable: stop, unstable, and why.
  x.closed_loop_stable = false;
  d = decide(x, o);
  EXPECT_EQ(d.verdict, Verdict::Unstable);
  EXPECT_NE(d.message.find("closed loop has an eigenvalue with a positive real part"), std::string::npos);
  x.closed_loop_stable = true;
  // Not converged: the loads again when the structure changed enough, else reused.
  x.converged = false;
  x.structure_change = 0.02;
  d = decide(x, o);
  EXPECT_FALSE(d.stop);
  EXPECT_FALSE(d.reuse_loads);
  x.structure_change = 0.004;
  d = decide(x, o);
  EXPECT_FALSE(d.stop);
  EXPECT_TRUE(d.reuse_loads);
  // The last iteration: stop, not converged; with bad matrices, unstable.
  x.iteration = 3;
  d = decide(x, o);
  EXPECT_TRUE(d.stop);
  EXPECT_EQ(d.verdict, Verdict::NotConverged);
  EXPECT_EQ(d.message, "not converged after study.max_iterations = 4 iterations");
  x.matrices_ok = false;
  x.matrix_message = "M has a negative eigenvalue";
  d = decide(x, o);
  EXPECT_EQ(d.verdict, Verdict::Unstable);
  EXPECT_EQ(d.message, "not converged after study.max_iterations = 4 iterations; and NOT stable: M has a negative eigenvalue");
}
