// Polyline reference axes (kinks in sweep and dihedral) against references
// nobody here wrote: the unit-load (virtual work) flexibility of a kinked
// cantilever computed from its statics alone, and the modes of the same
// chain built as a plain 3-D frame of 12-DOF beams (stick_fe, axially and
// in-plane stiff) with rigid masses; plus the straight axis given either
// way being one model.
#include "flexmdo/loads/analysis.hpp"
#include "flexmdo/loads/case_file.hpp"
#include "flexmdo/loads/stick_fe.hpp"
#include "flexmdo/util/errors.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

namespace flexmdo::loads {
namespace {

using Eigen::Vector3d;

constexpr double kEi = 3.0e6, kGj = 1.2e6, kMassPerM = 15, kIpPerM = 0.6;

// A right wing along the polyline `points`, each segment cut into
// `per_segment` elements, uniform EI, GJ and lumped masses.
Beam kinked_wing(const std::vector<Vector3d>& points, int per_segment) {
  Beam b;
  b.name = "wing";
  b.role = BeamRole::RightWing;
  b.attach_m = points.front();
  b.reference_axis_m = points;
  const std::vector<double> at = polyline_stations_m(points);
  std::vector<double> stations;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    for (int e = 0; e < per_segment; ++e) stations.push_back(at[k] + (at[k + 1] - at[k]) * e / per_segment);
  }
  stations.push_back(at.back());
  for (std::size_t i = 0; i < stations.size(); ++i) {
    Section s;
    s.station_m = stations[i];
    const double before = i > 0 ? stations[i] - stations[i - 1] : 0;
    const double after = i + 1 < stations.size() ? stations[i + 1] - stations[i] : 0;
    const double share = 0.5 * (before + after);
    s.mass_kg = kMassPerM * share;
    s.inertia_xx_kg_m2 = kIpPerM * share;
    s.ei_normal_N_m2 = kEi;
    s.gj_N_m2 = kGj;
    b.sections.push_back(s);
  }
  return b;
}

Aircraft wing_only(const Beam& b) {
  Aircraft a;
  a.name = "kinked";
  a.beams = {b};
  a.flight.true_airspeed_m_per_s = 100;
  a.gust.design_velocity_eas_m_per_s = 10;
  a.options.control_law = ControlLaw::None;
  return a;
}

// The axes of a surface segment along d, as docs/loads.md defines them.
struct Axes {
  Vector3d d, e2, e3;
};
Axes segment_axes(const Vector3d& from, const Vector3d& to) {
  Axes a;
  a.d = (to - from).normalized();
  a.e2 = (Vector3d::UnitX() - Vector3d::UnitX().dot(a.d) * a.d).normalized();
  a.e3 = a.e2.cross(a.d);
  if (a.e3.z() < 0) a.e3 = -a.e3;
  return a;
}

// Unit-load flexibility of a cantilever chain rigid axially and in its
// plane: the internal moment at X from tip loads (F, C) is (T - X) x F + C;
// each segment stores energy in bending about its chord axis e2 and in
// torsion about d. f_ij = sum over segments of the integral of
// (Mb_i Mb_j / EI + T_i T_j / GJ), by Simpson's rule (exact: the moments are
// linear along a segment).
double virtual_work(const std::vector<Vector3d>& p, const Eigen::Matrix<double, 6, 1>& load_i,
                    const Eigen::Matrix<double, 6, 1>& load_j) {
  const Vector3d tip = p.back();
  auto moment = [&](const Eigen::Matrix<double, 6, 1>& l, const Vector3d& x) {
    return Vector3d((tip - x).cross(Vector3d(l.head<3>())) + Vector3d(l.tail<3>()));
  };
  double f = 0;
  for (std::size_t k = 0; k + 1 < p.size(); ++k) {
    const Axes a = segment_axes(p[k], p[k + 1]);
    const double len = (p[k + 1] - p[k]).norm();
    const double w[3] = {1.0 / 6, 4.0 / 6, 1.0 / 6};
    for (int s = 0; s < 3; ++s) {
      const Vector3d x = p[k] + 0.5 * s * (p[k + 1] - p[k]);
      const Vector3d mi = moment(load_i, x), mj = moment(load_j, x);
      f += w[s] * len * (mi.dot(a.e2) * mj.dot(a.e2) / kEi + mi.dot(a.d) * mj.dot(a.d) / kGj);
    }
  }
  return f;
}

// The clamped flexibility the loads model gives for tip loads (F, C):
// l_i^T J K^-1 J^T l_j over the elastic DOFs (the root held by the frame).
double model_flexibility(const LinearModel& m, double tip_station, const Eigen::Matrix<double, 6, 1>& load_i,
                         const Eigen::Matrix<double, 6, 1>& load_j) {
  const int n = m.size() - LinearModel::kRigidCount;
  const Eigen::MatrixXd j = m.point_kinematics(0, tip_station).rightCols(n);
  const Eigen::MatrixXd k = m.stiffness().bottomRightCorner(n, n);
  const Eigen::VectorXd q = k.ldlt().solve(j.transpose() * load_j);
  return load_i.dot(j * q);
}

// Root along y, then swept 25 deg with 6 deg dihedral, then swept 35 deg
// with the dihedral back to -3 deg: kinks in sweep and dihedral at once.
std::vector<Vector3d> three_segments() {
  auto dir = [](double sweep_deg, double dihedral_deg) {
    const double l = sweep_deg * M_PI / 180, g = dihedral_deg * M_PI / 180;
    return Vector3d(std::sin(l) * std::cos(g), std::cos(l) * std::cos(g), std::sin(g));
  };
  const Vector3d root(10.0, 1.2, -0.4);
  const Vector3d p1 = root + 4.0 * dir(0, 0);
  const Vector3d p2 = p1 + 3.0 * dir(25, 6);
  const Vector3d p3 = p2 + 2.0 * dir(35, -3);
  return {root, p1, p2, p3};
}

TEST(PolylineAxis, AKinkedCantileversFlexibilityIsTheVirtualWorkOfItsSegments) {
  const auto points = three_segments();
  const Beam wing = kinked_wing(points, 6);
  const LinearModel model(wing_only(wing));
  const double tip = wing.sections.back().station_m;
  const Axes last = segment_axes(points[2], points[3]);
  // Loads on the tip's own DOFs: a force along its normal, a torque about its axis.
  Eigen::Matrix<double, 6, 1> force, torque;
  force << last.e3, Vector3d::Zero();
  torque << Vector3d::Zero(), last.d;
  const Eigen::Matrix<double, 6, 1> loads[2] = {force, torque};
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      const double exact = virtual_work(points, loads[i], loads[j]);
      const double got = model_flexibility(model, tip, loads[i], loads[j]);
      EXPECT_NEAR(got, exact, 1e-9 * std::abs(virtual_work(points, loads[i], loads[i])))
          << "flexibility (" << i << ", " << j << "): model " << got << ", virtual work " << exact;
    }
  }
  // The same chain forced straight (root to tip) is another structure: the
  // kinks matter, so this test would see them ignored.
  const double straight = virtual_work({points.front(), points.back()}, force, force);
  EXPECT_GT(std::abs(straight / virtual_work(points, force, force) - 1), 0.05);
}

