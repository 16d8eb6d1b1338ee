// A whole aircraft whose structure is a Nastran stick model (Aircraft::stick)
// against the same aircraft built from case-file beams, a formulation
// written independently (the paper's reduced beams: rigid axially and in
// plane, tails hung on rigid arms). The deck is a plain 3-D frame of 12-DOF
// beams whose axial and in-plane stiffness is a penalty times the bending
// stiffness, CONM2 masses and RBE2 arms; as the penalty grows its free modes,
// trim and root loads converge to the case-file model's.
#include "flexmdo/loads/analysis.hpp"
#include "flexmdo/loads/bulk_data.hpp"
#include "flexmdo/loads/bulk_data_export.hpp"
#include "flexmdo/loads/case_file.hpp"
#include "flexmdo/loads/stick_fe.hpp"
#include "flexmdo/util/errors.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <cstdlib>
#include <functional>

namespace flexmdo::loads {
namespace {

using Eigen::Vector3d;

struct BeamSpec {
  std::string name;
  BeamRole role;
  Vector3d root;
  Vector3d direction;  // unit, along the reference axis
  double length_m;
  int elements;
  double mass_kg, ixx_kg_m2;  // per node
  double ei_normal, ei_y, ei_z, gj;
  int strips = 0;
  double chord_m = 0;
  double incidence_rad = 0;
  double downwash = 0;
  double control = 0;
};

Vector3d dir(double sweep, double dihedral, double side) {
  return Vector3d(std::sin(sweep) * std::cos(dihedral), side * std::cos(sweep) * std::cos(dihedral), std::sin(dihedral));
}

std::vector<BeamSpec> small_jet() {
  std::vector<BeamSpec> s;
  s.push_back({"fore", BeamRole::ForeFuselage, Vector3d::Zero(), -Vector3d::UnitX(), 6, 4, 120, 15, 0, 6e7, 4e7, 3e7});
  s.push_back({"aft", BeamRole::AftFuselage, Vector3d::Zero(), Vector3d::UnitX(), 7.5, 5, 90, 12, 0, 5e7, 3.5e7, 2.5e7});
  for (double side : {1.0, -1.0}) {
    s.push_back({side > 0 ? "rw" : "lw", side > 0 ? BeamRole::RightWing : BeamRole::LeftWing,
                 Vector3d(0.2, 0.9 * side, -0.5), dir(0.2, 0.07, side), 6, 6, 50, 6, 2e7, 0, 0, 1e7, 6, 1.8, 0.03, 0,
                 0.3});
  }
  for (double side : {1.0, -1.0}) {
    s.push_back({side > 0 ? "rh" : "lh", side > 0 ? BeamRole::RightHorizontalTail : BeamRole::LeftHorizontalTail,
                 Vector3d(7.3, 0.3 * side, 0.6), dir(0.4, 0.05, side), 2.4, 3, 8, 0.8, 4e6, 0, 0, 3e6, 3, 1.0, -0.03,
                 0.35, 0.5});
  }
  s.push_back({"fin", BeamRole::VerticalTail, Vector3d(7.0, 0, 0.8), Vector3d(std::sin(0.6), 0, std::cos(0.6)), 2.0, 3,
               10, 1.0, 5e6, 0, 0, 3e6, 3, 1.3, 0, 0, 0.4});
  return s;
}

std::vector<Strip> strips_of(const BeamSpec& b) {
  std::vector<Strip> out;
  for (int k = 0; k < b.strips; ++k) {
    Strip st;
    st.span_width_m = b.length_m / b.strips;
    st.span_station_m = (k + 0.5) * st.span_width_m;
    st.chord_m = b.chord_m;
    st.lift_slope_per_rad = 5.2;
    st.cl0 = b.role == BeamRole::VerticalTail ? 0.0 : 0.1;  // a symmetric aircraft: trimmed in every axis
    st.cm0 = -0.04;
    st.cd0 = 0.01;
    st.control_effectiveness = b.control;
    out.push_back(st);
  }
  return out;
}

Aircraft common(const std::string& name) {
  Aircraft a;
  a.name = name;
  a.flight.true_airspeed_m_per_s = 140;
  a.flight.altitude_m = 3000;
  a.gust.gradients_m = {30};
  a.gust.design_velocity_eas_m_per_s = 12;
  a.options.elastic_mode_count = 12;
  a.options.time_span_s = 1.5;
  a.options.output_rate_hz = 100;
  return a;
}

// The case-file aircraft: sections at the nodes, no c.g. offsets, the
// torsional inertia only (what a CONM2 about the axis can say too).
Aircraft beams_aircraft() {
  Aircraft a = common("beams");
  for (const BeamSpec& s : small_jet()) {
    Beam b;
    b.name = s.name;
    b.role = s.role;
    b.attach_m = s.root;
    b.incidence_rad = s.incidence_rad;
    b.downwash_gradient = s.downwash;
    if (!is_fuselage(s.role)) b.reference_axis_m = {s.root, s.root + s.length_m * s.direction};
    for (int i = 0; i <= s.elements; ++i) {
      Section sec;
      sec.station_m = s.length_m * i / s.elements;
      sec.mass_kg = s.mass_kg;
      sec.inertia_xx_kg_m2 = s.ixx_kg_m2;
      sec.ei_normal_N_m2 = s.ei_normal;
      sec.ei_y_N_m2 = s.ei_y;
      sec.ei_z_N_m2 = s.ei_z;
      sec.gj_N_m2 = s.gj;
      b.sections.push_back(sec);
    }
    b.strips = strips_of(s);
    a.beams.push_back(b);
  }
  return a;
}

// The same aircraft as bulk data: GRID 1 at O_f (the reference, where both
// fuselage chains start), CBARs with the penalty on EA and in-plane EI,
// CONM2s, and an RBE2 arm from the nearest fuselage GRID to each surface's root.
Aircraft deck_aircraft(double penalty, double rotary_kg_m2 = 0) {
  Aircraft a = common("deck");
  StickStructure st;
  st.reference_grid = 1;
  st.model.source = "test deck";
  const double e = 70e9, g = 27e9;
  int next_grid = 2, next_element = 100, next_property = 1;
  st.model.nodes.push_back({1, Vector3d::Zero(), Eigen::Matrix3d::Identity(), {}});
  std::vector<std::pair<int, Vector3d>> fuselage;  // grid, position
  fuselage.push_back({1, Vector3d::Zero()});
  for (const BeamSpec& s : small_jet()) {
    Beam b;
    b.name = s.name;
    b.role = s.role;
    b.attach_m = s.root;
    b.incidence_rad = s.incidence_rad;
    b.downwash_gradient = s.downwash;
    b.strips = strips_of(s);
    const bool fus = is_fuselage(s.role);
    // Element axes: y chordwise (plane 1: in plane, the penalty), z normal.
    Vector3d chord = (Vector3d::UnitX() - Vector3d::UnitX().dot(s.direction) * s.direction).normalized();
    BeamProperty p;
    p.id = next_property++;
    p.e_Pa = e;
    p.g_Pa = g;
    p.j_m4 = s.gj / g;
    if (fus) {
      chord = Vector3d::UnitY();        // plane 1 = x-y: bending about z
      p.i1_m4 = s.ei_z / e;
      p.i2_m4 = s.ei_y / e;
      p.area_m2 = penalty * std::max(s.ei_y, s.ei_z) / e;
    } else {
      p.i1_m4 = penalty * s.ei_normal / e;
      p.i2_m4 = s.ei_normal / e;
      p.area_m2 = penalty * s.ei_normal / e;
    }
    st.model.properties.push_back(p);
    int root_grid = 0;
    if (fus) {
      root_grid = 1;
    } else {
      root_grid = next_grid++;
      st.model.nodes.push_back({root_grid, s.root, Eigen::Matrix3d::Identity(), {}});
      // Hung on the nearest fuselage GRID by a rigid arm, as the case file hangs it.
      int nearest = 1;
      double best = 1e300;
      for (const auto& [id, at] : fuselage) {
        if ((at - s.root).norm() < best) {
          best = (at - s.root).norm();
          nearest = id;
        }
      }
      RigidLink arm;
      arm.id = 900 + root_grid;
      arm.independent = nearest;
      arm.components = "123456";
      arm.dependent = {root_grid};
      st.model.rigid_links.push_back(arm);
    }
    b.grids.push_back(root_grid);
    for (int i = 0; i <= s.elements; ++i) {
      const double station = s.length_m * i / s.elements;
      const Vector3d at = s.root + station * s.direction;
      int grid = root_grid;
      if (i > 0) {
        grid = next_grid++;
        st.model.nodes.push_back({grid, at, Eigen::Matrix3d::Identity(), {}});
        b.grids.push_back(grid);
        BeamElement element;
        element.id = next_element++;
        element.property = p.id;
        element.node_a = b.grids[i - 1];
        element.node_b = grid;
        element.orientation = chord;
        st.model.beams.push_back(element);
        if (fus) fuselage.push_back({grid, at});
      }
      Section sec;
      sec.station_m = station;
      b.sections.push_back(sec);
      b.reference_axis_m.push_back(at);
      // The section's mass (both fuselage beams have one at O_f, GRID 1).
      PointMass m;
      m.id = static_cast<int>(5000 + st.model.masses.size());
      m.node = grid;
      m.mass_kg = s.mass_kg;
      m.inertia_kg_m2 = s.ixx_kg_m2 * s.direction * s.direction.transpose() + rotary_kg_m2 * Eigen::Matrix3d::Identity();
      st.model.masses.push_back(m);
    }
    a.beams.push_back(b);
  }
  a.stick = st;
  return a;
}

std::vector<double> elastic_frequencies(const LinearModel& m, int count) {
  std::vector<double> out;
  for (const Mode& mode : free_modes(m)) {
    if (mode.frequency_hz > 0.05 && static_cast<int>(out.size()) < count) out.push_back(mode.frequency_hz);
  }
  return out;
}

TEST(StickAircraft, FreeModesConvergeToTheCaseFileAircraftAsThePenaltyGrows) {
  const LinearModel reference(beams_aircraft());
  const int count = 10;
  const auto f0 = elastic_frequencies(reference, count);
  const auto f5 = elastic_frequencies(LinearModel(deck_aircraft(1e5)), count);
  const auto f6 = elastic_frequencies(LinearModel(deck_aircraft(1e6)), count);
  ASSERT_EQ(f0.size(), static_cast<std::size_t>(count));
  ASSERT_EQ(f6.size(), static_cast<std::size_t>(count));
  EXPECT_NEAR(LinearModel(deck_aircraft(1e6)).total_mass_kg(), reference.total_mass_kg(), 1e-9 * reference.total_mass_kg());
  for (int k = 0; k < count; ++k) {
    const double limit = (1e6 * f6[k] - 1e5 * f5[k]) / (1e6 - 1e5);
    EXPECT_NEAR(limit / f0[k], 1.0, 1e-6) << "mode " << k + 1 << ": case file " << f0[k] << " Hz, deck " << f6[k]
                                          << " Hz at 1e6, limit " << limit << " Hz";
  }
}

TEST(StickAircraft, TrimAndRootLoadsAreTheCaseFileAircrafts) {
  const Aircraft beams = beams_aircraft(), deck = deck_aircraft(1e7);
  const LinearModel mb(beams), md(deck);
  const TrimResult tb = trim(mb), td = trim(md);
  EXPECT_NEAR(td.angle_of_attack_rad, tb.angle_of_attack_rad, 1e-5 * std::abs(tb.angle_of_attack_rad));
  EXPECT_NEAR(td.elevator_rad, tb.elevator_rad, 1e-5 * std::abs(tb.elevator_rad));
  // Spring loads at every beam root and mid-span cut, in the components
  // both models carry, against each other; and each against its own force summation.
  const Eigen::VectorXd sb = mb.load_recovery() * tb.q, sd = md.load_recovery() * td.q;
  const auto fb = mb.force_summation(tb.q, tb.controls), fd = md.force_summation(td.q, td.controls);
  ASSERT_EQ(mb.stations().size(), md.stations().size());
  for (std::size_t s = 0; s < mb.stations().size(); ++s) {
    const auto& st = mb.stations()[s];
    if (st.node + 1 >= static_cast<int>(beams.beams[st.beam].sections.size())) continue;  // tips carry nothing
    const LoadVector stiff = LinearModel::stiff_components(is_fuselage(beams.beams[st.beam].role));
    const double scale = std::max(1.0, fb[s].cwiseAbs().maxCoeff());
    for (int c = 0; c < 6; ++c) {
      EXPECT_NEAR(fd[s](c), fb[s](c), 1e-5 * scale) << beams.beams[st.beam].name << " station " << st.node << " component " << c;
      if (stiff(c) != 0) {
        EXPECT_NEAR(sd(6 * s + c), sb(6 * s + c), 1e-5 * scale) << beams.beams[st.beam].name << " station " << st.node;
      }
    }
  }
}

// The deck's own equilibrium: at every cut the spring forces of the part
// beyond it equal the external forces on that part (a moderate penalty: a
// stiff one turns round-off of the displacements into spring-force noise,
// K u with K ~ 1e14 N/m).
// - With rotary inertia at every GRID nothing is condensed: all six
//   components to 1e-8.
// - With inertia about the axis only, the rotations across it are massless
//   and condensed (Guyan), and the strips' drag moments on the in-plane
//   rotation are left out of the in-plane spring forces (docs/loads.md);
//   the components the loads take from the springs (normal shear,
//   torsion, bending) stay exact, and the reported static loads take the
//   rest from force summation, exactly.
TEST(StickAircraft, TheDecksSpringLoadsAreItsForceSummation) {
  for (double rotary : {0.5, 0.0}) {
    const Aircraft deck = deck_aircraft(1e3, rotary);
    const LinearModel md(deck);
    const TrimResult td = trim(md);
    const Eigen::VectorXd sd = md.load_recovery() * td.q;
    const auto fd = md.force_summation(td.q, td.controls);
    for (std::size_t s = 0; s < md.stations().size(); ++s) {
      const auto& st = md.stations()[s];
      if (st.node + 1 >= static_cast<int>(deck.beams[st.beam].sections.size())) continue;
      const LoadVector stiff = LinearModel::stiff_components(is_fuselage(deck.beams[st.beam].role));
      const double scale = std::max(1.0, fd[s].cwiseAbs().maxCoeff());
      for (int c = 0; c < 6; ++c) {
        EXPECT_NEAR(td.loads[s](c), fd[s](c), 1e-8 * scale) << "reported static load, " << deck.beams[st.beam].name;
        if (rotary == 0 && stiff(c) == 0) continue;
        EXPECT_NEAR(sd(6 * s + c), fd[s](c), 1e-8 * scale)
            << deck.beams[st.beam].name << " station " << st.node << " component " << c << " rotary " << rotary;
      }
    }
  }
}

TEST(StickAircraft, AGustResponseIsTheCaseFileAircrafts) {
  Aircraft beams = beams_aircraft(), deck = deck_aircraft(1e7);
  const AnalysisResult rb = analyze(beams, 1), rd = analyze(deck, 1);
  ASSERT_EQ(rb.envelope.size(), rd.envelope.size());
  EXPECT_LT(rd.max_trim_equilibrium_error, 1e-5);  // the penalty's round-off noise (exact at 1e3, above)
  const auto& mb = rb.motions.at(0);
  const auto& md = rd.motions.at(0);
  EXPECT_NEAR(md.load_factor_max, mb.load_factor_max, 1e-4 * (mb.load_factor_max - 1));
  EXPECT_NEAR(md.load_factor_min, mb.load_factor_min, 1e-4 * std::abs(mb.load_factor_min - 1));
  // Every station's envelope in the components both carry: the deck's is the case file's.
  const LinearModel model(beams);
  for (std::size_t s = 0; s < rb.envelope.size(); ++s) {
    const auto& st = model.stations()[s];
    const LoadVector stiff = LinearModel::stiff_components(is_fuselage(beams.beams[st.beam].role));
    double scale = 1;
    for (const auto& p : rb.envelope[s].points) scale = std::max(scale, std::abs(p.value));
    ASSERT_EQ(rb.envelope[s].points.size(), rd.envelope[s].points.size());
    for (std::size_t k = 0; k < rb.envelope[s].points.size(); ++k) {
      const auto& pb = rb.envelope[s].points[k];
      const auto& pd = rd.envelope[s].points[k];
      if (stiff(pb.quantity) == 0) continue;
      EXPECT_NEAR(pd.value, pb.value, 1e-4 * scale) << beams.beams[st.beam].name << " station " << st.node
                                                    << " quantity " << pb.quantity << (pb.maximum ? " max" : " min");
    }
  }
}

TEST(StickAircraft, BadChainsAreRefusedNamingTheGrids) {
  auto message = [](const Aircraft& a) {
    try {
      LinearModel m(a);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  Aircraft gap = deck_aircraft(1e6);
  gap.beams[2].grids.erase(gap.beams[2].grids.begin() + 2);  // a straight wing: the other stations stay
  gap.beams[2].reference_axis_m.erase(gap.beams[2].reference_axis_m.begin() + 2);
  gap.beams[2].sections.erase(gap.beams[2].sections.begin() + 2);
  EXPECT_NE(message(gap).find("no CBAR, CBEAM or RBE2 joins them"), std::string::npos) << message(gap);
  Aircraft moved = deck_aircraft(1e6);
  for (auto& n : moved.stick->model.nodes) {
    if (n.id == moved.beams[2].grids[2]) n.position_m.x() += 0.25;
  }
  EXPECT_NE(message(moved).find("is not at GRID"), std::string::npos) << message(moved);
  Aircraft unknown = deck_aircraft(1e6);
  unknown.stick->reference_grid = 777;
  EXPECT_NE(message(unknown).find("reference_grid = 777 is not a GRID"), std::string::npos) << message(unknown);
  Aircraft empty = deck_aircraft(1e6);
  empty.aft_fuselage_override = domain::StructuralMatrices{};
  EXPECT_NE(message(empty).find("has 0 DOF labels; the aft fuselage's 5 stations after the root need 25"),
            std::string::npos) << message(empty);
  // An override's labels are the aft GRIDs' own motion: one made dependent
  // in an RBE2 is refused by name.
  Aircraft linked = deck_aircraft(1e6);
  linked.aft_fuselage_override = LinearModel(linked).aft_fuselage_matrices();
  const int aft_grid = linked.beams[1].grids[3];
  linked.stick->model.rigid_links.push_back({9990, linked.beams[1].grids[2], "123456", {aft_grid}, {}});
  EXPECT_NE(message(linked).find("GRID " + std::to_string(aft_grid) + " of beam 'aft' (grids[3]) is dependent in an RBE2"),
            std::string::npos) << message(linked);
}

// ---- Rigid components: rigid: true on a case-file beam, RBE2s along a
// deck's chain. No elastic DOF of their own, loads by force summation.

// The lowest elastic modes and the static loads at the small jet's fore
// fuselage cuts (all six components: force summation has them).
struct FuselageLoads {
  std::vector<double> modes;
  std::vector<double> values;  // per fore cut, per component
  double scale = 1;
};
FuselageLoads fore_loads(const Aircraft& a) {
  FuselageLoads out;
  const LinearModel m(a);
  out.modes = elastic_frequencies(m, 8);
  const TrimResult t = trim(m);
  for (std::size_t s = 0; s < m.stations().size(); ++s) {
    if (m.stations()[s].beam != 0 || m.stations()[s].node + 1 >= static_cast<int>(a.beams[0].sections.size())) continue;
    for (int c = 0; c < 6; ++c) {
      out.values.push_back(t.loads[s](c));
      out.scale = std::max(out.scale, std::abs(t.loads[s](c)));
    }
  }
  return out;
}

// A rigid fore fuselage is the limit of a stiff one: as its EI and GJ grow
// (factors 1e4, 1e5; loads from its springs), the Richardson limit of the
// free modes and of the fore cuts' trim loads equals the rigid one's
// (force summation, a formulation of its own) to 1e-6. (Not the gust
// envelope: a stiff fuselage's own modes lie far above any modal cut-off,
// and spring loads without them miss its deformation; a rigid one needs none.)
TEST(StickAircraft, ARigidFuselageIsTheLimitOfAStiffOne) {
  auto stiff = [](double factor) {
    Aircraft a = beams_aircraft();
    for (auto& s : a.beams[0].sections) {
      s.ei_y_N_m2 *= factor;
      s.ei_z_N_m2 *= factor;
      s.gj_N_m2 *= factor;
    }
    return a;
  };
  Aircraft rigid = beams_aircraft();
  rigid.beams[0].rigid = true;
  const LinearModel mr(rigid);
  for (const auto& d : mr.dofs()) EXPECT_NE(d.beam, 0) << d.label;  // no DOF of its own
  EXPECT_LT(mr.size(), LinearModel(beams_aircraft()).size());
  for (const auto& st : mr.stations()) EXPECT_EQ(st.by_force_summation, st.beam == 0);
  const FuselageLoads r = fore_loads(rigid), s4 = fore_loads(stiff(1e4)), s5 = fore_loads(stiff(1e5));
  ASSERT_EQ(r.modes.size(), 8u);
  for (int k = 0; k < 8; ++k) {
    const double limit = (1e5 * s5.modes[k] - 1e4 * s4.modes[k]) / (1e5 - 1e4);
    EXPECT_NEAR(limit / r.modes[k], 1.0, 1e-6) << "mode " << k + 1;
  }
  ASSERT_EQ(r.values.size(), s5.values.size());
  ASSERT_EQ(r.values.size(), 6u * 4);
  for (std::size_t k = 0; k < r.values.size(); ++k) {
    const double limit = (1e5 * s5.values[k] - 1e4 * s4.values[k]) / (1e5 - 1e4);
    EXPECT_NEAR(limit, r.values[k], 1e-6 * r.scale) << "cut " << k / 6 << " component " << k % 6;
  }
  // A gust on it runs and stays stable (its envelope against a deck's: the next test).
  const AnalysisResult g = analyze(rigid, 1);
  EXPECT_TRUE(g.stability.stable);
  // The override has nothing to replace on a rigid aft fuselage.
  Aircraft rigid_aft = beams_aircraft();
  const MatrixOverride own = LinearModel(rigid_aft).aft_fuselage_matrices();
  rigid_aft.beams[1].rigid = true;
  rigid_aft.aft_fuselage_override = own;
  try {
    LinearModel refused(rigid_aft);
    FAIL() << "an override of a rigid aft fuselage was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("is rigid (rigid: true)"), std::string::npos) << e.what();
  }
}

// The same in a deck: the fore fuselage's CBARs replaced by a chain of
// RBE2s. Its cuts report force summation, and the deck converges to the
// case-file aircraft with a rigid fore fuselage as the penalty grows.
TEST(StickAircraft, ADeckChainOfRBE2sIsARigidComponent) {
  auto deck = [](double penalty) {
    Aircraft a = deck_aircraft(penalty);
    StickModel& m = a.stick->model;
    const std::vector<int>& fore = a.beams[0].grids;
    for (std::size_t i = 0; i + 1 < fore.size(); ++i) {
      m.beams.erase(std::remove_if(m.beams.begin(), m.beams.end(),
                                   [&](const BeamElement& e) { return e.node_a == fore[i] && e.node_b == fore[i + 1]; }),
                    m.beams.end());
      m.rigid_links.push_back({8000 + static_cast<int>(i), fore[i], "123456", {fore[i + 1]}, {}});
    }
    return a;
  };
  Aircraft rigid = beams_aircraft();
  rigid.beams[0].rigid = true;
  const LinearModel md(deck(1e6));
  for (const auto& st : md.stations()) {
    const bool fore_cut = st.beam == 0 && st.node + 1 < static_cast<int>(rigid.beams[0].sections.size());
    EXPECT_EQ(st.by_force_summation, fore_cut) << "beam " << st.beam << " node " << st.node;
  }
  const auto f0 = elastic_frequencies(LinearModel(rigid), 8);
  const auto f5 = elastic_frequencies(LinearModel(deck(1e5)), 8), f6 = elastic_frequencies(md, 8);
  for (int k = 0; k < 8; ++k) {
    const double limit = (1e6 * f6[k] - 1e5 * f5[k]) / (1e6 - 1e5);
    EXPECT_NEAR(limit / f0[k], 1.0, 1e-6) << "mode " << k + 1;
  }
  const FuselageLoads r = fore_loads(rigid), d = fore_loads(deck(1e7));
  ASSERT_EQ(r.values.size(), d.values.size());
  for (std::size_t k = 0; k < r.values.size(); ++k) EXPECT_NEAR(d.values[k], r.values[k], 1e-5 * r.scale) << k;
  // A gust: both by force summation at the fore cuts, every envelope point alike.
  const Aircraft stiff_deck = deck(1e7);
  const AnalysisResult gr = analyze(rigid, 1), gd = analyze(stiff_deck, 1);
  const LinearModel mrigid(rigid);
  int compared = 0;
  for (std::size_t s = 0; s < gr.envelope.size(); ++s) {
    if (!mrigid.stations()[s].by_force_summation) continue;
    double scale = 1;
    for (const auto& p : gr.envelope[s].points) scale = std::max(scale, std::abs(p.value));
    for (std::size_t k = 0; k < gr.envelope[s].points.size(); ++k, ++compared) {
      EXPECT_NEAR(gd.envelope[s].points[k].value, gr.envelope[s].points[k].value, 1e-4 * scale) << "station " << s;
    }
  }
  EXPECT_EQ(compared, 5 * 12);  // the fore fuselage's 5 stations (its tip: nothing outboard)
}

// ---- The aft fuselage override (the condensation's matrices) on a deck.

// A design's matrices unlike the beam's own: softer, heavier, and dense
// (every label coupled to every other, as a condensed shell's are), still
// symmetric and positive (semi-)definite as the condensation's are.
MatrixOverride a_design(const MatrixOverride& own) {
  MatrixOverride ov = own;
  ov.source = "test design";
  const int n = static_cast<int>(own.labels.size());
  Eigen::MatrixXd r(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) r(i, j) = std::sin(1.0 + 0.7 * i + 1.3 * j);
  const Eigen::MatrixXd dense = r * r.transpose() / n;
  ov.stiffness = 0.6 * own.stiffness + 0.02 * own.stiffness.diagonal().mean() * dense;
  ov.mass = 1.25 * own.mass;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (own.labels[i].kind == DofKind::TranslationZ && own.labels[j].kind == DofKind::TranslationZ) {
        ov.mass(i, j) += 4.0 * dense(i, j);  // kg, coupled heave
      }
    }
  }
  return ov;
}

// The deck's root GRID made elastic: the body frame held at a GRID below
// O_f, joined to GRID 1 (both fuselages' root) by a flexible post.
Aircraft with_elastic_root(Aircraft a) {
  StickStructure& st = *a.stick;
  st.model.nodes.push_back({999, Vector3d(0, 0, -0.6), Eigen::Matrix3d::Identity(), {}});
  BeamProperty post;
  post.id = 999;
  post.e_Pa = 70e9;
  post.g_Pa = 27e9;
  post.area_m2 = 1e-2;
  post.i1_m4 = post.i2_m4 = 2e-5;  // the post's root rotation: a few per cent of the fuselage bending
  post.j_m4 = 4e-5;
  st.model.properties.push_back(post);
  BeamElement e;
  e.id = 999;
  e.property = 999;
  e.node_a = 999;
  e.node_b = 1;
  e.orientation = Vector3d::UnitY();
  st.model.beams.push_back(e);
  st.reference_grid = 999;
  return a;
}

// The deck's own aft matrices are the case-file beam's (same Euler-Bernoulli
// bending and torsion, same masses), and a design's override acts on the
// deck as on the case-file beams: the free modes' Richardson limit in the
// penalty, the trim and the gust's envelope at every cut agree.
TEST(StickAircraft, AnAftFuselageOverrideActsOnTheDeckAsOnTheCaseFileBeams) {
  Aircraft beams = beams_aircraft();
  const MatrixOverride own = LinearModel(beams).aft_fuselage_matrices();
  const MatrixOverride deck_own = LinearModel(deck_aircraft(1e6)).aft_fuselage_matrices();
  EXPECT_EQ(deck_own.source, "Nastran bulk data");
  ASSERT_EQ(deck_own.labels.size(), own.labels.size());
  for (std::size_t k = 0; k < own.labels.size(); ++k) {
    EXPECT_EQ(deck_own.labels[k].station_id, own.labels[k].station_id);
    EXPECT_EQ(deck_own.labels[k].kind, own.labels[k].kind);
    EXPECT_NEAR(deck_own.labels[k].station_m, own.labels[k].station_m, 1e-12);
  }
  // (1e-10: the deck's own springs are the whole chain's less its axial
  // part, E A ~ 1e6 E I, whose round-off the difference keeps.)
  EXPECT_LT((deck_own.stiffness - own.stiffness).norm(), 1e-10 * own.stiffness.norm());
  EXPECT_LT((deck_own.mass - own.mass).norm(), 1e-12 * own.mass.norm());

  const MatrixOverride design = a_design(own);
  beams.aft_fuselage_override = design;
  auto overridden = [&](double penalty) {
    Aircraft a = deck_aircraft(penalty);
    a.aft_fuselage_override = design;
    return a;
  };
  const LinearModel reference(beams);
  EXPECT_NEAR(LinearModel(overridden(1e6)).total_mass_kg(), reference.total_mass_kg(), 1e-9 * reference.total_mass_kg());
  EXPECT_GT(reference.total_mass_kg(), LinearModel(beams_aircraft()).total_mass_kg() + 100);  // the design's mass counts
  const int count = 10;
  const auto f0 = elastic_frequencies(reference, count);
  const auto f5 = elastic_frequencies(LinearModel(overridden(1e5)), count);
  const auto f6 = elastic_frequencies(LinearModel(overridden(1e6)), count);
  const auto plain = elastic_frequencies(LinearModel(beams_aircraft()), count);
  ASSERT_EQ(f6.size(), static_cast<std::size_t>(count));
  int moved = 0;
  for (int k = 0; k < count; ++k) {
    const double limit = (1e6 * f6[k] - 1e5 * f5[k]) / (1e6 - 1e5);
    EXPECT_NEAR(limit / f0[k], 1.0, 1e-6) << "mode " << k + 1 << ": case file " << f0[k] << " Hz, deck " << f6[k]
                                          << " Hz at 1e6, limit " << limit << " Hz";
    moved += std::abs(f0[k] / plain[k] - 1) > 0.01 ? 1 : 0;
  }
  EXPECT_GE(moved, 2) << "the design's matrices hardly move the modes: the test would not see a lost override";

  const Aircraft deck = overridden(1e7);
  const AnalysisResult rb = analyze(beams, 1), rd = analyze(deck, 1);
  EXPECT_EQ(rd.aft_fuselage_source, "test design");
  EXPECT_NEAR(rd.trim.angle_of_attack_rad, rb.trim.angle_of_attack_rad, 1e-5 * std::abs(rb.trim.angle_of_attack_rad));
  EXPECT_NEAR(rd.motions.at(0).load_factor_max, rb.motions.at(0).load_factor_max, 1e-4 * (rb.motions.at(0).load_factor_max - 1));
  ASSERT_EQ(rb.envelope.size(), rd.envelope.size());
  for (std::size_t s = 0; s < rb.envelope.size(); ++s) {
    const auto& st = reference.stations()[s];
    const LoadVector stiff = LinearModel::stiff_components(is_fuselage(beams.beams[st.beam].role));
    double scale = 1;
    for (const auto& p : rb.envelope[s].points) scale = std::max(scale, std::abs(p.value));
    for (std::size_t k = 0; k < rb.envelope[s].points.size(); ++k) {
      const auto& pb = rb.envelope[s].points[k];
      if (stiff(pb.quantity) == 0) continue;
      EXPECT_NEAR(rd.envelope[s].points[k].value, pb.value, 1e-4 * scale)
          << beams.beams[st.beam].name << " station " << st.node << " quantity " << pb.quantity;
    }
  }
}

// The override's springs act on the aft GRIDs' motion relative to the root
// GRID's rigid motion: with the root elastic (the frame held elsewhere),
// the deck's own matrices given back as an override are the deck itself,
// while the same springs on the aft GRIDs' absolute motion would clamp the
// aft fuselage to the frame, and without the heave mass along x the post's
// fore-and-aft rocking would lose the aft fuselage's mass (17 % on mode 1).
// A moderate penalty: the difference is round-off growing as the penalty
// (1.8e-8 at 1e4, 1.3e-6 at 1e6, 3e-5 at 1e7).
TEST(StickAircraft, AnOverrideRidesOnAnElasticRootGrid) {
  const Aircraft deck = with_elastic_root(deck_aircraft(1e4));
  Aircraft back = deck;
  back.aft_fuselage_override = LinearModel(deck).aft_fuselage_matrices();
  const LinearModel md(deck), mb(back);
  EXPECT_NEAR(mb.total_mass_kg(), md.total_mass_kg(), 1e-12 * md.total_mass_kg());
  const auto fd = elastic_frequencies(md, 10), fb = elastic_frequencies(mb, 10);
  ASSERT_EQ(fb.size(), 10u);
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(fb[k] / fd[k], 1.0, 1e-7) << "mode " << k + 1;
  const TrimResult td = trim(md), tb = trim(mb);
  EXPECT_NEAR(tb.angle_of_attack_rad, td.angle_of_attack_rad, 1e-6 * std::abs(td.angle_of_attack_rad));
  ASSERT_EQ(td.loads.size(), tb.loads.size());
  for (std::size_t s = 0; s < td.loads.size(); ++s) {
    const double scale = std::max(1.0, td.loads[s].cwiseAbs().maxCoeff());
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(tb.loads[s](c), td.loads[s](c), 1e-6 * scale) << "station " << s << " component " << c;
  }
  // The root does move: the same aircraft with its frame at GRID 1 is another one.
  const auto clamped = elastic_frequencies(LinearModel(deck_aircraft(1e4)), 10);
  double most = 0;
  for (int k = 0; k < 10; ++k) most = std::max(most, std::abs(clamped[k] / fd[k] - 1));
  EXPECT_GT(most, 0.01);
}

// The deck's equilibrium with a design's override and an elastic root: at
// every cut the spring forces (the override's at the aft fuselage cuts)
// equal force summation in the components the springs carry, and the
// reported static loads in all six.
TEST(StickAircraft, AnOverriddenDecksSpringLoadsAreItsForceSummation) {
  Aircraft deck = with_elastic_root(deck_aircraft(1e3, 0.5));
  deck.aft_fuselage_override = a_design(LinearModel(deck).aft_fuselage_matrices());
  const LinearModel md(deck);
  const TrimResult td = trim(md);
  const Eigen::VectorXd sd = md.load_recovery() * td.q;
  const auto fd = md.force_summation(td.q, td.controls);
  int aft_cuts = 0;
  for (std::size_t s = 0; s < md.stations().size(); ++s) {
    const auto& st = md.stations()[s];
    if (st.node + 1 >= static_cast<int>(deck.beams[st.beam].sections.size())) continue;
    const LoadVector stiff = LinearModel::stiff_components(is_fuselage(deck.beams[st.beam].role));
    const double scale = std::max(1.0, fd[s].cwiseAbs().maxCoeff());
    aft_cuts += deck.beams[st.beam].role == BeamRole::AftFuselage ? 1 : 0;
    for (int c = 0; c < 6; ++c) {
      EXPECT_NEAR(td.loads[s](c), fd[s](c), 1e-8 * scale) << "reported static load, " << deck.beams[st.beam].name;
      if (stiff(c) == 0) continue;
      EXPECT_NEAR(sd(6 * s + c), fd[s](c), 1e-8 * scale)
          << deck.beams[st.beam].name << " station " << st.node << " component " << c;
    }
  }
  EXPECT_EQ(aft_cuts, 5);
}


std::string example_file(const std::string& name) {
  const char* src = std::getenv("FLEXMDO_SOURCE_DIR");
  return std::string(src != nullptr ? src : ".") + "/examples/" + name;
}

// The shipped Nastran aircraft: the case reads (chains, stations along the
// GRIDs), the loads model's elastic modes are the deck's own free-free
// modes by Spectra on the sparse deck (a separate solver on the same
// matrices; the loads model holds surge, which the deck leaves free, so
// agreement to 0.5 %), the trim is in equilibrium and the loop stable.
TEST(StickAircraft, TheShippedExampleIsTheDecksModesAndInEquilibrium) {
  const Aircraft a = read_case_file(example_file("stick-aircraft.yaml"));
  ASSERT_TRUE(a.stick.has_value());
  EXPECT_EQ(a.beams.size(), 7u);
  const Beam& wing = a.beams.at(2);
  EXPECT_EQ(wing.grids.front(), 300);
  EXPECT_NEAR(wing.sections.back().station_m, 7.15, 1e-5);  // 2.5 m + 4.65 m along the kinked GRIDs (8-character fields)
  const LinearModel model(a);
  const StickModes deck = stick_modes(assemble_stick(a.stick->model), 16);
  std::vector<double> own;
  for (double f : deck.frequencies_hz) if (f > 0.05) own.push_back(f);
  const auto loads_model = elastic_frequencies(model, 6);
  ASSERT_GE(own.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(loads_model[k] / own[k], 1.0, 5e-3) << "mode " << k + 1 << ": loads model " << loads_model[k]
                                                    << " Hz, deck " << own[k] << " Hz";
  }
  Aircraft one = a;
  one.gust.gradients_m = {30};
  const AnalysisResult r = analyze(one, 1);
  EXPECT_LT(r.max_trim_equilibrium_error, 1e-9);
  EXPECT_TRUE(r.stability.stable) << r.stability.message;
  EXPECT_NEAR(r.trim.lift_N / r.trim.weight_N, 1.0, 0.01);
}

TEST(StickAircraft, CaseFileMistakesAreNamed) {
  auto error_of = [](const std::string& text) {
    try {
      read_case_text(text, example_file("x.yaml"));
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string tail = "flight: {true_airspeed_m_per_s: 100, altitude_m: 0}\ngust: {design_velocity_eas_m_per_s: 10}\n";
  const std::string head = "aircraft:\n  name: a\n  nastran_bulk_data: stick-aircraft.bdf\n  reference_grid: 1\n  beams:\n";
  EXPECT_NE(error_of(head + "    - {name: w, role: right_wing, grids: [300, 301, 99999]}\n" + tail)
                .find("grids[2] = 99999 is not a GRID of"),
            std::string::npos);
  EXPECT_NE(error_of(head + "    - {name: w, role: right_wing, grids: [300, 301], sweep_deg: 3}\n" + tail)
                .find("sweep_deg is given, but the aircraft's structure is nastran_bulk_data"),
            std::string::npos);
  EXPECT_NE(error_of(head + "    - {name: w, role: right_wing, grids: [300, 301], rigid: true}\n" + tail)
                .find("rigid is given, but the aircraft's structure is nastran_bulk_data: make the chain rigid in the deck"),
            std::string::npos);
  EXPECT_NE(error_of("aircraft:\n  name: a\n  nastran_bulk_data: none.bdf\n  reference_grid: 1\n  beams: []\n" + tail)
                .find("aircraft.nastran_bulk_data: "),
            std::string::npos);
}


// export-bdf's round trip: the case-file aircraft written as bulk data and
// its case (`others`: the case text whose keys besides the aircraft it
// keeps), read back as a Nastran aircraft. The deck's axial and in-plane
// stiffness is the rigid factor times the bending stiffness, so its free
// modes converge to the case's as the factor grows; their Richardson limit
// (1e5, 1e6) is the case's to 1e-6, the mass is the case's and so is the
// trim (attitude and elevator to 1e-5). Returns the deck's aircraft (1e6).
Aircraft expect_reads_back_the_same(const Aircraft& original, const std::string& name, const std::string& others,
                                    const std::string& original_path) {
  const LinearModel model(original);
  const std::string dir = ::testing::TempDir() + "/export_bdf_" + name;
  std::filesystem::create_directories(dir);
  auto read_back = [&](double factor) {
    BulkDataExportOptions o;
    o.rigid_factor = factor;
    const BulkDataExport e = export_bulk_data(model, o);
    std::ofstream(dir + "/" + name + ".bdf") << e.deck;
    std::ofstream(dir + "/" + name + ".yaml") << deck_case_yaml(original, e.chains, name + ".bdf", others, original_path);
    return read_case_file(dir + "/" + name + ".yaml");
  };
  const Aircraft a5 = read_back(1e5), a6 = read_back(1e6);
  EXPECT_TRUE(a6.stick.has_value());
  const LinearModel m6(a6);
  EXPECT_NEAR(m6.total_mass_kg(), model.total_mass_kg(), 1e-9 * model.total_mass_kg());
  const int count = 10;
  const auto f0 = elastic_frequencies(model, count);
  const auto f5 = elastic_frequencies(LinearModel(a5), count);
  const auto f6 = elastic_frequencies(m6, count);
  EXPECT_EQ(f6.size(), static_cast<std::size_t>(count));
  for (int k = 0; k < count && k < static_cast<int>(f6.size()); ++k) {
    const double limit = (1e6 * f6[k] - 1e5 * f5[k]) / (1e6 - 1e5);
    EXPECT_NEAR(limit / f0[k], 1.0, 1e-6) << name << " mode " << k + 1 << ": case " << f0[k] << " Hz, deck " << f6[k] << " Hz";
  }
  const TrimResult t0 = trim(model), t6 = trim(m6);
  EXPECT_NEAR(t6.angle_of_attack_rad, t0.angle_of_attack_rad, 1e-5 * std::abs(t0.angle_of_attack_rad)) << name;
  EXPECT_NEAR(t6.elevator_rad, t0.elevator_rad, 1e-5 * std::abs(t0.elevator_rad)) << name;
  return a6;
}

TEST(StickAircraft, ExportedToBulkDataAndReadBackItIsTheSameAircraft) {
  const Aircraft original = beams_aircraft();
  const std::string others =
      "aircraft: {name: small, beams: []}\n"
      "flight: {true_airspeed_m_per_s: 140, altitude_m: 3000}\n"
      "gust: {gradients_m: [30], design_velocity_eas_m_per_s: 12}\n"
      "loads_options: {elastic_mode_count: 12, time_span_s: 1.5, output_rate_hz: 100}\n";
  const Aircraft a6 = expect_reads_back_the_same(original, "small", others, "small-original.yaml");
  EXPECT_EQ(a6.beams.size(), original.beams.size());
  EXPECT_EQ(a6.beams[2].strips.size(), original.beams[2].strips.size());
}

// The example, with its c.g. offsets (engines 1.15 m to the side and 0.5 m
// up, surfaces' chordwise offsets) and rotary inertias (150 kg m per m of
// fuselage, the engines' 40 kg m^2): each section is a rigid body on its
// node in the case's model, as each CONM2 is in the deck's, so the deck
// written and read back has the case's modes and trim. (Before the case's
// sections turned with every rotation, the deck's first fuselage bending
// was 2.5 % below the case's.)
TEST(StickAircraft, TheExampleWithOffsetsAndInertiasReadsBackFromBulkDataTheSame) {
  const std::string case_path = example_file("bizjet.yaml");
  std::ifstream in(case_path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  expect_reads_back_the_same(read_case_file(case_path), "bizjet", text, case_path);
}

// CAERO1: a Nastran surface whose lattice boxes come from the deck. Boxes
// laid exactly on its strips' planform (one CAERO1 per strip, the strip's
// chord, NCHORD the lattice's chordwise count) give the lattice the strips
// give: the same aerodynamic influence and aero stiffness to round-off.
TEST(StickAircraft, CAERO1BoxesOnTheStripsPlanformAreTheStripsLattice) {
  Aircraft strips = deck_aircraft(1e6);
  strips.aerodynamics.method = AeroMethod::VortexLattice;
  strips.aerodynamics.carry_through = false;
  Aircraft boxes = strips;
  int id = 7000;
  for (Beam& b : boxes.beams) {
    if (b.strips.empty()) continue;
    const Vector3d root = b.reference_axis_m.front();
    const Vector3d along = (b.reference_axis_m.back() - root).normalized();
    for (const Strip& st : b.strips) {
      AeroPanels p;
      p.id = ++id;
      const Vector3d lead = -st.ref_axis_chord_fraction * st.chord_m * Vector3d::UnitX();
      p.root_leading_edge_m = root + (st.span_station_m - 0.5 * st.span_width_m) * along + lead;
      p.tip_leading_edge_m = root + (st.span_station_m + 0.5 * st.span_width_m) * along + lead;
      p.root_chord_m = p.tip_chord_m = st.chord_m;
      p.span_fractions = {0.0, 1.0};
      const int n = strips.aerodynamics.chordwise_panels;
      p.chord_fractions.clear();
      for (int i = 0; i <= n; ++i) p.chord_fractions.push_back(static_cast<double>(i) / n);
      boxes.stick->model.aero_panels.push_back(p);
      b.caero.push_back(p.id);
    }
  }
  const LinearModel ms(strips), mb(boxes);
  ASSERT_EQ(ms.strips().size(), mb.strips().size());
  const double q = ms.aero_influence().cwiseAbs().maxCoeff(), k = ms.aero_stiffness().cwiseAbs().maxCoeff();
  EXPECT_LE((ms.aero_influence() - mb.aero_influence()).cwiseAbs().maxCoeff(), 1e-12 * q);
  EXPECT_LE((ms.aero_stiffness() - mb.aero_stiffness()).cwiseAbs().maxCoeff(), 1e-12 * k);
  EXPECT_LE((ms.gust_force() - mb.gust_force()).cwiseAbs().maxCoeff(), 1e-12 * ms.gust_force().cwiseAbs().maxCoeff());
  // Read from bulk data: the cards, and an AEFACT's uneven spanwise cuts.
  const StickModel read = read_bulk_data_text(
      "GRID,1,,0.,0.,0.\nAEFACT,90,0.,0.25,1.\nCAERO1,5,,,,3,90\n,1.,2.,0.,2.,1.5,6.,0.1,1.\n"
      "CAERO1,6,,,2,4\n,1.,-2.,0.,2.,1.5,-6.,0.1,1.\nPAERO1,1\n"
      "AEFACT,91,0.,0.1,0.4,1.\nCAERO1,7,,,2,,,91\n,6.,0.,1.,1.,6.3,0.,2.5,0.8\n", "caero.bdf");
  ASSERT_EQ(read.aero_panels.size(), 3u);
  EXPECT_EQ(read.aero_panels[0].span_fractions, (std::vector<double>{0.0, 0.25, 1.0}));
  EXPECT_EQ(read.aero_panels[0].chord_fractions, (std::vector<double>{0.0, 1.0 / 3, 2.0 / 3, 1.0}));
  EXPECT_EQ(read.aero_panels[2].chord_fractions, (std::vector<double>{0.0, 0.1, 0.4, 1.0}));  // LCHORD
  EXPECT_EQ(read.aero_panels[1].span_fractions, (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(read.aero_panels[1].tip_leading_edge_m, Vector3d(1.5, -6.0, 0.1));
  EXPECT_DOUBLE_EQ(read.aero_panels[1].tip_chord_m, 1.0);
  EXPECT_TRUE(read.ignored_cards.empty());
  // And written back, the same boxes.
  const StickModel again = read_bulk_data_text(write_bulk_data(read), "again.bdf");
  ASSERT_EQ(again.aero_panels.size(), 3u);
  EXPECT_EQ(again.aero_panels[0].span_fractions, read.aero_panels[0].span_fractions);
  for (int panel = 0; panel < 3; ++panel) EXPECT_EQ(again.aero_panels[panel].chord_fractions, read.aero_panels[panel].chord_fractions);
  // A chordwise AEFACT that does not rise is named.
  try {
    read_bulk_data_text("GRID,1,,0.,0.,0.\nAEFACT,92,0.,0.5,0.4,1.\nCAERO1,8,,,2,,,92\n,6.,0.,1.,1.,6.3,0.,2.5,0.8\n",
                        "bad.bdf");
    FAIL() << "a falling chordwise AEFACT was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("AEFACT 92 must rise from 0 to 1 (chord fractions), has 0.4 at position 3"),
              std::string::npos) << e.what();
  }
  EXPECT_EQ(again.aero_panels[1].root_leading_edge_m, read.aero_panels[1].root_leading_edge_m);
}

}  // namespace
}  // namespace flexmdo::loads
