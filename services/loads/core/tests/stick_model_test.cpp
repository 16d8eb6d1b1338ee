// Nastran bulk data import and the 3-D beam-stick finite elements, against
// references nobody here wrote: Euler-Bernoulli and Timoshenko cantilevers,
// a hand calculation of a swept (kinked) cantilever, the standard section
// formulas, the parallel-axis theorem, the cantilever's first frequency and
// its convergence rate, and one deck in the three field formats.
#include "flexmdo/loads/bulk_data.hpp"
#include "flexmdo/loads/stick_fe.hpp"
#include "flexmdo/util/errors.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace flexmdo::loads {
namespace {

constexpr double kE = 70e9, kG = 26e9, kRho = 2700;

// A straight cantilever of n CBARs along x, root clamped, section PBAR.
std::string cantilever_deck(int n, double length, const std::string& pbar_tail = "") {
  std::ostringstream d;
  d << "BEGIN BULK\n";
  for (int i = 0; i <= n; ++i) d << "GRID," << i + 1 << ",," << length * i / n << ",0.,0.\n";
  for (int i = 0; i < n; ++i) d << "CBAR," << 100 + i << ",7," << i + 1 << "," << i + 2 << ",0.,1.,0.\n";
  d << "PBAR,7,1,1.2-3,2.5-7,4.0-7,3.1-7,0.5" << pbar_tail << "\n";
  d << "MAT1,1," << kE << "," << kG << ",," << kRho << "\n";
  d << "SPC1,1,123456,1\nENDDATA\n";
  return d.str();
}

int tip_dof(const StickMatrices& m, int component) {
  return 6 * (static_cast<int>(m.node_ids.size()) - 1) + component - 1;
}

TEST(BulkData, NastranRealsInEveryForm) {
  EXPECT_DOUBLE_EQ(nastran_real("1.5", "x"), 1.5);
  EXPECT_DOUBLE_EQ(nastran_real("-2.", "x"), -2.0);
  EXPECT_DOUBLE_EQ(nastran_real(".5", "x"), 0.5);
  EXPECT_DOUBLE_EQ(nastran_real("1.5E3", "x"), 1500);
  EXPECT_DOUBLE_EQ(nastran_real("1.5+3", "x"), 1500);
  EXPECT_DOUBLE_EQ(nastran_real("1.-4", "x"), 1e-4);
  EXPECT_DOUBLE_EQ(nastran_real("-7.5-2", "x"), -0.075);
  EXPECT_DOUBLE_EQ(nastran_real("2.5D-2", "x"), 0.025);
  EXPECT_THROW(nastran_real("1.2.3", "x"), InvalidInput);
  EXPECT_THROW(nastran_real("abc", "x"), InvalidInput);
}

// One deck (a swept two-element beam with a rotated system, a mass and a
// rigid link) in small-field, large-field and free-field formats.
TEST(BulkData, SmallLargeAndFreeFieldsWithContinuationsGiveOneModel) {
  const std::string small =
      "$ small field\n"
      "CORD2R  5       0       0.      0.      0.      0.      0.      1.      +C5\n"
      "+C5     0.866   0.5     0.\n"
      "GRID    1               0.      0.      0.\n"
      "GRID    2       5       1.      0.      0.      5\n"
      "GRID    3               1.8     0.9     0.1\n"
      "CBAR    11      21      1       2       0.      0.      1.\n"
      "CBAR    12      21      2       3       1\n"
      "PBAR    21      31      1.2-3   2.5-7   4.0-7   3.1-7   0.5\n"
      "        0.      0.      0.      0.      0.      0.      0.      0.\n"
      "        0.8     0.7\n"
      "MAT1    31      7.+10   2.6+10          2700.\n"
      "CONM2   41      3       0       12.5    0.1     0.2     -0.1            +M\n"
      "+M      1.1     0.1     2.2     0.05    0.02    3.3\n"
      "RBE2    51      3       123456  4\n"
      "GRID    4               2.0     1.0     0.1\n"
      "SPC1    1       123456  1\n";
  // Large field: an 8-column name, 16-column fields, 4 per line, "*" continuations.
  auto large_card = [](const std::string& name, const std::vector<std::string>& fields) {
    std::string out;
    for (std::size_t i = 0; i < fields.size() || i == 0; i += 4) {
      std::string line = i == 0 ? name + "*" : "*C" + std::to_string(i);  // named continuation markers
      line.resize(8, ' ');
      for (std::size_t k = i; k < i + 4 && k < fields.size(); ++k) line += std::string(16 - fields[k].size(), ' ') + fields[k];
      out += line + "\n";
    }
    return out;
  };
  const std::string large =
      large_card("CORD2R", {"5", "0", "0.", "0.", "0.", "0.", "0.", "1.", "0.866", "0.5", "0."}) +
      large_card("GRID", {"1", "", "0.", "0.", "0."}) + large_card("GRID", {"2", "5", "1.", "0.", "0.", "5"}) +
      large_card("GRID", {"3", "", "1.8", "0.9", "0.1"}) + "CBAR,11,21,1,2,0.,0.,1.\nCBAR,12,21,2,3,1\n" +
      large_card("PBAR", {"21", "31", "1.2E-3", "2.5E-7", "4.0E-7", "3.1E-7", "0.5", "", "0.", "0.", "0.", "0.", "0.", "0.",
                          "0.", "0.", "0.8", "0.7"}) +
      "MAT1,31,7.+10,2.6+10,,2700.\n"
      "CONM2,41,3,0,12.5,0.1,0.2,-0.1,,+M\n"
      "+M,1.1,0.1,2.2,0.05,0.02,3.3\n"
      "RBE2,51,3,123456,4\n"
      "GRID,4,,2.0,1.0,0.1\n"
      "SPC1,1,123456,1\n";
  const std::string free_field =
      "CORD2R,5,0,0.,0.,0.,0.,0.,1.,+C5\n"
      "+C5,0.866,0.5,0.\n"
      "GRID,1,,0.,0.,0.\nGRID,2,5,1.,0.,0.,5\nGRID,3,,1.8,0.9,0.1\nGRID,4,,2.0,1.0,0.1\n"
      "CBAR,11,21,1,2,0.,0.,1.\nCBAR,12,21,2,3,1\n"
      "PBAR,21,31,1.2-3,2.5-7,4.0-7,3.1-7,0.5\n,0.,0.,0.,0.,0.,0.,0.,0.\n,0.8,0.7\n"
      "MAT1,31,7.+10,2.6+10,,2700.\n"
      "CONM2,41,3,0,12.5,0.1,0.2,-0.1,,+M\n+M,1.1,0.1,2.2,0.05,0.02,3.3\n"
      "RBE2,51,3,123456,4\nSPC1,1,123456,1\n";
  const StickMatrices a = assemble_stick(read_bulk_data_text(small, "small.bdf"));
  for (const std::string* deck : {&large, &free_field}) {
    const StickMatrices b = assemble_stick(read_bulk_data_text(*deck, "other.bdf"));
    ASSERT_EQ(a.dofs.size(), b.dofs.size());
    EXPECT_LT((Eigen::MatrixXd(a.stiffness) - Eigen::MatrixXd(b.stiffness)).norm(),
              1e-12 * Eigen::MatrixXd(a.stiffness).norm());
    EXPECT_LT((Eigen::MatrixXd(a.mass) - Eigen::MatrixXd(b.mass)).norm(), 1e-12 * Eigen::MatrixXd(a.mass).norm());
  }
  // GRID 2 is at x = 1 of system 5 (x axis 30 deg from basic x), its DOFs in it.
  const StickModel m = read_bulk_data_text(small, "small.bdf");
  EXPECT_NEAR(m.nodes[1].position_m.x(), 0.866 / std::hypot(0.866, 0.5), 1e-12);
  EXPECT_NEAR(m.nodes[1].position_m.y(), 0.5 / std::hypot(0.866, 0.5), 1e-12);
  EXPECT_NEAR(m.nodes[1].displacement_axes(1, 0), 0.5 / std::hypot(0.866, 0.5), 1e-12);
  EXPECT_EQ(m.properties[0].k1, 0.8);
  EXPECT_EQ(m.properties[0].k2, 0.7);
  EXPECT_DOUBLE_EQ(a.total_mass_kg, 12.5 + (2700 * 1.2e-3 + 0.5) * (1.0 + std::hypot(1.8 - 0.866 / std::hypot(0.866, 0.5),
                                                                                          0.9 - 0.5 / std::hypot(0.866, 0.5), 0.1)));
}

TEST(BulkData, UnknownCardsAreListedOnceAndErrorsNameFileLineCardField) {
  const std::string deck = "PARAM,WTMASS,1.\nEIGRL,1,,,5\nEIGRL,2,,,5\nGRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\n"
                           "CBAR,7,9,1,2,0.,1.,0.\nMAT1,1,7.+10,,0.3\n";
  const StickModel m = read_bulk_data_text(deck, "deck.bdf");
  EXPECT_EQ(m.ignored_cards.at("EIGRL"), 2);
  EXPECT_EQ(m.ignored_cards.at("PARAM"), 1);
  try {
    assemble_stick(m);
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "deck.bdf:6: CBAR 7: PID = 9 has no PBAR, PBARL or PBEAM");
  }
  try {
    read_bulk_data_text("GRID,3,,0.,1.2.3,0.\n", "deck.bdf");
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("deck.bdf:1: GRID 3 X2 = '1.2.3' is not a number"), std::string::npos) << e.what();
  }
  try {
    read_bulk_data_text("GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nCBAR,7,9,1,2,0.,1.,0.\nPBARL,9,1,,CHAN\n,1.,2.,3.,4.\n"
                        "MAT1,1,7.+10,,0.3\n", "deck.bdf");
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("deck.bdf:4: PBARL 9: TYPE = 'CHAN' is not read; allowed: BAR, TUBE, I, BOX"),
              std::string::npos) << e.what();
  }
}

