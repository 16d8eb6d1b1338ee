#include "flexmdo/loads/structure.hpp"

#include "structure_assembly.hpp"

#include "flexmdo/loads/gust.hpp"
#include "flexmdo/loads/vortex_lattice.hpp"
#include "flexmdo/util/errors.hpp"

#include <algorithm>
#include <future>
#include <cmath>
#include <limits>
#include <map>

namespace flexmdo::loads {

LoadVector LinearModel::stiff_components(bool fuselage) {
  LoadVector s;
  if (fuselage) {
    s << 0, 1, 1, 1, 1, 1;  // no axial stiffness
  } else {
    s << 0, 0, 1, 1, 1, 0;  // normal shear, torsion, bending about the chord axis
  }
  return s;
}


LinearModel::LinearModel(const Aircraft& aircraft, int threads) : aircraft_(aircraft) {
  validate(aircraft_);
  v_ = aircraft_.flight.true_airspeed_m_per_s;
  rho_ = air_density(aircraft_.flight);
  Assembly ws;
  ws.beams = &aircraft_.beams;
  ws.qdyn = 0.5 * rho_ * v_ * v_;
  ws.nb = static_cast<int>(aircraft_.beams.size());
  for (const Beam& beam : aircraft_.beams) {
    ws.frames.push_back(element_frames(beam));
    ws.polyline_at.push_back(polyline_stations_m(beam.reference_axis_m));
  }
  if (aircraft_.stick) {
    // The structure from bulk data (stick_structure.cpp).
    check_override(ws);
    stick_number_dofs(ws);
    stick_node_kinematics(ws);
    stick_stiffness(ws);
    stick_mass(ws);
  } else {
    number_dofs(ws);
    attach_surfaces(ws);
    build_node_kinematics(ws);
    check_override(ws);
    assemble_stiffness(ws);
    assemble_mass(ws);
  }
  build_aero_elements(ws);
  build_aero_influence(ws);
  assemble_aero_forces(ws);
  if (!aircraft_.stick) {
    build_aft_fuselage_matrices(ws);
    build_outboard_sets(ws);
  }
  condense_massless_slopes(ws, threads);
}

// The DOFs: 5 rigid, then per beam, per node after its root.
void LinearModel::number_dofs(Assembly& ws) {
  const auto& beams = aircraft_.beams;
  // ---- DOFs: 5 rigid, then per beam, per non-root node.
  ws.add_rigid_dofs();
  ws.first_dof.assign(ws.nb, {});
  for (int b = 0; b < ws.nb; ++b) {
    const auto& beam = beams[b];
    ws.first_dof[b].assign(beam.sections.size(), -1);
    if (beam.rigid) continue;  // a rigid component: no DOF of its own
    for (std::size_t i = 1; i < beam.sections.size(); ++i) {
      const Frame& f = ws.node_frame(b, i);
      ws.first_dof[b][i] = static_cast<int>(ws.full.size());
      const std::string p = beam.name + "/" + std::to_string(i) + "/";
      if (is_fuselage(beam.role)) {
        ws.full.push_back({DofType::Translation, b, int(i), Vector3d::UnitY(), p + "u_y"});
        ws.full.push_back({DofType::Slope, b, int(i), f.d.cross(Vector3d::UnitY()), p + "slope_y"});
        ws.full.push_back({DofType::Translation, b, int(i), Vector3d::UnitZ(), p + "u_z"});
        ws.full.push_back({DofType::Slope, b, int(i), f.d.cross(Vector3d::UnitZ()), p + "slope_z"});
        ws.full.push_back({DofType::Torsion, b, int(i), f.t, p + "torsion"});
      } else {
        ws.full.push_back({DofType::Translation, b, int(i), f.e3, p + "w"});
        ws.full.push_back({DofType::Slope, b, int(i), f.d.cross(f.e3), p + "slope"});
        ws.full.push_back({DofType::Torsion, b, int(i), f.t, p + "torsion"});
      }
    }
  }
  ws.n = static_cast<int>(ws.full.size());
}

// Each surface hangs on the nearest fuselage node.
void LinearModel::attach_surfaces(Assembly& ws) {
  const auto& beams = aircraft_.beams;
  // ---- Attachments: surfaces hang on the nearest fuselage node (the frame
  // itself when that node is a fuselage root, or when there is no fuselage).
  ws.parent.assign(ws.nb, {});
  for (int b = 0; b < ws.nb; ++b) {
    if (is_fuselage(beams[b].role)) continue;
    double best = std::numeric_limits<double>::infinity();
    for (int p = 0; p < ws.nb; ++p) {
      if (!is_fuselage(beams[p].role)) continue;
      for (std::size_t i = 0; i < beams[p].sections.size(); ++i) {
        const Vector3d r = ws.axis_point(p, beams[p].sections[i].station_m);
        const double dist = (r - beams[b].attach_m).norm();
        if (dist < best) {
          best = dist;
          ws.parent[b] = {p, static_cast<int>(i)};
        }
      }
    }
    if (ws.parent[b].node == 0) ws.parent[b] = {};  // a fuselage root is clamped to the frame
  }
}

// Elastic kinematics of every node, fuselage beams first.
void LinearModel::build_node_kinematics(Assembly& ws) {
  const auto& beams = aircraft_.beams;
  // ---- Node kinematics (elastic part): fuselage beams first.
  ws.jel.assign(ws.nb, {});
  ws.pos.assign(ws.nb, {});
  ws.node_id.assign(ws.nb, {});
  ws.node_count = 0;
  auto build_beam = [&](int b) {
    const auto& beam = beams[b];
    const std::size_t ns = beam.sections.size();
    const bool kinked = !beam.reference_axis_m.empty();
    ws.jel[b].resize(ns);
    ws.pos[b].resize(ns);
    ws.node_id[b].resize(ns);
    MatrixXd own = MatrixXd::Zero(6, ws.n);  // the beam's own deformation at the node before
    for (std::size_t i = 0; i < ns; ++i) {
      ws.pos[b][i] = ws.axis_point(b, beam.sections[i].station_m);
      ws.node_id[b][i] = ws.node_count++;
      node_position_.push_back(ws.pos[b][i]);
      MatrixXd j = MatrixXd::Zero(6, ws.n);
      // Every node of a surface hung on a fuselage node moves with that node
      // as a rigid body (no axial or in-plane flexibility), plus its own
      // bending and torsion: weights and drags of a tail reach the fuselage.
      if (ws.parent[b].beam >= 0) {
        const auto& pp = ws.parent[b];
        j = shifted(ws.jel[pp.beam][pp.node], ws.pos[b][i] - ws.pos[pp.beam][pp.node]);
      }
      if (i == 0) {
        ws.jel[b][i] = j;
        continue;
      }
      MatrixXd mine = MatrixXd::Zero(6, ws.n);
      if (kinked) {
        // Elements are rigid axially and in their plane: across element
        // i-1 the node before's rotation about the element's normal carries
        // on, turning the element in its plane, and the node's own
        // translation along the normal is its DOF. On a straight or planar
        // axis this adds nothing; past a dihedral kink it is what keeps
        // the chain rigid in plane (docs/loads.md, "Polyline axes").
        const Frame& f = ws.frames[b][i - 1];
        const double l = beam.sections[i].station_m - beam.sections[i - 1].station_m;
        const Eigen::RowVectorXd spin = f.e3.transpose() * own.bottomRows<3>();
        const Eigen::Matrix3d in_plane = Eigen::Matrix3d::Identity() - f.e3 * f.e3.transpose();
        mine.topRows<3>() = in_plane * (own.topRows<3>() + l * f.e3.cross(f.d) * spin);
        mine.bottomRows<3>() = f.e3 * spin;
      }
      for (int k = ws.first_dof[b][i]; k >= 0 && k < ws.n && ws.full[k].beam == b && ws.full[k].node == int(i); ++k) {
        if (ws.full[k].type == DofType::Translation) mine.block<3, 1>(0, k) = ws.full[k].axis;
        else mine.block<3, 1>(3, k) = ws.full[k].axis;
      }
      own = mine;
      ws.jel[b][i] = j + mine;
    }
  };
  for (int b = 0; b < ws.nb; ++b) if (is_fuselage(beams[b].role)) build_beam(b);
  for (int b = 0; b < ws.nb; ++b) if (!is_fuselage(beams[b].role)) build_beam(b);
}

// The aft fuselage override against the beam's stations.
void LinearModel::check_override(Assembly& ws) {
  const auto& beams = aircraft_.beams;
  // ---- The aft fuselage override: labels checked, rows of kinematics.
  ws.aft = -1;
  for (int b = 0; b < ws.nb; ++b) if (beams[b].role == BeamRole::AftFuselage) ws.aft = b;
  ws.overridden = aircraft_.aft_fuselage_override.has_value();
  if (ws.overridden) {
    const auto& ov = *aircraft_.aft_fuselage_override;
    const std::string where = "aft_fuselage_override";
    if (ws.aft < 0) throw InvalidInput(where + ": the aircraft has no aft_fuselage beam to override");
    if (beams[ws.aft].rigid) {
      throw InvalidInput(where + ": the aft fuselage '" + beams[ws.aft].name + "' is rigid (rigid: true), so it has no "
                         "stiffness or DOFs to replace; make it elastic to take the condensation's matrices");
    }
    const std::size_t ns = beams[ws.aft].sections.size();
    const std::size_t expected = 5 * (ns - 1);
    if (ov.labels.size() != expected) {
      throw InvalidInput(where + ": has " + std::to_string(ov.labels.size()) + " DOF labels; the aft fuselage's " +
                         std::to_string(ns - 1) + " stations after the root need " + std::to_string(expected) +
                         " (TRANSLATION_Y, TRANSLATION_Z, ROTATION_X, ROTATION_Y, ROTATION_Z at each)");
    }
    const auto sz = static_cast<Eigen::Index>(expected);
    if (ov.stiffness.rows() != sz || ov.stiffness.cols() != sz || ov.mass.rows() != sz || ov.mass.cols() != sz) {
      throw InvalidInput(where + ": stiffness is " + std::to_string(ov.stiffness.rows()) + "x" +
                         std::to_string(ov.stiffness.cols()) + " and mass " + std::to_string(ov.mass.rows()) + "x" +
                         std::to_string(ov.mass.cols()) + "; both must be " + std::to_string(expected) + "x" +
                         std::to_string(expected));
    }
    std::vector<int> seen(5 * ns, 0);
    for (std::size_t k = 0; k < ov.labels.size(); ++k) {
      const auto& l = ov.labels[k];
      const std::string at = where + ".labels[" + std::to_string(k) + "]";
      if (l.station_id < 1 || l.station_id >= static_cast<int>(ns)) {
        throw InvalidInput(at + ".station_id = " + std::to_string(l.station_id) + " is outside [1, " +
                           std::to_string(ns - 1) + "] (the stations of the aft fuselage after its root)");
      }
      const double want = beams[ws.aft].sections[l.station_id].station_m;
      if (std::abs(l.station_m - want) > 1e-6 * (1 + std::abs(want))) {
        throw InvalidInput(at + ".station_m = " + format_value(l.station_m) + " but station " +
                           std::to_string(l.station_id) + " of the aft fuselage is at " + format_value(want) + " m");
      }
      if (l.kind == DofKind::TranslationX) {
        throw InvalidInput(at + ".kind = TRANSLATION_X: the loads model has no axial DOF; allowed: TRANSLATION_Y, "
                           "TRANSLATION_Z, ROTATION_X, ROTATION_Y, ROTATION_Z");
      }
      if (seen[5 * l.station_id + static_cast<int>(l.kind) - 1]++ != 0) {
        throw InvalidInput(at + ": station " + std::to_string(l.station_id) + " has this DOF kind twice");
      }
    }
    for (int k = 0; k < sz; ++k) {
      for (int c = 0; c < sz; ++c) {
        if (!std::isfinite(ov.stiffness(k, c)) || !std::isfinite(ov.mass(k, c))) {
          throw InvalidInput(where + ": entry (" + std::to_string(k) + ", " + std::to_string(c) + ") is not finite");
        }
      }
    }
  }
}

// Beam stiffness and the load recovery rows of every station.
void LinearModel::assemble_stiffness(Assembly& ws) {
  const auto& beams = aircraft_.beams;
  // ---- Stiffness, and load recovery rows (spring forces per element).
  ws.kfull = MatrixXd::Zero(ws.n, ws.n);
  ws.kaft = MatrixXd::Zero(ws.n, ws.n);  // the aft beam's own, elastic
  ws.maft = MatrixXd::Zero(ws.n, ws.n);
  for (int b = 0; b < ws.nb; ++b) {
    const auto& beam = beams[b];
    const std::size_t ns = beam.sections.size();
    for (std::size_t i = 0; i < ns; ++i) {
      const Frame& f = ws.frames[b][std::min(i, ns - 2)];  // the cut's element (the last at the tip)
      LoadStation st;
      st.beam = b;
      st.node = static_cast<int>(i);
      st.station_m = beam.sections[i].station_m;
      st.position_m = ws.pos[b][i];
      st.by_force_summation = beam.rigid;
      if (!is_fuselage(beam.role)) st.axes << f.d, f.e2, f.e3;
      stations_.push_back(st);
    }
  }
  ws.lrfull = MatrixXd::Zero(6 * static_cast<int>(stations_.size()), ws.n);
  {
    int station = 0;
    for (int b = 0; b < ws.nb; ++b) {
      const auto& beam = beams[b];
      const std::size_t ns = beam.sections.size();
      for (std::size_t i = 0; i + 1 < ns; ++i, ++station) {
        const Frame& f = ws.frames[b][i];
        const auto& s0 = beam.sections[i];
        const auto& s1 = beam.sections[i + 1];
        const double l = s1.station_m - s0.station_m;
        const MatrixXd& ji = ws.jel[b][i];
        const MatrixXd& jj = ws.jel[b][i + 1];
        Eigen::Matrix3d axes = stations_[station].axes;
        MatrixXd force = MatrixXd::Zero(3, ws.n), moment = MatrixXd::Zero(3, ws.n);
        std::vector<std::pair<Vector3d, double>> planes;
        if (is_fuselage(beam.role)) {
          planes = {{Vector3d::UnitY(), 0.5 * (s0.ei_z_N_m2 + s1.ei_z_N_m2)},
                    {Vector3d::UnitZ(), 0.5 * (s0.ei_y_N_m2 + s1.ei_y_N_m2)}};
        } else {
          planes = {{f.e3, 0.5 * (s0.ei_normal_N_m2 + s1.ei_normal_N_m2)}};
        }
        for (const auto& [bdir, ei] : planes) {
          const Vector3d rdir = f.d.cross(bdir);
          MatrixXd e(4, ws.n);
          e.row(0) = bdir.transpose() * ji.topRows<3>();
          e.row(1) = rdir.transpose() * ji.bottomRows<3>();
          e.row(2) = bdir.transpose() * jj.topRows<3>();
          e.row(3) = rdir.transpose() * jj.bottomRows<3>();
          const Eigen::Matrix4d ke = hermite(ei, l);
          if (b == ws.aft) ws.kaft += e.transpose() * ke * e;
          if (!(ws.overridden && b == ws.aft)) ws.kfull += e.transpose() * ke * e;
          const MatrixXd fe = ke * e;  // forces on the element at its nodes
          force -= bdir * fe.row(0);
          moment -= rdir * fe.row(1);
        }
        const double gj = 0.5 * (s0.gj_N_m2 + s1.gj_N_m2);
        Eigen::RowVectorXd phi_i = f.t.transpose() * ji.bottomRows<3>();
        Eigen::RowVectorXd phi_j = f.t.transpose() * jj.bottomRows<3>();
        const Eigen::RowVectorXd dphi = phi_j - phi_i;
        if (b == ws.aft) ws.kaft += (gj / l) * dphi.transpose() * dphi;
        if (!(ws.overridden && b == ws.aft)) ws.kfull += (gj / l) * dphi.transpose() * dphi;
        moment += f.t * ((gj / l) * dphi);
        ws.lrfull.block(6 * station, 0, 3, ws.n) = axes.transpose() * force;
        ws.lrfull.block(6 * station + 3, 0, 3, ws.n) = axes.transpose() * moment;
      }
      ++station;  // the tip station carries no load
    }
  }
}

// One section's mass (or the `share` of it) at its node, offsets and
// inertias in the axes f: its inertia, its gravity, and the same for force summation.
void LinearModel::add_section_mass(Assembly& ws, int b, std::size_t i, const Eigen::Matrix3d& axes,
                                   const Vector3d& torsion_axis, double share) {
  Frame f;
  f.d = axes.col(0);
  f.e2 = axes.col(1);
  f.e3 = axes.col(2);
  f.t = torsion_axis;
  Section s = aircraft_.beams[b].sections[i];
  s.mass_kg *= share;
  s.inertia_xx_kg_m2 *= share;
  s.inertia_yy_kg_m2 *= share;
  s.inertia_zz_kg_m2 *= share;
  const Vector3d delta = s.cg_offset_y_m * f.e2 + s.cg_offset_z_m * f.e3;
  const Vector3d cg = ws.pos[b][i] + delta;
  const MatrixXd& je = ws.jel[b][i];
  // The section is a rigid body on its node: its c.g. and its inertia turn
  // with every rotation of the node (bending slopes, torsion, the parent's
  // and the rigid body's), as a Nastran CONM2 does.
  MatrixXd j = rigid_kinematics(cg, ws.n);
  j.topRows<3>() += je.topRows<3>() - skew(delta) * je.bottomRows<3>();
  j.bottomRows<3>() += je.bottomRows<3>();
  Eigen::Matrix3d r;
  r << f.d, f.e2, f.e3;
  const double ixx_cg = s.inertia_xx_kg_m2 - s.mass_kg * delta.squaredNorm();
  const Eigen::Matrix3d inertia =
      r * Eigen::Vector3d(ixx_cg, s.inertia_yy_kg_m2, s.inertia_zz_kg_m2).asDiagonal() * r.transpose();
  Eigen::Matrix<double, 6, 6> body = Eigen::Matrix<double, 6, 6>::Zero();
  body.topLeftCorner<3, 3>() = s.mass_kg * Eigen::Matrix3d::Identity();
  body.bottomRightCorner<3, 3>() = inertia;
  if (b == ws.aft && i > 0) {
    MatrixXd jelastic = j;
    jelastic -= rigid_kinematics(cg, ws.n);
    ws.maft += jelastic.transpose() * body * jelastic;
    if (ws.overridden) return;  // replaced by the override's mass
  }
  ws.mfull += j.transpose() * body * j;
  inertia_.push_back({ws.node_id[b][i], delta, body, j});
  const Vector3d weight(0, 0, -s.mass_kg * kGravity_m_per_s2);
  ws.q0full += j.topRows<3>().transpose() * weight;
  mass_kg_ += s.mass_kg;
  NodalApplication app;
  app.node = ws.node_id[b][i];
  app.force0 = weight;
  app.moment0 = delta.cross(weight);
  applications_.push_back(app);
}

// Lumped masses, their inertia and gravity.
void LinearModel::assemble_mass(Assembly& ws) {
  const auto& beams = aircraft_.beams;
  // ---- Mass and gravity.
  ws.mfull = MatrixXd::Zero(ws.n, ws.n);
  ws.q0full = Eigen::VectorXd::Zero(ws.n);
  for (int b = 0; b < ws.nb; ++b) {
    const auto& beam = beams[b];
    for (std::size_t i = 0; i < beam.sections.size(); ++i) {
      // A section at a kink is lumped half on each side, each half with its
      // offsets and inertias in that side's element axes (its torsional
      // inertia then acts about both elements' axes, as the distributed
      // mass it stands for does); elsewhere whole, in the node's axes.
      const bool kink = i > 0 && i + 1 < beam.sections.size() &&
                        (ws.frames[b][i - 1].d - ws.frames[b][i].d).norm() > 1e-12;
      auto add = [&](const Frame& f, double share) {
        Eigen::Matrix3d axes;
        axes << f.d, f.e2, f.e3;
        add_section_mass(ws, b, i, axes, f.t, share);
      };
      if (kink) {
        add(ws.frames[b][i - 1], 0.5);
        add(ws.frames[b][i], 0.5);
      } else {
        add(ws.node_frame(b, i), 1.0);
      }
    }
  }
  weight_N_ = mass_kg_ * kGravity_m_per_s2;
}

// Aerodynamic elements: the strips, or the panels of a vortex lattice laid on them.
void LinearModel::build_aero_elements(Assembly& ws) {
  const auto& beams = aircraft_.beams;
  // ---- Aerodynamics. The strips' geometry and angles of attack first; then
  // the aerodynamic elements: the strips themselves (with the tail's
  // downwash from the wing's lift), or the panels of a vortex lattice over
  // every surface laid on the strips' planform; then their forces, all
  // through N = q Q alpha (Q diagonal for strips).
  ws.kafull = MatrixXd::Zero(ws.n, ws.n);
  ws.cafull = MatrixXd::Zero(ws.n, ws.n);
  ws.bufull = MatrixXd::Zero(ws.n, kControlCount);
  ws.lattice = aircraft_.aerodynamics.method == AeroMethod::VortexLattice;
  auto control_of = [](BeamRole role, int& control, double& sign) {
    control = kRudder;
    sign = 1;
    if (role == BeamRole::LeftHorizontalTail || role == BeamRole::RightHorizontalTail) control = kElevator;
    if (role == BeamRole::RightWing) control = kAileron;
    if (role == BeamRole::LeftWing) {
      control = kAileron;
      sign = -1;
    }
  };
  auto add_element = [&](int b, int strip_index, const SpanPoint& sp, const Vector3d& force_point,
                         const Vector3d& angle_point, double area, bool carry_through = false) {
    const auto& beam = beams[b];
    const Strip& strip = beam.strips[strip_index];
    const Frame& f = ws.frames[b][sp.k];
    ElementGeometry g;
    g.js = sp.js;
    g.k = sp.k;
    g.xi = sp.xi;
    g.force_offset = force_point - sp.r;
    g.jac = shifted(sp.js, g.force_offset);
    const MatrixXd jangle = shifted(sp.js, angle_point - sp.r);
    const bool htail = beam.role == BeamRole::LeftHorizontalTail || beam.role == BeamRole::RightHorizontalTail;
    g.downwash_gradient = (htail && !ws.lattice) ? beam.downwash_gradient : 0.0;
    int control = 0;
    double control_sign = 1;
    control_of(beam.role, control, control_sign);
    StripData sd;
    sd.beam = b;
    sd.strip = strip_index;
    sd.carry_through = carry_through;
    sd.dynamic_pressure_Pa = ws.qdyn;
    sd.area_m2 = area;
    sd.normal = f.e3;
    sd.ac_point_m = force_point;
    sd.lift_slope = ws.lattice ? 0.0 : strip.lift_slope_per_rad;
    sd.chord_m = strip.chord_m;
    const Vector3d aoa_axis = f.e3.cross(Vector3d::UnitX());
    sd.alpha_q = aoa_axis.transpose() * sp.js.bottomRows<3>();
    sd.alpha_qdot = -(f.e3.transpose() * jangle.topRows<3>()) / v_;
    sd.alpha0_rad = beam.incidence_rad + strip.cl0 / strip.lift_slope_per_rad;
    sd.alpha_u.setZero();
    if (!carry_through) sd.alpha_u(control) = control_sign * strip.control_effectiveness;
    sd.alpha_gust_per_m_per_s = f.e3.z() / v_;
    sd.force_map = g.jac.topRows<3>();
    strips_.push_back(sd);
    ws.egeo.push_back(std::move(g));
  };
  // Lattice panels from leading-edge points (chords along x); sections put
  // in the order that makes a positive circulation lift along the normal.
  const std::vector<double> equal_chordwise = equal_fractions(aircraft_.aerodynamics.chordwise_panels);
  auto add_panels = [&](int b, int strip_index, std::vector<Vector3d> le, const std::vector<double>& chords,
                        bool carry_through, const std::vector<double>& chordwise) {
    const double strip_station = carry_through ? 0.0 : beams[b].strips[strip_index].span_station_m;
    const Vector3d normal = ws.frames[b][ws.span_point(b, strip_station).k].e3;
    if (Vector3d::UnitX().cross(le.back() - le.front()).dot(normal) < 0) std::reverse(le.begin(), le.end());
    for (LatticePanel p : surface_panels(le, chords, chordwise)) {
      const Vector3d force_point = 0.5 * (p.bound_a_m + p.bound_b_m);
      const double station = carry_through ? 0.0 : ws.station_of(b, force_point);
      const SpanPoint sp = ws.span_point(b, station);
      p.normal = ws.frames[b][sp.k].e3;  // the element's normal, as the kinematics see it
      add_element(b, strip_index, sp, force_point, p.control_m, p.area_m2, carry_through);
      ws.panels.push_back(p);
    }
  };
  for (int b = 0; b < ws.nb; ++b) {
    const auto& beam = beams[b];
    const bool paired = beam.role == BeamRole::LeftWing || beam.role == BeamRole::RightWing ||
                        beam.role == BeamRole::LeftHorizontalTail || beam.role == BeamRole::RightHorizontalTail;
    if (ws.lattice && !beam.caero.empty()) {
      // A Nastran surface's CAERO1 boxes: each spanwise row rides on the
      // beam, with the sectional data of the strip nearest its span station.
      for (int id : beam.caero) {
        const AeroPanels* set = nullptr;
        for (const auto& c : aircraft_.stick->model.aero_panels) if (c.id == id) set = &c;
        if (set == nullptr) {
          throw InvalidInput("beams[" + std::to_string(b) + "] '" + beam.name + "': caero " + std::to_string(id) +
                             " is not a CAERO1 of " + aircraft_.stick->model.source);
        }
        const auto& eta = set->span_fractions;
        for (std::size_t j = 0; j + 1 < eta.size(); ++j) {
          std::vector<Vector3d> le;
          std::vector<double> chords;
          for (double e : {eta[j], eta[j + 1]}) {
            le.push_back(set->root_leading_edge_m + e * (set->tip_leading_edge_m - set->root_leading_edge_m));
            chords.push_back(set->root_chord_m + e * (set->tip_chord_m - set->root_chord_m));
          }
          const Vector3d middle = 0.5 * (le[0] + le[1]) + 0.25 * 0.5 * (chords[0] + chords[1]) * Vector3d::UnitX();
          const double station = ws.station_of(b, middle);
          std::size_t nearest = 0;
          for (std::size_t si = 1; si < beam.strips.size(); ++si) {
            if (std::abs(beam.strips[si].span_station_m - station) < std::abs(beam.strips[nearest].span_station_m - station)) {
              nearest = si;
            }
          }
          add_panels(b, static_cast<int>(nearest), le, chords, false, set->chord_fractions);
        }
      }
      continue;
    }
    if (ws.lattice && paired && aircraft_.aerodynamics.carry_through && !beam.strips.empty() &&
        std::abs(beam.attach_m.y()) > 1e-9) {
      // Carry-through: the surface continued across the fuselage to the
      // plane of symmetry with its first strip's chord, moving with its root.
      std::size_t first = 0;
      for (std::size_t si = 1; si < beam.strips.size(); ++si) {
        if (beam.strips[si].span_station_m < beam.strips[first].span_station_m) first = si;
      }
      const Strip& root = beam.strips[first];
      const Vector3d lead = -root.ref_axis_chord_fraction * root.chord_m * Vector3d::UnitX();
      const Vector3d plane(beam.attach_m.x(), 0.0, beam.attach_m.z());
      const int m = std::max(1, static_cast<int>(std::lround(std::abs(beam.attach_m.y()) / root.span_width_m)));
      std::vector<Vector3d> le;
      for (int j = 0; j <= m; ++j) le.push_back(plane + (beam.attach_m - plane) * (static_cast<double>(j) / m) + lead);
      add_panels(b, static_cast<int>(first), le, std::vector<double>(le.size(), root.chord_m), true, equal_chordwise);
    }
    for (std::size_t si = 0; si < beam.strips.size(); ++si) {
      const Strip& strip = beam.strips[si];
      const double c = strip.chord_m, fr = strip.ref_axis_chord_fraction;
      if (!ws.lattice) {
        const SpanPoint sp = ws.span_point(b, strip.span_station_m);
        const Frame& f = ws.frames[b][sp.k];
        add_element(b, static_cast<int>(si), sp, sp.r - (fr - 0.25) * c * f.e2, sp.r + (0.75 - fr) * c * f.e2,
                    c * strip.span_width_m);
        continue;
      }
      // The strip's planform as lattice panels: streamwise chords (the
      // strip's chord taken along x), leading edge fr c ahead of the axis.
      // Sections from left to right seen from behind (for the lift's sign).
      const int m = aircraft_.aerodynamics.spanwise_panels_per_strip;
      std::vector<Vector3d> le;
      std::vector<double> chords;
      for (int j = 0; j <= m; ++j) {
        const double s = strip.span_station_m + strip.span_width_m * (static_cast<double>(j) / m - 0.5);
        le.push_back(ws.axis_point(b, s) - fr * c * Vector3d::UnitX());
        chords.push_back(c);
      }
      add_panels(b, static_cast<int>(si), le, chords, false, equal_chordwise);
    }
  }
}

// The aerodynamic influence Q of the elements, and the horizontal tails'
// downwash from the wing (strips only).
void LinearModel::build_aero_influence(Assembly& ws) {
  const auto& beams = aircraft_.beams;
  const int ne = static_cast<int>(strips_.size());
  if (ws.lattice && ne > 0) {
    aero_q_ = VortexLattice(ws.panels).normal_force_per_pressure();
  } else {
    aero_q_ = MatrixXd::Zero(ne, ne);
    for (int e = 0; e < ne; ++e) aero_q_(e, e) = strips_[e].area_m2 * strips_[e].lift_slope;
  }
  // Downwash at the horizontal tails from the wing's whole lift, rigid,
  // elastic and gust: epsilon_j(t) = (d epsilon/d alpha)_j alpha_w(t - tau_j),
  // alpha_w the lift-weighted mean effective angle of the wing strips
  // (alpha + cl0 / a, so epsilon is proportional to the wing's C_L) and tau_j
  // the convection time from the wing's centre of lift to the tail strip.
  // The gust part is exact: the wing met the gust tau_j before, which is when
  // the tail strip meets it itself (frozen gust), so it rides on the strip's
  // own gust column. The motion part is delayed to first order,
  // alpha_w(t - tau) = alpha_w - tau d(alpha_w)/dt, with the displacement
  // rate only (the acceleration part of d(alpha_w)/dt is left out). The
  // lattice needs none of this: its tail panels see the wing's vortices.
  if (!ws.lattice) {
    Eigen::RowVectorXd wq = Eigen::RowVectorXd::Zero(ws.n), wqd = Eigen::RowVectorXd::Zero(ws.n);
    Eigen::Matrix<double, 1, kControlCount> wu = Eigen::Matrix<double, 1, kControlCount>::Zero();
    double w0 = 0, wg = 0, wx = 0, weight = 0;
    auto is_wing = [&](const StripData& sd) {
      return beams[sd.beam].role == BeamRole::LeftWing || beams[sd.beam].role == BeamRole::RightWing;
    };
    for (const auto& sd : strips_) if (is_wing(sd)) weight += sd.area_m2 * sd.lift_slope;
    for (const auto& sd : strips_) {
      if (weight == 0 || !is_wing(sd)) continue;
      const double w = sd.area_m2 * sd.lift_slope / weight;
      w0 += w * sd.alpha0_rad;
      wq += w * sd.alpha_q;
      wqd += w * sd.alpha_qdot;
      wu += w * sd.alpha_u;
      wg += w * sd.alpha_gust_per_m_per_s;
      wx += w * sd.ac_point_m.x();
    }
    for (int e = 0; e < ne; ++e) {
      const double de = ws.egeo[e].downwash_gradient;
      if (de == 0 || weight == 0) continue;
      StripData& sd = strips_[e];
      const double tau = std::max(0.0, (sd.ac_point_m.x() - wx) / v_);
      sd.alpha0_rad -= de * w0;
      sd.alpha_q -= de * wq;
      sd.alpha_qdot -= de * (wqd - tau * wq);
      sd.alpha_u -= de * wu;
      sd.alpha_gust_per_m_per_s -= de * wg;
      tail_downwash_delay_s_ = std::max(tail_downwash_delay_s_, tau);
    }
  }
}

// Aerodynamic, control and thrust forces; strip moments and lumping.
void LinearModel::assemble_aero_forces(Assembly& ws) {
  const int ne = static_cast<int>(strips_.size());
  const auto& beams = aircraft_.beams;
  // Forces of the elements: generalized force per N of normal force (Fn),
  // and the angle rows; then Q couples them.
  MatrixXd fnmat(ws.n, ne), aq(ne, ws.n), aqd(ne, ws.n), au(ne, kControlCount);
  Eigen::VectorXd a0(ne), ag(ne);
  for (int e = 0; e < ne; ++e) {
    const StripData& sd = strips_[e];
    fnmat.col(e) = ws.egeo[e].jac.topRows<3>().transpose() * sd.normal;
    aq.row(e) = sd.alpha_q;
    aqd.row(e) = sd.alpha_qdot;
    au.row(e) = sd.alpha_u;
    a0(e) = sd.alpha0_rad;
    ag(e) = sd.alpha_gust_per_m_per_s;
  }
  ws.fq = ws.qdyn * fnmat * aero_q_;  // generalized force per rad of each element's angle
  ws.kafull += ws.fq * aq;
  ws.cafull += ws.fq * aqd;
  ws.bufull += ws.fq * au;
  ws.q0full += ws.fq * a0;
  ws.bgfull = ws.fq * ag.asDiagonal();
  ws.pdfull = MatrixXd::Zero(ws.n, ws.n);  // the strips' pitch damping, a part of cafull
  // Per strip: moment CM0 about the quarter chord, profile drag CD0 along x,
  // and (strips only; the lattice has its chordwise panels) the
  // quasi-steady pitch damping about the quarter chord, thin-airfoil theory,
  // circulatory part: Cm_c/4 = -(pi/8) c theta'/V for a = 2 pi, scaled here
  // by a / (2 pi). Force summation lumps them to the two nodes as the
  // kinematics do (force at the node, moment of the offset).
  for (int b = 0; b < ws.nb; ++b) {
    const auto& beam = beams[b];
    for (const Strip& strip : beam.strips) {
      const SpanPoint sp = ws.span_point(b, strip.span_station_m);
      const Frame& f = ws.frames[b][sp.k];
      const double c = strip.chord_m, fr = strip.ref_axis_chord_fraction;
      const Vector3d off_ac = -(fr - 0.25) * c * f.e2;
      const MatrixXd jac = shifted(sp.js, off_ac);
      const Vector3d moment_axis = f.e3.cross(f.e2);
      const double qa = ws.qdyn * c * strip.span_width_m;
      ws.q0full += sp.js.bottomRows<3>().transpose() * moment_axis * (qa * c * strip.cm0);
      const double drag = qa * strip.cd0;
      ws.q0full += jac.topRows<3>().transpose() * Vector3d::UnitX() * drag;
      drag_N_ += drag;
      for (int side = 0; side < 2; ++side) {
        const double w = side == 0 ? 1 - sp.xi : sp.xi;
        if (w == 0) continue;
        NodalApplication other;
        other.node = ws.node_id[b][sp.k + side];
        other.force0 = w * drag * Vector3d::UnitX();
        other.moment0 = off_ac.cross(other.force0) + w * moment_axis * (qa * c * strip.cm0);
        applications_.push_back(other);
      }
      if (ws.lattice) continue;
      const Vector3d aoa_axis = f.e3.cross(Vector3d::UnitX());
      const Eigen::RowVectorXd pitch_rate = aoa_axis.transpose() * sp.js.bottomRows<3>();
      const double damping = qa * c * (-strip.lift_slope_per_rad / 16.0) * c / v_;
      ws.pdfull += sp.js.bottomRows<3>().transpose() * moment_axis * damping * pitch_rate;
      StripMoment sm;
      sm.node[0] = ws.node_id[b][sp.k];
      sm.node[1] = ws.node_id[b][sp.k + 1];
      sm.weight[0] = 1 - sp.xi;
      sm.weight[1] = sp.xi;
      sm.moment_axis = moment_axis;
      sm.pitch_rate = pitch_rate;
      sm.pitch_damping = damping;
      strip_moments_.push_back(sm);
    }
  }
  ws.cafull += ws.pdfull;
  for (int e = 0; e < ne; ++e) {
    const StripData& sd = strips_[e];
    const ElementGeometry& g = ws.egeo[e];
    StripLumping lump;
    lump.ac_offset = g.force_offset;  // as the kinematics lump the force: at the nodes, with its moment
    for (int side = 0; side < 2; ++side) {
      lump.node[side] = ws.node_id[sd.beam][g.k + side];
      lump.weight[side] = side == 0 ? 1 - g.xi : g.xi;
    }
    strip_lumping_.push_back(lump);
  }
  double min_x = std::numeric_limits<double>::infinity();
  for (const auto& s : strips_) min_x = std::min(min_x, s.ac_point_m.x());
  for (auto& s : strips_) {
    s.penetration_delay_s = aircraft_.options.penetration_delay ? (s.ac_point_m.x() - min_x) / v_ : 0.0;
  }

  // Thrust acts on the body frame at the thrust line.
  const Vector3d thrust_point(0, 0, aircraft_.flight.thrust_line_z_m);
  thrust_map_ = rigid_kinematics(thrust_point, ws.n).topRows<3>();
  ws.bufull.col(kThrust) = thrust_map_.transpose() * (-Vector3d::UnitX());
  rigid_rotation_ = MatrixXd::Zero(3, ws.n);
  rigid_rotation_.block<3, 3>(0, 2).setIdentity();
}

// The aft beam's own matrices in the override layout; the override itself.
void LinearModel::build_aft_fuselage_matrices(Assembly& ws) {
  const auto& beams = aircraft_.beams;
  // The aft beam's own matrices in the override layout, and the override itself.
  if (ws.aft >= 0) {
    own_aft_.source = "beam sections";
    for (std::size_t i = 1; i < beams[ws.aft].sections.size(); ++i) {
      for (DofKind k : kAftLayout) own_aft_.labels.push_back({static_cast<int>(i), beams[ws.aft].sections[i].station_m, k});
    }
    const MatrixXd rows = ws.label_rows(own_aft_.labels, Assembly::LabelMotion::Elastic);
    // Own DOFs map one to one onto labels (+-1 entries): rows^T selects them back.
    own_aft_.stiffness = rows * ws.kaft * rows.transpose();
    own_aft_.mass = rows * ws.maft * rows.transpose();
  }
  if (ws.overridden) {
    const auto& ov = *aircraft_.aft_fuselage_override;
    const MatrixXd rel_rows = ws.label_rows(ov.labels, Assembly::LabelMotion::RelativeToRoot);
    const MatrixXd ksym = 0.5 * (ov.stiffness + ov.stiffness.transpose());
    ws.kov_full = rel_rows.transpose() * ksym * rel_rows;
    ws.kfull += ws.kov_full;
    add_override_mass(ws);
  }
}

// The override's mass on its labelled DOFs (their whole motion), its gravity
// and the same for force summation.
void LinearModel::add_override_mass(Assembly& ws) {
  const auto& ov = *aircraft_.aft_fuselage_override;
  const MatrixXd jtot_rows = ws.label_rows(ov.labels, Assembly::LabelMotion::Total);
  const MatrixXd msym = 0.5 * (ov.mass + ov.mass.transpose());
  ws.mfull += jtot_rows.transpose() * msym * jtot_rows;
  Eigen::VectorXd accel = Eigen::VectorXd::Zero(ov.labels.size());
  for (std::size_t k = 0; k < ov.labels.size(); ++k) {
    if (ov.labels[k].kind == DofKind::TranslationZ) accel(k) = -kGravity_m_per_s2;
  }
  override_rows_ = jtot_rows;
  override_mass_ = msym;
  for (const auto& l : ov.labels) {
    override_node_.push_back(ws.node_id[ws.aft][l.station_id]);
    override_axis_.push_back(label_axis(l.kind));
    override_rotation_.push_back(label_is_rotation(l.kind) ? 1 : 0);
  }
  const Eigen::VectorXd fgrav = msym * accel;  // generalized gravity on the labelled DOFs
  ws.q0full += jtot_rows.transpose() * fgrav;
  for (std::size_t k = 0; k < ov.labels.size(); ++k) {
    if (ov.labels[k].kind == DofKind::TranslationZ) mass_kg_ += -fgrav(k) / kGravity_m_per_s2;
    NodalApplication app;
    app.node = ws.node_id[ws.aft][ov.labels[k].station_id];
    const Vector3d axis = label_axis(ov.labels[k].kind);
    if (label_is_rotation(ov.labels[k].kind)) app.moment0 = axis * fgrav(k);
    else app.force0 = axis * fgrav(k);
    applications_.push_back(app);
  }
}

// Outboard node sets; the override's load recovery.
void LinearModel::build_outboard_sets(Assembly& ws) {
  const auto& beams = aircraft_.beams;
  // ---- Outboard node sets of each station.
  outboard_.assign(stations_.size(), std::vector<char>(ws.node_count, 0));
  for (std::size_t st = 0; st < stations_.size(); ++st) {
    const int b = stations_[st].beam, i = stations_[st].node;
    for (std::size_t j = i + 1; j < beams[b].sections.size(); ++j) outboard_[st][ws.node_id[b][j]] = 1;
    for (int c = 0; c < ws.nb; ++c) {
      if (ws.parent[c].beam == b && ws.parent[c].node > i) {
        for (std::size_t j = 0; j < beams[c].sections.size(); ++j) outboard_[st][ws.node_id[c][j]] = 1;
      }
    }
  }

  if (ws.overridden) {
    // Internal loads of the aft fuselage from the override's spring forces:
    // summed over the aft fuselage's own DOFs outboard of the cut, they are
    // the force and moment its outboard part passes across the cut.
    std::vector<int> dof_node(ws.n, -1);
    for (int k = 5; k < ws.n; ++k) dof_node[k] = ws.node_id[ws.full[k].beam][ws.full[k].node];
    for (std::size_t st = 0; st < stations_.size(); ++st) {
      if (stations_[st].beam != ws.aft) continue;
      MatrixXd force = MatrixXd::Zero(3, ws.n), moment = MatrixXd::Zero(3, ws.n);
      for (int k = 5; k < ws.n; ++k) {
        if (ws.full[k].beam != ws.aft || !outboard_[st][dof_node[k]]) continue;
        const Vector3d& a = ws.full[k].axis;
        if (ws.full[k].type == DofType::Translation) {
          force += a * ws.kov_full.row(k);
          moment += (node_position_[dof_node[k]] - stations_[st].position_m).cross(a) * ws.kov_full.row(k);
        } else {
          moment += a * ws.kov_full.row(k);
        }
      }
      ws.lrfull.block(6 * st, 0, 3, ws.n) = stations_[st].axes.transpose() * force;
      ws.lrfull.block(6 * st + 3, 0, 3, ws.n) = stations_[st].axes.transpose() * moment;
    }
  }
}

namespace {

// The condensation's map r from the kept DOFs to all: the identity on the
// kept ones, the rows x (nd x nk) on the condensed ones, or, for a Nastran
// structure turned into its mass axes, that times a dense basis. Products
// with r go by blocks where r is the identity but for x: y r = y(:, keep) +
// y(:, drop) x and r^T y = y(keep, :) + x^T y(drop, :), about a tenth of the
// dense products' work on the example (15 condensed slopes of 210 DOFs).
class Reduction {
 public:
  Reduction(std::vector<int> keep, std::vector<int> drop, MatrixXd x, const MatrixXd* basis)
      : keep_(std::move(keep)), drop_(std::move(drop)), x_(std::move(x)) {
    if (basis) {
      const Eigen::Index n = basis->rows(), nk = static_cast<Eigen::Index>(keep_.size());
      dense_ = MatrixXd::Zero(n, nk);
      for (Eigen::Index k = 0; k < nk; ++k) dense_(keep_[static_cast<std::size_t>(k)], k) = 1;
      for (std::size_t a = 0; a < drop_.size(); ++a) dense_.row(drop_[a]) = x_.row(static_cast<Eigen::Index>(a));
      dense_ = *basis * dense_;
    }
  }
  /// y r
  MatrixXd right(const MatrixXd& y) const {
    if (dense_.size() > 0) return y * dense_;
    MatrixXd out = y(Eigen::all, keep_);
    if (!drop_.empty()) out.noalias() += y(Eigen::all, drop_) * x_;
    return out;
  }
  /// r^T y
  MatrixXd left(const MatrixXd& y) const {
    if (dense_.size() > 0) return dense_.transpose() * y;
    MatrixXd out = y(keep_, Eigen::all);
    if (!drop_.empty()) out.noalias() += x_.transpose() * y(drop_, Eigen::all);
    return out;
  }
  /// r^T a r
  MatrixXd project(const MatrixXd& a) const { return left(right(a)); }