TEST(PolylineAxis, AStraightPolylineIsTheBeamOfItsSweepAndDihedral) {
  Beam swept;
  swept.name = "wing";
  swept.role = BeamRole::RightWing;
  swept.attach_m = Vector3d(9.0, 1.0, -0.3);
  swept.sweep_rad = 0.4;
  swept.dihedral_rad = 0.08;
  for (int i = 0; i <= 10; ++i) {
    Section s;
    s.station_m = 0.7 * i;
    s.mass_kg = 30 - i;
    s.cg_offset_y_m = 0.05 * i;
    s.inertia_xx_kg_m2 = 2 + s.mass_kg * s.cg_offset_y_m * s.cg_offset_y_m;
    s.ei_normal_N_m2 = 4e6 - 2e5 * i;
    s.gj_N_m2 = 1e6;
    swept.sections.push_back(s);
  }
  for (int k = 0; k < 7; ++k) {
    Strip st;
    st.span_station_m = 0.5 + k;
    st.span_width_m = 1.0;
    st.chord_m = 2.0 - 0.1 * k;
    st.lift_slope_per_rad = 5.5;
    st.cl0 = 0.2;
    st.cm0 = -0.05;
    st.cd0 = 0.01;
    swept.strips.push_back(st);
  }
  const Vector3d d(std::sin(0.4) * std::cos(0.08), std::cos(0.4) * std::cos(0.08), std::sin(0.08));
  Beam poly = swept;
  poly.sweep_rad = poly.dihedral_rad = 0;
  poly.reference_axis_m = {swept.attach_m, swept.attach_m + 3.5 * d, swept.attach_m + 7.0 * d};
  for (AeroMethod method : {AeroMethod::Strip, AeroMethod::VortexLattice}) {
    Aircraft a = wing_only(swept), b = wing_only(poly);
    a.aerodynamics.method = b.aerodynamics.method = method;
    const LinearModel ma(a), mb(b);
    ASSERT_EQ(ma.size(), mb.size());
    auto same = [](const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, const char* what) {
      EXPECT_LE((x - y).cwiseAbs().maxCoeff(), 1e-11 * x.cwiseAbs().maxCoeff()) << what;
    };
    same(ma.stiffness(), mb.stiffness(), "K");
    same(ma.mass(), mb.mass(), "M");
    same(ma.aero_stiffness(), mb.aero_stiffness(), "K_a");
    same(ma.aero_damping(), mb.aero_damping(), "C_a");
    same(ma.constant_force(), mb.constant_force(), "Q0");
    same(ma.gust_force(), mb.gust_force(), "B_g");
    same(ma.load_recovery(), mb.load_recovery(), "load recovery");
  }
}