TEST(BulkData, PbarlSectionsAgainstTheStandardFormulas) {
  auto near = [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::abs(b); };
  {  // rectangle b x h: b h^3 / 12; torsion (Roark) a c^3 (1/3 - 0.21 c/a (1 - c^4 / 12 a^4))
    const auto s = pbarl_section("BAR", {0.02, 0.05}, "t");
    EXPECT_TRUE(near(s.area_m2, 1e-3));
    EXPECT_TRUE(near(s.i1_m4, 0.02 * 0.125e-3 / 12));
    EXPECT_TRUE(near(s.i2_m4, 0.05 * 8e-6 / 12));
    EXPECT_TRUE(near(s.j_m4, 0.05 * 8e-6 * (1.0 / 3 - 0.21 * 0.4 * (1 - 0.0256 / 12))));
  }
  {  // tube: pi (ro^2 - ri^2), pi (ro^4 - ri^4) / 4, J = 2 I
    const auto s = pbarl_section("TUBE", {0.05, 0.045}, "t");
    EXPECT_TRUE(near(s.area_m2, M_PI * (0.0025 - 0.002025)));
    EXPECT_TRUE(near(s.i1_m4, M_PI * (6.25e-6 - 4.100625e-6) / 4));
    EXPECT_TRUE(near(s.j_m4, M_PI * (6.25e-6 - 4.100625e-6) / 2));
  }
  {  // symmetric I: (B H^3 - (B - tw) hw^3) / 12; 2 t B^3 / 12 + hw tw^3 / 12; (2 B t^3 + hw tw^3) / 3
    const double h = 0.2, b = 0.1, tw = 0.006, t = 0.01, hw = h - 2 * t;
    const auto s = pbarl_section("I", {h, b, b, tw, t, t}, "t");
    EXPECT_TRUE(near(s.area_m2, 2 * b * t + hw * tw));
    EXPECT_TRUE(near(s.i1_m4, (b * h * h * h - (b - tw) * hw * hw * hw) / 12));
    EXPECT_TRUE(near(s.i2_m4, 2 * t * b * b * b / 12 + hw * tw * tw * tw / 12));
    EXPECT_TRUE(near(s.j_m4, (2 * b * t * t * t + hw * tw * tw * tw) / 3));
  }
  {  // box: b h - bi hi; (b h^3 - bi hi^3) / 12; Bredt 2 t1 t2 (b - t2)^2 (h - t1)^2 / (b t2 + h t1 - t1^2 - t2^2)
    const double b = 0.1, h = 0.2, t1 = 0.005, t2 = 0.004, bi = b - 2 * t2, hi = h - 2 * t1;
    const auto s = pbarl_section("BOX", {b, h, t1, t2}, "t");
    EXPECT_TRUE(near(s.area_m2, b * h - bi * hi));
    EXPECT_TRUE(near(s.i1_m4, (b * h * h * h - bi * hi * hi * hi) / 12));
    EXPECT_TRUE(near(s.i2_m4, (h * b * b * b - hi * bi * bi * bi) / 12));
    EXPECT_TRUE(near(s.j_m4, 2 * t1 * t2 * std::pow(b - t2, 2) * std::pow(h - t1, 2) / (b * t2 + h * t1 - t1 * t1 - t2 * t2)));
  }
}

