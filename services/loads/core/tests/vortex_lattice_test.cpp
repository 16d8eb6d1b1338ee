// The vortex lattice against published numbers: the textbook swept wing
// (Bertin & Smith, Aerodynamics for Engineers, example 7.2: 45 deg sweep,
// aspect ratio 5, taper 1, four horseshoes on the half span,
// C_L_alpha = 3.443 /rad), the elliptic wing against lifting-line theory
// 2 pi A / (A + 2) as A grows, the Trefftz-plane downwash far behind an
// elliptic wing (2 C_L / (pi A)), and the symmetry of the lift.
#include "flexmdo/loads/vortex_lattice.hpp"

#include "flexmdo/util/errors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace flexmdo::loads {
namespace {

using Eigen::Vector3d;

double lift_slope(const VortexLattice& lattice, double area_m2) {
  return lattice.normal_force_per_pressure().sum() / area_m2;  // uniform alpha, planar wing
}

// A swept wing of unit span, constant chord, quarter-chord sweep `sweep`,
// `spanwise` panels on each half, `chordwise` panels along the chord.
VortexLattice swept_wing(double aspect_ratio, double sweep_rad, int spanwise, int chordwise) {
  const double span = 1, chord = span / aspect_ratio;
  std::vector<Vector3d> le;
  std::vector<double> c;
  for (int k = -spanwise; k <= spanwise; ++k) {
    const double y = 0.5 * span * k / spanwise;
    le.emplace_back(std::abs(y) * std::tan(sweep_rad), y, 0.0);
    c.push_back(chord);
  }
  return VortexLattice(surface_panels(le, c, chordwise));
}

// An elliptic wing of span b = 1: c(y) = c0 sqrt(1 - (2y/b)^2), quarter-chord line straight.
VortexLattice elliptic_wing(double aspect_ratio, int spanwise, int chordwise, double* area) {
  const double span = 1, c0 = 4 * span / (M_PI * aspect_ratio);
  std::vector<Vector3d> le;
  std::vector<double> c;
  for (int k = 0; k <= spanwise; ++k) {
    const double y = span * (static_cast<double>(k) / spanwise - 0.5);  // equal spacing, left to right
    const double chord = c0 * std::sqrt(std::max(0.0, 1 - 4 * y * y / (span * span)));
    le.emplace_back(-0.25 * chord, y, 0.0);
    c.push_back(chord);
  }
  *area = M_PI * span * c0 / 4;
  return VortexLattice(surface_panels(le, c, chordwise));
}

TEST(VortexLattice, TheTextbookSweptWingHasTheLiftSlopeOfBertinAndSmith) {
  const double sweep = M_PI / 4;
  const VortexLattice four = swept_wing(5, sweep, 4, 1);
  const double area = 0.2;  // span 1 x chord 0.2
  const double cla = lift_slope(four, area);
  std::printf("  45 deg, A = 5, 4 x 1 panels per half span: C_L_alpha = %.4f /rad (published 3.443)\n", cla);
  EXPECT_NEAR(cla, 3.443, 0.0015);
  EXPECT_NEAR(cla * M_PI / 180, 0.0601, 0.00005);
  // Refined, it falls towards about 3.18 /rad, at first order: each halving
  // of the panel size roughly halves the change.
  double previous = cla, change = 0;
  for (int n : {8, 16, 32, 64}) {
    const double c = lift_slope(swept_wing(5, sweep, n, 4), area);
    std::printf("  %2d x 4 panels per half span: C_L_alpha = %.4f /rad\n", n, c);
    if (change > 0) {
      EXPECT_LT(std::abs(c - previous), 0.6 * change) << n << " panels per half span";
    }
    EXPECT_LT(c, previous);
    change = std::abs(c - previous);
    previous = c;
  }
  EXPECT_NEAR(previous / cla, 0.93, 0.02);
}

TEST(VortexLattice, TheEllipticWingApproachesLiftingLineTheoryAsTheAspectRatioGrows) {
  double last_error = 1e9;
  for (double a : {4.0, 8.0, 16.0, 32.0}) {
    double area = 0;
    const VortexLattice wing = elliptic_wing(a, 40, 4, &area);
    const double cla = lift_slope(wing, area);
    const double lifting_line = 2 * M_PI * a / (a + 2);
    const double error = cla / lifting_line - 1;
    std::printf("  A = %4.0f: C_L_alpha %.4f /rad, lifting line %.4f (%+.2f %%)\n", a, cla, lifting_line, 100 * error);
    EXPECT_LT(error, 0.0);  // lifting-surface theory is below lifting-line theory
    EXPECT_LT(std::abs(error), last_error);
    last_error = std::abs(error);
  }
  EXPECT_LT(last_error, 0.01);
  // Convergence with the panel count at A = 8 (equal spacing): 10 panels
  // within 1.5 % of 160, and 40, 80, 160 within 0.2 % of one another.
  std::vector<double> values;
  for (int n : {10, 40, 80, 160}) {
    double area = 0;
    const VortexLattice wing = elliptic_wing(8, n, 4, &area);
    values.push_back(lift_slope(wing, area));
    std::printf("  A = 8, %3d spanwise x 4 chordwise panels: C_L_alpha %.4f /rad\n", n, values.back());
  }
  EXPECT_NEAR(values[0] / values[3], 1.0, 0.015);
  EXPECT_NEAR(values[1] / values[3], 1.0, 0.002);
  EXPECT_NEAR(values[2] / values[3], 1.0, 0.002);
}

// Chordwise divisions given as fractions (CAERO1's LCHORD): equal ones are
// the NCHORD panels, and uneven ones (fine at the leading edge, as loads
// decks cut them) give the elliptic wing's lift slope of the equal ones
// within 0.5 % (0.02 % here), below lifting-line theory as a lifting
// surface's is.
TEST(VortexLattice, UnevenChordwiseDivisionsKeepTheLiftSlope) {
  const double a = 8;
  double area = 0;
  const VortexLattice equal = elliptic_wing(a, 40, 4, &area);
  // The same planform, panels from fractions.
  auto wing = [&](const std::vector<double>& fractions) {
    std::vector<Vector3d> le;
    std::vector<double> c;
    const double c0 = 4 / (M_PI * a);  // span 1, 40 equal spanwise panels, as elliptic_wing
    for (int k = 0; k <= 40; ++k) {
      const double y = static_cast<double>(k) / 40 - 0.5;
      const double chord = c0 * std::sqrt(std::max(0.0, 1 - 4 * y * y));
      le.emplace_back(-0.25 * chord, y, 0.0);
      c.push_back(chord);
    }
    return VortexLattice(surface_panels(le, c, fractions));
  };
  const VortexLattice same = wing({0.0, 0.25, 0.5, 0.75, 1.0});
  const VortexLattice uneven = wing({0.0, 0.05, 0.2, 0.5, 1.0});
  const double cla = lift_slope(equal, area), cla_same = lift_slope(same, area), cla_uneven = lift_slope(uneven, area);
  const double lifting_line = 2 * M_PI * a / (a + 2);
  std::printf("  A = 8, chordwise 0, .05, .2, .5, 1: C_L_alpha %.4f /rad (equal: %.4f, lifting line %.4f)\n", cla_uneven,
              cla, lifting_line);
  EXPECT_NEAR(cla_same / cla, 1.0, 1e-12);
  EXPECT_LT(cla_uneven, lifting_line);
  EXPECT_NEAR(cla_uneven / cla, 1.0, 0.005);
  EXPECT_THROW(wing({0.0, 0.6, 0.5, 1.0}), InvalidInput);
  EXPECT_THROW(wing({0.1, 0.5, 1.0}), InvalidInput);
}

TEST(VortexLattice, FarBehindAnEllipticWingTheDownwashIsTwiceLiftingLines) {
  // Trefftz plane: epsilon = 2 C_L / (pi A), so d epsilon / d alpha = 2 C_L_alpha / (pi A).
  const double a = 8;
  double area = 0;
  const VortexLattice wing = elliptic_wing(a, 40, 4, &area);
  const double cla = lift_slope(wing, area);
  const int n = wing.size();
  const Eigen::VectorXd gamma = wing.circulation(Eigen::VectorXd::Constant(n, 1.0), 1.0);  // alpha = 1 rad, V = 1
  const Vector3d far(50.0, 0.0, 0.0);  // 50 spans behind, on the centre line, in the wing's plane
  const double downwash = -wing.induced_velocity(far, gamma).z();
  const double expected = 2 * cla / (M_PI * a);
  std::printf("  A = 8, 50 spans behind: d eps/d alpha = %.4f, 2 C_L_alpha / (pi A) = %.4f\n", downwash, expected);
  EXPECT_NEAR(downwash / expected, 1.0, 0.025);  // 40 equal panels: +0.8 %; 160: +2.2 % (the loading is not exactly elliptic)
  // Closer, at a tail 1.5 spans behind, the trailing legs give less and the
  // bound vortex adds: above the wing's own value (half the far one), near the far one.
  const double tail = -wing.induced_velocity(Vector3d(1.5, 0.0, 0.0), gamma).z();
  std::printf("  1.5 spans behind: d eps/d alpha = %.4f\n", tail);
  EXPECT_GT(tail, 0.5 * expected);
  EXPECT_LT(tail, 1.1 * expected);
}

TEST(VortexLattice, LiftIsSymmetricToRoundOff) {
  const VortexLattice wing = swept_wing(5, M_PI / 4, 8, 3);
  const Eigen::VectorXd n = wing.normal_force_per_pressure() * Eigen::VectorXd::Ones(wing.size());
  const int half = wing.size() / 2;
  double worst = 0;
  for (int i = 0; i < half; ++i) {
    // Panel order: spanwise strips from left to right, chordwise within each.
    const int strip = i / 3, chord = i % 3;
    const int mirror = (2 * 8 - 1 - strip) * 3 + chord;
    worst = std::max(worst, std::abs(n(i) - n(mirror)));
  }
  EXPECT_LT(worst, 1e-12 * n.cwiseAbs().maxCoeff());
  EXPECT_GT(n.minCoeff(), 0.0);
}

TEST(VortexLattice, BadGeometryIsNamed) {
  EXPECT_THROW(surface_panels({Vector3d::Zero()}, {1.0}, 1), InvalidInput);
  EXPECT_THROW(surface_panels({Vector3d::Zero(), Vector3d(0, 1, 0)}, {1.0, 1.0}, 0), InvalidInput);
  try {
    surface_panels({Vector3d::Zero(), Vector3d(1, 0, 0)}, {1.0, 1.0}, 1);
    FAIL() << "sections on one stream line were accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("sections 0 and 1 lie on one stream line"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flexmdo::loads