// The same chain as a plain 3-D frame: 12-DOF beams whose EA and in-plane
// EI are `penalty` times the bending stiffness (near rigid, as the loads
// model holds them), rigid masses with the torsional inertia about the
// inboard element's axis, half about each side's at a kink (as
// docs/loads.md lumps a section).
std::vector<double> frame_frequencies_hz(const Beam& wing, const std::vector<Vector3d>& points, double penalty, int count) {
  StickModel frame;
  const std::vector<double> at = polyline_stations_m(points);
  auto point_at = [&](double s) {
    std::size_t seg = 0;
    while (seg + 2 < at.size() && at[seg + 1] < s - 1e-12) ++seg;
    return Vector3d(points[seg] + (s - at[seg]) / (at[seg + 1] - at[seg]) * (points[seg + 1] - points[seg]));
  };
  const double e = 70e9, g = 26e9;
  BeamProperty prop;
  prop.id = 1;
  prop.e_Pa = e;
  prop.g_Pa = g;
  prop.i2_m4 = kEi / e;              // plane 2 (element x-z): bending normal to the surface
  prop.i1_m4 = penalty * kEi / e;    // plane 1 (element x-y, y chordwise): in plane
  prop.area_m2 = penalty * kEi / e;  // EA [N] = penalty x EI [N m^2] / 1 m^2
  prop.j_m4 = kGj / g;
  frame.properties.push_back(prop);
  for (std::size_t i = 0; i < wing.sections.size(); ++i) {
    StickNode n;
    n.id = static_cast<int>(i) + 1;
    n.position_m = point_at(wing.sections[i].station_m);
    frame.nodes.push_back(n);
    if (i == 0) continue;
    BeamElement el;
    el.id = 100 + static_cast<int>(i);
    el.property = 1;
    el.node_a = static_cast<int>(i);
    el.node_b = static_cast<int>(i) + 1;
    el.orientation = segment_axes(frame.nodes[i - 1].position_m, n.position_m).e2;
    frame.beams.push_back(el);
  }
  for (std::size_t i = 1; i < wing.sections.size(); ++i) {
    // The torsional inertia about the inboard element's axis; at a kink
    // half about each side's (docs/loads.md, "Polyline axes").
    const Vector3d in = segment_axes(frame.nodes[i - 1].position_m, frame.nodes[i].position_m).d;
    const Vector3d out = i + 1 < frame.nodes.size()
                             ? segment_axes(frame.nodes[i].position_m, frame.nodes[i + 1].position_m).d
                             : in;
    const bool kink = (in - out).norm() > 1e-12;
    PointMass pm;
    pm.id = 1000 + static_cast<int>(i);
    pm.node = frame.nodes[i].id;
    pm.mass_kg = wing.sections[i].mass_kg;
    const double ixx = wing.sections[i].inertia_xx_kg_m2;
    pm.inertia_kg_m2 = kink ? Eigen::Matrix3d(0.5 * ixx * (in * in.transpose() + out * out.transpose()))
                            : Eigen::Matrix3d(ixx * in * in.transpose());
    frame.masses.push_back(pm);
  }
  Constraint root;
  root.components = "123456";
  root.nodes = {1};
  frame.constraints.push_back(root);
  return stick_modes(assemble_stick(frame), count).frequencies_hz;
}