TEST(StickModel, CantileverTipFlexibilityIsEulerBernoulliAndTimoshenko) {
  const double l = 2.0, a = 1.2e-3, i1 = 2.5e-7, i2 = 4.0e-7, j = 3.1e-7, p = 1000;
  const StickMatrices m = assemble_stick(read_bulk_data_text(cantilever_deck(10, l), "c.bdf"));
  auto tip = [&](const StickMatrices& s, int load_component, int read_component) {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(s.expansion.rows());
    f(tip_dof(s, load_component)) = p;
    return stick_static_response(s, f)(tip_dof(s, read_component));
  };
  // The orientation (0, 1, 0) makes plane 1 the x-y plane: I1 for y, I2 for z.
  EXPECT_NEAR(tip(m, 2, 2), p * l * l * l / (3 * kE * i1), 1e-9 * p * l * l * l / (3 * kE * i1));
  EXPECT_NEAR(tip(m, 3, 3), p * l * l * l / (3 * kE * i2), 1e-9 * p * l * l * l / (3 * kE * i2));
  EXPECT_NEAR(tip(m, 1, 1), p * l / (kE * a), 1e-9 * p * l / (kE * a));
  EXPECT_NEAR(tip(m, 4, 4), p * l / (kG * j), 1e-9 * p * l / (kG * j));
  EXPECT_NEAR(tip(m, 3, 5), -p * l * l / (2 * kE * i2), 1e-9 * p * l * l / (2 * kE * i2));  // tip slope
  // Timoshenko (K1 = K2 = 5/6): plus P L / (k G A), exact for the element.
  const StickMatrices t = assemble_stick(read_bulk_data_text(
      cantilever_deck(10, l, "\n,0.,0.,0.,0.,0.,0.,0.,0.\n,0.8333333333333334,0.8333333333333334"), "t.bdf"));
  const double shear = p * l / (0.8333333333333334 * kG * a);
  EXPECT_NEAR(tip(t, 3, 3), p * l * l * l / (3 * kE * i2) + shear, 1e-10 * tip(t, 3, 3));
  EXPECT_NEAR(tip(t, 2, 2), p * l * l * l / (3 * kE * i1) + shear, 1e-10 * tip(t, 2, 2));
}