 private:
  std::vector<int> keep_, drop_;
  MatrixXd x_;      ///< the condensed DOFs' rows of r
  MatrixXd dense_;  ///< r itself, when it is not the identity but for x
};

}  // namespace

// Condenses massless, unloaded slopes; the model's final matrices.
void LinearModel::condense_massless_slopes(Assembly& ws, int threads) {
  // ---- Static condensation of slopes that carry no mass and no load.
  // Round-off of the kinematics leaves ~1e-16 relative entries where the
  // geometry gives none: zero is judged relative to each matrix's largest.
  // Each matrix's largest entry, once (not once per row: that was n^3).
  std::map<const MatrixXd*, double> scales;
  auto small = [&scales](const MatrixXd& a, int row) {
    if (a.size() == 0) return true;
    auto it = scales.find(&a);
    if (it == scales.end()) it = scales.emplace(&a, a.cwiseAbs().maxCoeff()).first;
    return a.row(row).cwiseAbs().maxCoeff() <= 1e-12 * it->second;
  };
  const double qscale = ws.q0full.cwiseAbs().maxCoeff();
  // A Nastran structure's GRIDs in their mass axes (basis: q = basis q'),
  // so its massless directions are coordinates; the case file's DOFs as they are.
  const bool deck_structure = aircraft_.stick.has_value();
  MatrixXd basis;
  std::vector<DofInfo> info = ws.full;
  MatrixXd kturned, mturned;
  if (deck_structure) {
    stick_mass_axes(ws, basis, info);
    kturned = basis.transpose() * ws.kfull * basis;
    mturned = basis.transpose() * ws.mfull * basis;
  }
  const MatrixXd& kdecide = deck_structure ? kturned : ws.kfull;
  const MatrixXd& mdecide = deck_structure ? mturned : ws.mfull;
  std::vector<int> keep, drop;
  for (int k = 0; k < ws.n; ++k) {
    const bool massless = small(mdecide, k);
    const bool unloaded = small(ws.kafull, k) && small(ws.cafull, k) && small(ws.bufull, k) && small(ws.bgfull, k) &&
                          std::abs(ws.q0full(k)) <= 1e-12 * qscale;
    // On a kinked axis the kink's slope also turns the outboard element
    // about its own axis, so strip moments reach it: it is still massless,
    // and condensed (Guyan: the kept DOFs' statics stay exact, the slope's
    // own local rotation under those moments, load / K_ss, is left out).
    const bool kinked = ws.full[k].beam >= 0 && !aircraft_.beams[ws.full[k].beam].reference_axis_m.empty();
    // A Nastran structure's massless DOFs (massless GRIDs, rotations
    // without rotary inertia), loaded or not, are condensed the same way.
    const bool deck = deck_structure && k >= kRigidCount;
    if ((deck && massless) || (ws.full[k].type == DofType::Slope && massless && (unloaded || kinked))) drop.push_back(k);
    else keep.push_back(k);
  }
  if (!aircraft_.options.include_elastic) {
    // Rigid aircraft: keep only the rigid DOFs, the rest held at zero.
    keep.assign({0, 1, 2, 3, 4});
    drop.clear();
  }
  MatrixXd x(static_cast<Eigen::Index>(drop.size()), static_cast<Eigen::Index>(keep.size()));
  if (!drop.empty()) {
    const int nd = static_cast<int>(drop.size());
    MatrixXd kcc(nd, nd), kck(nd, static_cast<int>(keep.size()));
    for (int a = 0; a < nd; ++a) {
      for (int c = 0; c < nd; ++c) kcc(a, c) = kdecide(drop[a], drop[c]);
      for (std::size_t c = 0; c < keep.size(); ++c) kck(a, static_cast<int>(c)) = kdecide(drop[a], keep[c]);
    }
    Eigen::LDLT<MatrixXd> ldlt(kcc);
    if (ldlt.info() != Eigen::Success) throw InvalidInput("the beam stiffness is singular: a section with zero stiffness?");
    x = -ldlt.solve(kck);
  }
  const Reduction r(keep, drop, std::move(x), deck_structure ? &basis : nullptr);
  // The three costliest projections on a second thread when asked: the
  // rest here meanwhile. Each matrix is one thread's product.
  auto projections = [&] {
    m_ = r.project(ws.mfull);
    k_ = r.project(ws.kfull);
    ka_ = r.project(ws.kafull);
  };
  std::future<void> projected;
  if (threads > 1) {
    projected = std::async(std::launch::async, projections);
  } else {
    projections();
  }
  for (int k : keep) dofs_.push_back(info[k]);
  node_kinematics_.assign(ws.node_count, MatrixXd());
  beam_nodes_ = ws.node_id;
  for (int b = 0; b < ws.nb; ++b) {
    for (std::size_t i = 0; i < ws.jel[b].size(); ++i) {
      node_kinematics_[ws.node_id[b][i]] = r.right(ws.jel[b][i] + rigid_kinematics(ws.pos[b][i], ws.n));
    }
  }
  ca_ = r.project(ws.cafull);
  pitch_damping_ = r.project(ws.pdfull);
  circ_force_ = r.left(ws.fq);
  bu_ = r.left(ws.bufull);
  bg_ = r.left(ws.bgfull);
  q0_ = r.left(ws.q0full);
  lr_ = r.right(ws.lrfull);
  thrust_map_ = r.right(thrust_map_);
  rigid_rotation_ = r.right(rigid_rotation_);
  for (auto& s : strips_) {
    s.alpha_q = r.right(s.alpha_q);
    s.alpha_qdot = r.right(s.alpha_qdot);
    s.force_map = r.right(s.force_map);
  }
  for (auto& l : strip_moments_) l.pitch_rate = r.right(l.pitch_rate);
  for (auto& in : inertia_) in.kinematics = r.right(in.kinematics);
  if (override_rows_.size() > 0) override_rows_ = r.right(override_rows_);
  if (projected.valid()) projected.get();
  k_ = 0.5 * (k_ + k_.transpose());
  m_ = 0.5 * (m_ + m_.transpose());
}

Eigen::VectorXd LinearModel::normal_forces_N(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                             const Eigen::Vector4d& u, const Eigen::VectorXd& w,
                                             const Eigen::VectorXd* alpha_offset) const {
  Eigen::VectorXd alpha(static_cast<int>(strips_.size()));
  for (std::size_t e = 0; e < strips_.size(); ++e) {
    const auto& s = strips_[e];
    alpha(static_cast<int>(e)) = s.alpha0_rad + s.alpha_q.dot(q) + s.alpha_qdot.dot(qd) + s.alpha_u.dot(u) +
                                 s.alpha_gust_per_m_per_s * w(static_cast<int>(e));
  }
  if (alpha_offset != nullptr) alpha += *alpha_offset;
  const double qdyn = 0.5 * rho_ * v_ * v_;
  return qdyn * (aero_q_ * alpha);
}

LinearModel::AeroSummary LinearModel::aero_summary() const {
  AeroSummary out;
  out.elements = static_cast<int>(strips_.size());
  out.tail_downwash_delay_s = tail_downwash_delay_s_;
  for (const auto& s : strips_) {
    const BeamRole role = aircraft_.beams[s.beam].role;
    if ((role == BeamRole::LeftWing || role == BeamRole::RightWing) && !s.carry_through) out.reference_area_m2 += s.area_m2;
  }
  const double qdyn = 0.5 * rho_ * v_ * v_;
  if (out.reference_area_m2 > 0 && size() > 3) out.lift_slope_per_rad = ka_(1, 3) / (qdyn * out.reference_area_m2);
  return out;
}

Eigen::MatrixXd LinearModel::point_kinematics(int beam, double station_m) const {
  if (beam < 0 || beam >= static_cast<int>(aircraft_.beams.size())) {
    throw InvalidInput("point_kinematics: beam " + std::to_string(beam) + " is outside [0, " +
                       std::to_string(aircraft_.beams.size()) + ")");
  }
  const auto& sections = aircraft_.beams[beam].sections;
  if (!(station_m >= 0 && station_m <= sections.back().station_m)) {
    throw InvalidInput("point_kinematics: station_m = " + format_value(station_m) + " is off beam '" +
                       aircraft_.beams[beam].name + "': allowed [0, " + format_value(sections.back().station_m) + "] m");
  }
  std::size_t k = 0;
  while (k + 2 < sections.size() && sections[k + 1].station_m < station_m) ++k;
  const double xi = (station_m - sections[k].station_m) / (sections[k + 1].station_m - sections[k].station_m);
  const auto& nodes = beam_nodes_[beam];
  return (1 - xi) * node_kinematics_[nodes[k]] + xi * node_kinematics_[nodes[k + 1]];
}

MatrixOverride LinearModel::aft_fuselage_matrices() const { return own_aft_; }

std::string LinearModel::aft_fuselage_source() const {
  if (aircraft_.aft_fuselage_override) return aircraft_.aft_fuselage_override->source;
  return own_aft_.source.empty() ? "beam sections" : own_aft_.source;  // the case's sections, or the deck
}

Eigen::VectorXd LinearModel::thrust_force(double thrust_N) const {
  return thrust_map_.transpose() * (-thrust_N * Vector3d::UnitX());
}

Eigen::MatrixXd LinearModel::follower_stiffness(const Eigen::VectorXd& q, const Eigen::Vector4d& u,
                                                double thrust_N) const {
  const int n = size();
  MatrixXd kf = MatrixXd::Zero(n, n);
  // Lift rotates with roll (about the wind axis x): F = N0 * (roll x n).
  MatrixXd roll = MatrixXd::Zero(3, n);
  roll.row(0) = rigid_rotation_.row(0);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd normal = normal_forces_N(q, zero, u, Eigen::VectorXd::Zero(static_cast<int>(strips_.size())));
  for (std::size_t e = 0; e < strips_.size(); ++e) {
    const auto& s = strips_[e];
    kf += s.force_map.transpose() * (-normal(static_cast<int>(e)) * skew(s.normal)) * roll;
  }
  // Thrust is body-fixed: rotates with pitch and yaw, F = -T (theta x x).
  MatrixXd pitch_yaw = rigid_rotation_;
  pitch_yaw.row(0).setZero();
  kf += thrust_map_.transpose() * (thrust_N * skew(Vector3d::UnitX())) * pitch_yaw;
  return kf;
}

std::vector<LoadVector> LinearModel::force_summation(const Eigen::VectorXd& q, const Eigen::Vector4d& u) const {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(size());
  return force_summation(q, zero, zero, u, Eigen::VectorXd::Zero(static_cast<int>(strips_.size())));
}

std::vector<LoadVector> LinearModel::force_summation(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                                     const Eigen::VectorXd& qdd, const Eigen::Vector4d& u,
                                                     const Eigen::VectorXd& w, const std::vector<int>& only,
                                                     const Eigen::VectorXd* alpha_offset,
                                                     const Eigen::VectorXd* turned_normal_N) const {
  std::vector<Vector3d> force(node_position_.size(), Vector3d::Zero());
  std::vector<Vector3d> moment(node_position_.size(), Vector3d::Zero());
  for (const auto& a : applications_) {
    force[a.node] += a.force0;
    moment[a.node] += a.moment0;
  }
  const double roll = q(2);
  const Eigen::VectorXd normal = normal_forces_N(q, qd, u, w, alpha_offset);
  if (turned_normal_N != nullptr && turned_normal_N->size() != normal.size()) {
    throw InvalidInput("force_summation: " + std::to_string(turned_normal_N->size()) + " turned normal forces for " +
                       std::to_string(normal.size()) + " aerodynamic elements");
  }
  for (std::size_t s = 0; s < strips_.size(); ++s) {
    const auto& sd = strips_[s];
    const auto& l = strip_lumping_[s];
    // Lift along the normal, turned with the roll angle (about the wind axis).
    const double turned = turned_normal_N != nullptr ? (*turned_normal_N)(static_cast<int>(s)) : normal(static_cast<int>(s));
    const Vector3d f = normal(static_cast<int>(s)) * sd.normal + turned * roll * Vector3d::UnitX().cross(sd.normal);
    for (int side = 0; side < 2; ++side) {
      if (l.weight[side] == 0) continue;
      force[l.node[side]] += l.weight[side] * f;
      moment[l.node[side]] += l.weight[side] * l.ac_offset.cross(f);
    }
  }
  for (const auto& l : strip_moments_) {
    const Vector3d m = l.moment_axis * (l.pitch_damping * l.pitch_rate.dot(qd));
    for (int side = 0; side < 2; ++side) moment[l.node[side]] += l.weight[side] * m;
  }
  for (const auto& in : inertia_) {
    const Eigen::Matrix<double, 6, 1> acc = in.kinematics * qdd;
    const Eigen::Matrix<double, 6, 1> f = -(in.body * acc);
    force[in.node] += f.head<3>();
    moment[in.node] += f.tail<3>() + in.offset.cross(Vector3d(f.head<3>()));
  }
  if (override_rows_.size() > 0) {
    const Eigen::VectorXd g = -(override_mass_ * (override_rows_ * qdd));
    for (std::size_t k = 0; k < override_node_.size(); ++k) {
      (override_rotation_[k] ? moment : force)[override_node_[k]] += override_axis_[k] * g(static_cast<int>(k));
    }
  }
  std::vector<int> list = only;
  if (list.empty()) {
    for (std::size_t st = 0; st < stations_.size(); ++st) list.push_back(static_cast<int>(st));
  }
  std::vector<LoadVector> out(stations_.size(), LoadVector::Zero());
  for (int st : list) {
    Vector3d fs = Vector3d::Zero(), ms = Vector3d::Zero();
    for (std::size_t nd = 0; nd < node_position_.size(); ++nd) {
      if (!outboard_[st][nd]) continue;
      fs += force[nd];
      ms += moment[nd] + (node_position_[nd] - stations_[st].position_m).cross(force[nd]);
    }
    out[st].head<3>() = stations_[st].axes.transpose() * fs;
    out[st].tail<3>() = stations_[st].axes.transpose() * ms;
  }
  return out;
}

}  // namespace flexmdo::loads