// The lowest clamped modes agree with the frame's in the rigid limit: the
// frame's frequencies converge as 1/penalty (checked), and their Richardson
// limit from penalties 1e5 and 1e6 is the loads model's.
TEST(PolylineAxis, KinkedModesAreThoseOfThePlain3DFrameInTheRigidLimit) {
  const auto points = three_segments();
  const Beam wing = kinked_wing(points, 8);
  const LinearModel model(wing_only(wing));
  std::vector<double> loads_model;
  for (const Mode& mode : clamped_modes(model)) loads_model.push_back(mode.frequency_hz);
  const int count = 6;
  ASSERT_GE(loads_model.size(), static_cast<std::size_t>(count));
  const auto f4 = frame_frequencies_hz(wing, points, 1e4, count);
  const auto f5 = frame_frequencies_hz(wing, points, 1e5, count);
  const auto f6 = frame_frequencies_hz(wing, points, 1e6, count);
  for (int k = 0; k < count; ++k) {
    const double limit = (1e6 * f6[k] - 1e5 * f5[k]) / (1e6 - 1e5);
    EXPECT_NEAR(loads_model[k] / limit, 1.0, 1e-6)
        << "mode " << k + 1 << ": loads model " << loads_model[k] << " Hz, 3-D frame limit " << limit << " Hz";
    // First order in 1/penalty: ten times the penalty, a tenth of the gap.
    if (std::abs(f4[k] - limit) > 1e-5 * limit) {  // a gap above the eigensolver's noise
      EXPECT_NEAR((f5[k] - limit) / (f4[k] - limit), 0.1, 0.01) << "mode " << k + 1;
    }
  }
}