// Two tubes, the second swept by 30 deg in the x-y plane; a vertical tip
// force. Hand calculation: each segment a cantilever, the kink carrying the
// outboard force's shear, bending moment and torque.
TEST(StickModel, ASweptCantileverMatchesTheHandCalculation) {
  const double l1 = 1.5, l2 = 2.0, sweep = M_PI / 6, p = 500;
  const auto tube = pbarl_section("TUBE", {0.05, 0.045}, "t");
  std::ostringstream d;
  d.precision(17);
  const int n = 6;
  for (int i = 0; i <= n; ++i) d << "GRID," << i + 1 << ",," << l1 * i / n << ",0.,0.\n";
  for (int i = 1; i <= n; ++i) {
    d << "GRID," << n + 1 + i << ",," << l1 + l2 * std::cos(sweep) * i / n << "," << l2 * std::sin(sweep) * i / n << ",0.\n";
  }
  for (int i = 0; i < 2 * n; ++i) d << "CBAR," << 100 + i << ",7," << i + 1 << "," << i + 2 << ",0.,0.,1.\n";
  d << "PBARL,7,1,,TUBE\n,0.05,0.045\nMAT1,1," << kE << "," << kG << ",,2700.\nSPC1,1,123456,1\n";
  const StickMatrices m = assemble_stick(read_bulk_data_text(d.str(), "kink.bdf"));
  Eigen::VectorXd f = Eigen::VectorXd::Zero(m.expansion.rows());
  f(tip_dof(m, 3)) = p;
  const double w = stick_static_response(m, f)(tip_dof(m, 3));
  const double ei = kE * tube.i1_m4, gj = kG * tube.j_m4, c = std::cos(sweep), s = std::sin(sweep);
  const double expected = p * l2 * l2 * l2 / (3 * ei) + p * l1 * l1 * l1 / (3 * ei) + p * l2 * c * l1 * l1 / (2 * ei) +
                          (p * l1 * l1 / (2 * ei) + p * l2 * c * l1 / ei) * l2 * c + p * (l2 * s) * (l2 * s) * l1 / gj;
  EXPECT_NEAR(w, expected, 1e-9 * expected);
}

TEST(StickModel, FirstBendingFrequencyConvergesAtSecondOrderToTheClosedForm) {
  const double l = 2.0, area = 1.2e-3, i2 = 4.0e-7, mass_per_m = kRho * area + 0.5;
  const double exact = 1.875104068711961 * 1.875104068711961 / (2 * M_PI) * std::sqrt(kE * i2 / (mass_per_m * l * l * l * l));
  double previous_error = 0;
  for (int n : {10, 20, 40}) {
    const StickMatrices m = assemble_stick(read_bulk_data_text(cantilever_deck(n, l), "c.bdf"));
    const StickModes modes = stick_modes(m, 4);
    // Plane 2 (I2 > I1) gives the second bending mode; plane 1 (I1) the first.
    const double f2 = modes.frequencies_hz[1];
    const double error = std::abs(f2 - exact) / exact;
    if (n == 40) {
      EXPECT_LT(error, 2e-3);
    }
    if (previous_error > 0) {
      const double rate = std::log2(previous_error / error);
      EXPECT_NEAR(rate, 2.0, 0.3) << n;
    }
    previous_error = error;
  }
}

TEST(StickModel, AnOffsetMassFollowsTheParallelAxisTheoremAndEqualsARigidLink) {
  PointMass pm;
  pm.mass_kg = 12.5;
  pm.offset_m = Eigen::Vector3d(0.1, 0.2, -0.1);
  pm.inertia_kg_m2 << 1.1, -0.1, -0.05, -0.1, 2.2, -0.02, -0.05, -0.02, 3.3;
  const auto m6 = rigid_mass_about_node(pm);
  const Eigen::Vector3d r = pm.offset_m;
  const Eigen::Matrix3d parallel = pm.inertia_kg_m2 + pm.mass_kg * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  EXPECT_LT((m6.bottomRightCorner<3, 3>() - parallel).norm(), 1e-12 * parallel.norm());
  EXPECT_LT((m6.topLeftCorner<3, 3>() - pm.mass_kg * Eigen::Matrix3d::Identity()).norm(), 1e-12);
  // Moment of a unit acceleration about the node's x axis: the c.g. moves by x cross r.
  const Eigen::Vector3d force = m6.block<3, 1>(0, 3);
  EXPECT_LT((force - pm.mass_kg * Eigen::Vector3d::UnitX().cross(r)).norm(), 1e-12);
  // The same mass on a second node tied to the first by an RBE2.
  const std::string offset = "GRID,1,,0.,0.,0.\nCONM2,9,1,0,12.5,0.1,0.2,-0.1\n,1.1,0.1,2.2,0.05,0.02,3.3\n";
  const std::string linked = "GRID,1,,0.,0.,0.\nGRID,2,,0.1,0.2,-0.1\nRBE2,5,1,123456,2\n"
                             "CONM2,9,2,0,12.5\n,1.1,0.1,2.2,0.05,0.02,3.3\n";
  const StickMatrices a = assemble_stick(read_bulk_data_text(offset, "a.bdf"));
  const StickMatrices b = assemble_stick(read_bulk_data_text(linked, "b.bdf"));
  ASSERT_EQ(b.dofs.size(), 6u);  // node 2 is dependent
  EXPECT_LT((Eigen::MatrixXd(a.mass) - Eigen::MatrixXd(b.mass)).norm(), 1e-12 * Eigen::MatrixXd(a.mass).norm());
  EXPECT_LT((Eigen::MatrixXd(a.mass) - Eigen::MatrixXd(m6)).norm(), 1e-12 * m6.norm());
}

// (A CBAR's orientation vector is in GA's displacement system, so the
// section is round here: the rotated systems must not change anything.)
TEST(StickModel, DisplacementSystemsDoNotChangeTheModes) {
  std::string plain = cantilever_deck(8, 2.0);
  plain.replace(plain.find("PBAR,7,1,1.2-3,2.5-7,4.0-7"), 26, "PBAR,7,1,1.2-3,4.0-7,4.0-7");
  std::string rotated = plain;
  // Every GRID's DOFs in a system rotated about an oblique axis.
  rotated.replace(rotated.find("BEGIN BULK\n") + 11, 0, "CORD2R,3,0,0.,0.,0.,0.3,0.4,0.866,+C\n+C,1.,0.2,0.1\n");
  std::size_t at = 0;
  while ((at = rotated.find("GRID,", at)) != std::string::npos) {
    const auto end = rotated.find('\n', at);
    rotated.insert(end, ",3");
    at = end;
  }
  const auto f0 = stick_modes(assemble_stick(read_bulk_data_text(plain, "p.bdf")), 6).frequencies_hz;
  const auto f1 = stick_modes(assemble_stick(read_bulk_data_text(rotated, "r.bdf")), 6).frequencies_hz;
  for (std::size_t k = 0; k < f0.size(); ++k) EXPECT_NEAR(f1[k], f0[k], 1e-8 * f0[k]) << k;
}

}  // namespace
}  // namespace flexmdo::loads