TEST(PolylineAxis, AnInvalidPolylineIsRefusedNamingTheProblem) {
  const auto points = three_segments();
  auto message = [](const Beam& b) {
    try {
      LinearModel m(wing_only(b));
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  Beam off_kink = kinked_wing(points, 4);
  off_kink.sections.erase(off_kink.sections.begin() + 4);  // the section at the first kink
  EXPECT_NE(message(off_kink).find("reference_axis_m[1]"), std::string::npos) << message(off_kink);
  EXPECT_NE(message(off_kink).find("no section is there"), std::string::npos);
  Beam moved = kinked_wing(points, 4);
  moved.attach_m.x() += 0.5;
  EXPECT_NE(message(moved).find("is not attach_m"), std::string::npos) << message(moved);
  Beam both = kinked_wing(points, 4);
  both.sweep_rad = 0.1;
  EXPECT_NE(message(both).find("the polyline sets both"), std::string::npos) << message(both);
  Beam fuselage = kinked_wing(points, 4);
  fuselage.role = BeamRole::AftFuselage;
  for (Section& sec : fuselage.sections) sec.ei_y_N_m2 = sec.ei_z_N_m2 = 1e6;
  EXPECT_NE(message(fuselage).find("fuselage"), std::string::npos) << message(fuselage);
}


// The case file's polyline: a distribution puts a node at every kink and
// shares the elements among the segments; the mass is the distribution's
// integral; mistakes are refused naming the key.
TEST(PolylineAxis, ACaseFilePolylineWithADistributionHasANodeAtEveryKink) {
  const std::string beam =
      "    - name: w\n      role: right_wing\n"
      "      reference_axis_m: [[10, 1, 0], [10, 4, 0], [11.5, 6.598076211353316, 0.2]]\n";
  const std::string distribution =
      "      distribution: {element_count: 10, mass_per_length_kg_per_m: [30, 10],\n"
      "                     torsional_inertia_per_length_kg_m: 1, ei_normal_N_m2: 1e7, gj_N_m2: 1e6}\n";
  const std::string tail = "flight: {true_airspeed_m_per_s: 100, altitude_m: 0}\ngust: {design_velocity_eas_m_per_s: 10}\n";
  const Aircraft a = read_case_text("aircraft:\n  name: a\n  beams:\n" + beam + distribution + tail, "case.yaml");
  const Beam& w = a.beams.at(0);
  EXPECT_EQ(w.attach_m, Vector3d(10, 1, 0));
  const double second = std::sqrt(1.5 * 1.5 + 2.598076211353316 * 2.598076211353316 + 0.04);
  const double length = 3 + second;
  ASSERT_NEAR(w.sections.back().station_m, length, 1e-12);
  bool at_kink = false;
  for (const Section& s : w.sections) at_kink = at_kink || std::abs(s.station_m - 3.0) < 1e-12;
  EXPECT_TRUE(at_kink) << "no node at the kink (station 3 m)";
  EXPECT_EQ(w.sections.size(), 11u);  // 10 elements: 5 on each segment (3 m and 3.006 m)
  double mass = 0;
  for (const Section& s : w.sections) mass += s.mass_kg;
  EXPECT_NEAR(mass, 0.5 * (30 + 10) * length, 1e-9 * mass);  // linear: the midpoint rule is exact
  const LinearModel model(a);
  EXPECT_NEAR(model.total_mass_kg(), mass, 1e-9 * mass);

  auto error_of = [&](const std::string& text) {
    try {
      read_case_text("aircraft:\n  name: a\n  beams:\n" + text + tail, "case.yaml");
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error_of(beam + "      sweep_deg: 10\n" + distribution).find("the polyline sets both"), std::string::npos);
  EXPECT_NE(error_of("    - name: w\n      role: right_wing\n      reference_axis_m: [[10, 1], [10, 4, 0]]\n" + distribution)
                .find("case.yaml:6: aircraft.beams[0].reference_axis_m[0] must be a point [x, y, z]"),
            std::string::npos)
      << error_of("    - name: w\n      role: right_wing\n      reference_axis_m: [[10, 1], [10, 4, 0]]\n" + distribution);
  std::string wrong_length = distribution;
  wrong_length.replace(wrong_length.find("element_count: 10"), 17, "element_count: 10, length_m: 5");
  EXPECT_NE(error_of(beam + wrong_length).find("length_m = 5 but the beam's reference_axis_m is"), std::string::npos);
  const std::string listed =
      "      sections:\n"
      "        - {station_m: 0, mass_kg: 10, inertia_xx_kg_m2: 1, ei_normal_N_m2: 1e6, gj_N_m2: 1e6}\n"
      "        - {station_m: 2, mass_kg: 10, inertia_xx_kg_m2: 1, ei_normal_N_m2: 1e6, gj_N_m2: 1e6}\n"
      "        - {station_m: " + std::to_string(length) + ", mass_kg: 10, inertia_xx_kg_m2: 1, ei_normal_N_m2: 1e6, gj_N_m2: 1e6}\n";
  EXPECT_NE(error_of(beam + listed).find("reference_axis_m[1] = [10, 4, 0] m is a kink at station 3 m, but no section"),
            std::string::npos)
      << error_of(beam + listed);
}


std::string source_file(const std::string& name) {
  const char* src = std::getenv("FLEXMDO_SOURCE_DIR");
  return std::string(src != nullptr ? src : ".") + "/examples/" + name;
}

// The shipped kinked-wing example: the whole analysis runs, the trimmed
// aircraft's root loads by spring forces equal force summation (every node
// in equilibrium, the kinks' nodes too), the closed loop is stable, and the
// wing modes move from the straight example's.
TEST(PolylineAxis, TheKinkedWingExampleIsInEquilibriumAndStable) {
  Aircraft kinked = read_case_file(source_file("kinked-wing.yaml"));
  Aircraft straight = read_case_file(source_file("bizjet.yaml"));
  for (Aircraft* a : {&kinked, &straight}) a->gust.gradients_m = {30.0};
  const AnalysisResult k = analyze(kinked, 1), s = analyze(straight, 1);
  EXPECT_LT(k.max_trim_equilibrium_error, 1e-9);
  EXPECT_TRUE(k.stability.stable) << k.stability.message;
  EXPECT_NEAR(k.trim.lift_N / k.trim.weight_N, 1.0, 0.01);
  double fk = 0, fs = 0;
  for (const Mode& m : k.free_modes) if (fk == 0 && m.description.find("wing bending (antisymmetric)") == 0) fk = m.frequency_hz;
  for (const Mode& m : s.free_modes) if (fs == 0 && m.description.find("wing bending (antisymmetric)") == 0) fs = m.frequency_hz;
  ASSERT_GT(fk, 0);
  ASSERT_GT(fs, 0);
  EXPECT_GT(std::abs(fk / fs - 1), 0.005) << "kinked " << fk << " Hz, straight " << fs << " Hz";
}

}  // namespace
}  // namespace flexmdo::loads