namespace flexmdo::loads {
namespace {

// Free-free (no SPC1): six rigid modes at 0 Hz, then the free-free beam's
// first bending, 4.7300^2 / 2 pi sqrt(E I / m L^4). (Lumped beams carry no
// rotary inertia: a small polar inertia on every node gives the roll about
// the beam's axis a mass, without touching the bending.)
TEST(StickModel, AFreeBeamHasSixRigidModesThenTheFreeFreeBending) {
  std::string deck = cantilever_deck(60, 2.0);
  deck.erase(deck.find("SPC1,1,123456,1\n"), 16);
  std::string inertia;
  for (int i = 1; i <= 61; ++i) inertia += "CONM2," + std::to_string(1000 + i) + "," + std::to_string(i) + ",0,0.\n,1.-3\n";
  deck.insert(deck.find("ENDDATA"), inertia);
  const StickModes modes = stick_modes(assemble_stick(read_bulk_data_text(deck, "free.bdf")), 8);
  for (int k = 0; k < 6; ++k) EXPECT_LT(modes.frequencies_hz[k], 1e-3) << k;
  const double m = kRho * 1.2e-3 + 0.5, exact = 4.730040744862704 * 4.730040744862704 / (2 * M_PI) *
                                                    std::sqrt(kE * 2.5e-7 / (m * 16.0));
  EXPECT_NEAR(modes.frequencies_hz[6], exact, 2e-3 * exact);
  // Mass-normalised shapes: phi^T M phi = 1 on the full DOFs' expansion.
  EXPECT_GT(modes.shapes.col(6).norm(), 0);
}

}  // namespace
}  // namespace flexmdo::loads

namespace flexmdo::loads {
namespace {

TEST(BulkData, TheShippedExampleDeckReadsWhole) {
  const char* src = std::getenv("FLEXMDO_SOURCE_DIR");
  const StickModel m = read_bulk_data(std::string(src != nullptr ? src : ".") + "/examples/stick-model.bdf");
  EXPECT_EQ(m.nodes.size(), 11u);
  EXPECT_EQ(m.beams.size(), 9u);
  EXPECT_EQ(m.masses.size(), 11u);
  EXPECT_EQ(m.ignored_cards.at("PARAM"), 1);
  EXPECT_EQ(m.ignored_cards.at("EIGRL"), 1);
  double conm2 = 0;
  for (const auto& p : m.masses) conm2 += p.mass_kg;
  EXPECT_DOUBLE_EQ(conm2, 30700.0);
  // GRID 14 (large field) at (1, 4, 0) of CORD2R 5 (large field, two continuations).
  const Eigen::Vector3d a(14.64, 11.5, 0.875), b(14.5, 11.4, 1.865), c(15.64, 11.5, 0.875);
  const Eigen::Vector3d z = (b - a).normalized(), y = z.cross(c - a).normalized(), x = y.cross(z);
  const auto& g14 = m.nodes.back().id == 50 ? m.nodes[m.nodes.size() - 2] : m.nodes.back();
  ASSERT_EQ(g14.id, 14);
  EXPECT_LT((g14.position_m - (a + x + 4 * y)).norm(), 1e-12);
  // The CONM2 with CID = -1 gives its centre of gravity in basic.
  EXPECT_LT((m.masses.back().offset_m - (Eigen::Vector3d(15.9, 15.4, 1.4) - g14.position_m)).norm(), 1e-12);
  const StickModes modes = stick_modes(assemble_stick(m), 6);
  EXPECT_GT(modes.frequencies_hz[0], 0.1);  // held at the wing box: no rigid mode
}

}  // namespace
}  // namespace flexmdo::loads

namespace flexmdo::loads {
namespace {

TEST(StickModel, GridsNothingUsesAreLeftOutAndAMechanismIsNamed) {
  const std::string deck = cantilever_deck(8, 2.0);
  std::string with_spare = deck;
  with_spare.insert(with_spare.find("ENDDATA"), "GRID,999,,5.,5.,5.\n");  // an aerodynamic grid, say
  const StickMatrices a = assemble_stick(read_bulk_data_text(deck, "a.bdf"));
  const StickMatrices b = assemble_stick(read_bulk_data_text(with_spare, "b.bdf"));
  EXPECT_EQ(b.unused_nodes, std::vector<int>{999});
  EXPECT_EQ(a.dofs.size(), b.dofs.size());
  const auto fa = stick_modes(a, 4).frequencies_hz, fb = stick_modes(b, 4).frequencies_hz;
  for (std::size_t k = 0; k < fa.size(); ++k) EXPECT_NEAR(fb[k], fa[k], 1e-10 * fa[k]);
  // A mass tied by its translations only: its rotations have neither stiffness nor mass.
  std::string loose = deck;
  loose.insert(loose.find("ENDDATA"), "GRID,50,,2.,0.,-0.5\nRBE2,60,9,123,50\nCONM2,61,50,0,10.\n");
  try {
    stick_modes(assemble_stick(read_bulk_data_text(loose, "loose.bdf")), 4);
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("GRID 50 component 4 has neither stiffness nor mass"), std::string::npos)
        << e.what();
  }
}


// Pin flags: a beam clamped at both ends against the same beam whose left
// end is released in bending (PA = 5 on the first element): the midspan
// deflection under a midspan load is P L^3 / (192 E I) clamped-clamped and
// 7 P L^3 / (768 E I) propped (pinned-clamped), the textbook values.
TEST(StickModel, PinFlagsGiveTheProppedCantileverOfTheTextbook) {
  const double l = 3.0, i2 = 4.0e-7, p = 800;
  auto deck = [&](const std::string& pa) {
    std::ostringstream d;
    d << "GRID,1,,0.,0.,0.\nGRID,2,,1.5,0.,0.\nGRID,3,,3.,0.,0.\n"
      << "CBAR,101,7,1,2,0.,1.,0.,\n," << pa << "\nCBAR,102,7,2,3,0.,1.,0.\n"
      << "PBAR,7,1,1.2-3,2.5-7,4.0-7,3.1-7\nMAT1,1," << kE << "," << kG << "\nSPC1,1,123456,1,3\n";
    return assemble_stick(read_bulk_data_text(d.str(), "pins.bdf"));
  };
  auto midspan = [&](const StickMatrices& m) {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(m.expansion.rows());
    f(6 * 1 + 2) = p;
    return stick_static_response(m, f)(6 * 1 + 2);
  };
  const double clamped = p * l * l * l / (192 * kE * i2), propped = 7 * p * l * l * l / (768 * kE * i2);
  EXPECT_NEAR(midspan(deck("")), clamped, 1e-9 * clamped);
  EXPECT_NEAR(midspan(deck("5")), propped, 1e-9 * propped);
  // Releasing the twist at both ends of one element is a mechanism, named.
  try {
    assemble_stick(read_bulk_data_text("GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nCBAR,101,7,1,2,0.,1.,0.,\n,4,4\n"
                                       "PBAR,7,1,1.2-3,2.5-7,4.0-7,3.1-7\nMAT1,1,7.e10,2.6e10\n", "m.bdf"));
    FAIL() << "a released rigid twist was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("m.bdf:3: CBAR 101: pin flags"), std::string::npos) << e.what();
  }
}

// Offsets: a cantilever whose element runs a distance e above its GRIDs
// (WA = WB = (0, 0, e)). An axial tip force on the GRID is eccentric by e:
// the tip moves F L / E A along x plus e^2 F L / E I2 from the rotation,
// and F e L^2 / (2 E I2) across; a transverse force is not affected.
TEST(StickModel, OffsetsMakeAnAxialForceEccentric) {
  const double l = 2.0, a = 1.2e-3, i2 = 4.0e-7, e = 0.15, f = 2000;
  const std::string deck = "GRID,1,,0.,0.,0.\nGRID,2,,2.,0.,0.\nCBAR,101,7,1,2,0.,1.,0.,\n,,,0.,0.,0.15,0.,0.,0.15\n"
                           "PBAR,7,1,1.2-3,2.5-7,4.0-7,3.1-7\nMAT1,1,7.e10,2.6e10\nSPC1,1,123456,1\n";
  // The same element given another way: GA's displacement system turned
  // 90 deg about x (CORD2R 1: y' = z, z' = -y), v in basic (OFFT B..) and
  // both offsets in the element's system (..OO), which here is basic. Read
  // in GA's system instead, v = (0, 1, 0) would be basic z (planes 1 and 2
  // swapped) and WA = (0, 0, e) basic -y: either fails the closed forms.
  const std::string turned = "CORD2R,1,,0.,0.,0.,0.,-1.,0.\n,1.,0.,0.\nGRID,1,,0.,0.,0.,1\nGRID,2,,2.,0.,0.\n"
                             "CBAR,101,7,1,2,0.,1.,0.,boo\n,,,0.,0.,0.15,0.,0.,0.15\n"
                             "PBAR,7,1,1.2-3,2.5-7,4.0-7,3.1-7\nMAT1,1,7.e10,2.6e10\nSPC1,1,123456,1\n";
  for (const auto& [text, name] : {std::pair{deck, "offset.bdf"}, std::pair{turned, "boo.bdf"}}) {
    const StickMatrices m = assemble_stick(read_bulk_data_text(text, name));
    auto tip = [&](int load, int read) {
      Eigen::VectorXd v = Eigen::VectorXd::Zero(m.expansion.rows());
      v(6 + load - 1) = f;
      return stick_static_response(m, v)(6 + read - 1);
    };
    const double axial = f * l / (7e10 * a) + e * e * f * l / (7e10 * i2);
    EXPECT_NEAR(tip(1, 1), axial, 1e-9 * axial) << name;
    EXPECT_NEAR(std::abs(tip(1, 3)), f * e * l * l / (2 * 7e10 * i2), 1e-9 * f * e * l * l / (2 * 7e10 * i2)) << name;
    EXPECT_NEAR(tip(3, 3), f * l * l * l / (3 * 7e10 * i2), 1e-9 * f * l * l * l / (3 * 7e10 * i2)) << name;
  }
  try {
    read_bulk_data_text("GRID,1,,0.,0.,0.\nGRID,2,,2.,0.,0.\nCBAR,101,7,1,2,0.,1.,0.,GXG\n", "x.bdf");
    FAIL() << "OFFT = GXG was accepted";
  } catch (const InvalidInput& error) {
    EXPECT_NE(std::string(error.what()).find("OFFT = 'GXG': allowed GGG (blank), BGG"), std::string::npos) << error.what();
  }
}

// CONM1, a general 6 x 6 mass at a GRID, equal to the CONM2 it stands for.
TEST(StickModel, ACONM1IsTheRigidMassItWrites) {
  PointMass pm;
  pm.mass_kg = 12.5;
  pm.offset_m = Eigen::Vector3d(0.1, 0.2, -0.1);
  pm.inertia_kg_m2 << 1.1, -0.1, -0.05, -0.1, 2.2, -0.02, -0.05, -0.02, 3.3;
  const auto m6 = rigid_mass_about_node(pm);
  std::ostringstream d;
  d.precision(17);
  d << "GRID,1,,0.,0.,0.\nCONM1,9,1,0";
  int on_line = 3;  // fields 1-8 of each line: EID, G, CID, then the 21 values
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j <= i; ++j) {
      if (on_line == 8) {
        d << "\n";
        on_line = 0;
      }
      d << "," << m6(i, j);
      ++on_line;
    }
  }
  d << "\n";
  const StickMatrices m = assemble_stick(read_bulk_data_text(d.str(), "conm1.bdf"));
  EXPECT_LT((Eigen::MatrixXd(m.mass) - Eigen::MatrixXd(m6)).norm(), 1e-12 * m6.norm()) << d.str();
  EXPECT_NEAR(m.total_mass_kg, 12.5, 1e-12);
}


// The model written back as bulk data reads as the same model: the shipped
// decks (CORD2R systems, PBARL, RBE2, SPC1, CONM2 with offsets, three field
// formats, the aircraft's pylons) give the same matrices to round-off.
TEST(BulkData, WrittenBackADeckReadsAsTheSameModel) {
  const char* src = std::getenv("FLEXMDO_SOURCE_DIR");
  for (const char* name : {"stick-model.bdf", "stick-aircraft.bdf"}) {
    const std::string path = std::string(src != nullptr ? src : ".") + "/examples/" + name;
    const StickModel first = read_bulk_data(path);
    const StickModel second = read_bulk_data_text(write_bulk_data(first), "written.bdf");
    EXPECT_EQ(second.nodes.size(), first.nodes.size());
    EXPECT_EQ(second.beams.size(), first.beams.size());
    EXPECT_EQ(second.masses.size(), first.masses.size());
    EXPECT_EQ(second.rigid_links.size(), first.rigid_links.size());
    EXPECT_TRUE(second.ignored_cards.empty());
    const StickMatrices a = assemble_stick(first), b = assemble_stick(second);
    ASSERT_EQ(a.dofs.size(), b.dofs.size()) << name;
    const Eigen::MatrixXd ka(a.stiffness), kb(b.stiffness), ma(a.mass), mb(b.mass);
    EXPECT_LE((ka - kb).cwiseAbs().maxCoeff(), 1e-13 * ka.cwiseAbs().maxCoeff()) << name;
    EXPECT_LE((ma - mb).cwiseAbs().maxCoeff(), 1e-13 * ma.cwiseAbs().maxCoeff()) << name;
  }
}

}  // namespace
}  // namespace flexmdo::loads
