#include "flexmdo/loads/analysis.hpp"

#include "flexmdo/loads/gust.hpp"
#include "flexmdo/util/errors.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <future>
#include <thread>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <type_traits>

namespace flexmdo::loads {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

bool is_rigid(DofType t) {
  return t == DofType::RigidLateral || t == DofType::RigidPlunge || t == DofType::RigidRoll ||
         t == DofType::RigidPitch || t == DofType::RigidYaw;
}

std::vector<int> elastic_indices(const LinearModel& m) {
  std::vector<int> e;
  for (int k = 0; k < m.size(); ++k) if (!is_rigid(m.dofs()[k].type)) e.push_back(k);
  return e;
}

MatrixXd pick(const MatrixXd& a, const std::vector<int>& rows, const std::vector<int>& cols) {
  MatrixXd out(rows.size(), cols.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < cols.size(); ++j) out(i, j) = a(rows[i], cols[j]);
  return out;
}

std::string group_of(BeamRole r) {
  switch (r) {
    case BeamRole::ForeFuselage:
    case BeamRole::AftFuselage: return "fuselage";
    case BeamRole::LeftWing:
    case BeamRole::RightWing: return "wing";
    case BeamRole::LeftHorizontalTail:
    case BeamRole::RightHorizontalTail: return "horizontal tail";
    case BeamRole::VerticalTail: return "vertical tail";
  }
  return "?";
}

std::string describe(const LinearModel& model, const VectorXd& shape) {
  const VectorXd energy = shape.cwiseProduct(model.mass() * shape);
  std::map<std::string, double> by_group;
  double rigid = 0, torsion = 0, bending = 0, lateral = 0, vertical = 0;
  double right_tip = 0, left_tip = 0;
  const auto& beams = model.aircraft().beams;
  for (int k = 0; k < model.size(); ++k) {
    const auto& d = model.dofs()[k];
    const double e = std::abs(energy(k));
    if (is_rigid(d.type)) {
      rigid += e;
      continue;
    }
    by_group[group_of(beams[d.beam].role)] += e;
    if (d.type == DofType::Torsion) torsion += e;
    else bending += e;
    if (d.type == DofType::Translation && is_fuselage(beams[d.beam].role)) {
      if (std::abs(d.axis.y()) > 0.5) lateral += e;
      else if (std::abs(d.axis.z()) > 0.5) vertical += e;  // not axial (a Nastran fuselage's x)
    }
    const bool normal = d.type == DofType::Translation && std::abs(d.axis.z()) > 0.5;
    if (normal && beams[d.beam].role == BeamRole::RightWing) right_tip = shape(k);
    if (normal && beams[d.beam].role == BeamRole::LeftWing) left_tip = shape(k);
  }
  std::string best = "rigid body";
  double best_e = rigid;
  for (const auto& [g, e] : by_group) {
    if (e > best_e) {
      best = g;
      best_e = e;
    }
  }
  if (best == "rigid body") return best;
  std::string kind = torsion > bending ? "torsion" : "bending";
  if (best == "fuselage" && kind == "bending") kind = lateral > vertical ? "lateral bending" : "vertical bending";
  std::string sym;
  if (best == "wing" || best == "horizontal tail") {
    sym = right_tip * left_tip >= 0 ? " (symmetric)" : " (antisymmetric)";
  }
  return best + " " + kind + sym;
}

std::vector<Mode> modes_of(const LinearModel& model, const std::vector<int>& dofs) {
  const MatrixXd k = pick(model.stiffness(), dofs, dofs);
  const MatrixXd m = pick(model.mass(), dofs, dofs);
  Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> es(k, m);
  if (es.info() != Eigen::Success) throw InvalidInput("the mass matrix is not positive definite");
  std::vector<Mode> out;
  for (int i = 0; i < es.eigenvalues().size(); ++i) {
    Mode mode;
    const double lambda = std::max(0.0, es.eigenvalues()(i));
    mode.frequency_hz = std::sqrt(lambda) / (2 * M_PI);
    mode.shape = VectorXd::Zero(model.size());
    for (std::size_t j = 0; j < dofs.size(); ++j) mode.shape(dofs[j]) = es.eigenvectors()(j, i);
    mode.description = describe(model, mode.shape);
    out.push_back(std::move(mode));
  }
  return out;
}

}  // namespace

std::vector<Mode> clamped_modes(const LinearModel& model) {
  const auto e = elastic_indices(model);
  if (e.empty()) return {};
  return modes_of(model, e);
}

std::vector<Mode> free_modes(const LinearModel& model) {
  std::vector<int> all(model.size());
  for (int k = 0; k < model.size(); ++k) all[k] = k;
  return modes_of(model, all);
}

namespace {

// A trim outside the range where the linear model means anything is an
// input error: say which attitude it needed and what usually causes it.
void check_trim(const LinearModel& model, const TrimResult& t) {
  constexpr double kMaxAlphaDeg = 20, kMaxElevatorDeg = 30;
  const double alpha_deg = t.angle_of_attack_rad * 180 / M_PI;
  const double elevator_deg = t.elevator_rad * 180 / M_PI;
  if (std::isfinite(alpha_deg) && std::abs(alpha_deg) <= kMaxAlphaDeg && std::isfinite(elevator_deg) &&
      std::abs(elevator_deg) <= kMaxElevatorDeg) {
    return;
  }
  double area = 0, slope = 0;
  const Eigen::VectorXd per_rad = model.aero_influence().rowwise().sum();  // normal force per q per rad, uniform alpha
  for (std::size_t e = 0; e < model.strips().size(); ++e) {
    const auto& s = model.strips()[e];
    if (std::abs(s.normal.z()) < 0.5) continue;
    area += s.area_m2 * std::abs(s.normal.z());
    slope += per_rad(static_cast<int>(e)) * std::abs(s.normal.z());
  }
  const double q = 0.5 * model.density_kg_per_m3() * model.airspeed_m_per_s() * model.airspeed_m_per_s();
  const std::string cl = area > 0 ? format_value(model.weight_N() / (q * area)) : std::string("infinite (no lifting area)");
  throw InvalidInput("trim: level flight needs an angle of attack of " + format_value(alpha_deg) + " deg and an elevator of " +
                     format_value(elevator_deg) + " deg; the linear model holds for |alpha| <= " +
                     format_value(kMaxAlphaDeg) + " deg and |elevator| <= " + format_value(kMaxElevatorDeg) +
                     " deg. The weight " + format_value(model.weight_N()) + " N at dynamic pressure " + format_value(q) +
                     " Pa (density " + format_value(model.density_kg_per_m3()) + " kg/m^3, airspeed " +
                     format_value(model.airspeed_m_per_s()) + " m/s) over " + format_value(area) +
                     " m^2 of lifting surface asks C_L = " + cl + " (mean lift slope " +
                     format_value(area > 0 ? slope / area : 0.0) +
                     " /rad): check flight.air_density_kg_per_m3, flight.true_airspeed_m_per_s, the masses, the "
                     "strips' lift slopes and the tail's control effectiveness");
}

}  // namespace

TrimResult trim(const LinearModel& model) {
  TrimResult t;
  const int n = model.size();
  const auto& rd = model.aircraft().options.rigid_dofs;
  t.thrust_N = model.total_drag_N();
  t.weight_N = model.weight_N();
  const VectorXd q0 = model.constant_force() + model.thrust_force(t.thrust_N);
  const MatrixXd keff = model.stiffness() - model.aero_stiffness() -
                        model.follower_stiffness(VectorXd::Zero(n), Eigen::Vector4d::Zero(), t.thrust_N);
  const auto elastic = elastic_indices(model);
  std::vector<int> rows = elastic, cols = elastic;
  const bool solve_alpha = rd.plunge;
  const bool solve_elevator = rd.pitch && model.control_force().col(kElevator).norm() > 0 && solve_alpha;
  if (solve_alpha) {
    rows.push_back(1);
    cols.push_back(3);  // the pitch attitude is the trim angle of attack
  }
  if (solve_elevator) rows.push_back(3);
  const int nu = static_cast<int>(cols.size()) + (solve_elevator ? 1 : 0);
  MatrixXd a(rows.size(), nu);
  VectorXd rhs(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < cols.size(); ++j) a(i, j) = keff(rows[i], cols[j]);
    if (solve_elevator) a(i, nu - 1) = -model.control_force()(rows[i], kElevator);
    rhs(i) = q0(rows[i]);
  }
  t.q = VectorXd::Zero(n);
  if (!rows.empty()) {
    const VectorXd x = a.fullPivLu().solve(rhs);
    for (std::size_t j = 0; j < cols.size(); ++j) t.q(cols[j]) = x(j);
    if (solve_elevator) t.controls(kElevator) = x(nu - 1);
  }
  t.angle_of_attack_rad = t.q(3);
  t.elevator_rad = t.controls(kElevator);
  const VectorXd residual = keff * t.q - q0 - model.control_force() * t.controls;
  double scale = 0, worst = 0;
  for (int r : rows) {
    scale = std::max(scale, std::abs(q0(r)));
    worst = std::max(worst, std::abs(residual(r)));
  }
  t.residual_norm = scale > 0 ? worst / scale : worst;
  t.normal_forces_N = model.normal_forces_N(t.q, VectorXd::Zero(n), t.controls,
                                            VectorXd::Zero(static_cast<int>(model.strips().size())));
  for (std::size_t e = 0; e < model.strips().size(); ++e) {
    t.lift_N += t.normal_forces_N(static_cast<int>(e)) * model.strips()[e].normal.z();
  }
  // Static loads: spring forces where the beams have stiffness, force
  // summation for the rest (axial, in-plane).
  const VectorXd spring = model.load_recovery() * t.q;
  const auto summed = model.force_summation(t.q, t.controls);
  t.loads.resize(model.stations().size());
  const bool springs = model.aircraft().options.include_elastic;  // a rigid aircraft has none
  for (std::size_t s = 0; s < t.loads.size(); ++s) {
    const bool fus = is_fuselage(model.aircraft().beams[model.stations()[s].beam].role);
    const LoadVector stiff = LinearModel::stiff_components(fus);
    const bool summation = model.stations()[s].by_force_summation;  // no spring crosses it
    for (int c = 0; c < 6; ++c) {
      t.loads[s](c) = (springs && stiff(c) > 0 && !summation) ? spring(6 * static_cast<int>(s) + c) : summed[s](c);
    }
  }
  check_trim(model, t);
  return t;
}

StateSpace state_space(const LinearModel& model, const TrimResult& trim, const std::vector<Mode>* free) {
  StateSpace ss;
  const auto& opt = model.aircraft().options;
  const int n = model.size();
  const bool active[5] = {opt.rigid_dofs.lateral, opt.rigid_dofs.plunge, opt.rigid_dofs.roll,
                          opt.rigid_dofs.pitch, opt.rigid_dofs.yaw};
  std::vector<int> rigid;
  for (int k = 0; k < 5; ++k) if (active[k]) rigid.push_back(k);
  // Elastic coordinates: the free-free elastic modes of the aircraft with
  // the active rigid DOFs (mean axes: mass-orthogonal to the rigid motions,
  // so a rigid-body control law feeds back little elastic motion).
  std::vector<int> active_dofs = rigid;
  for (int k : elastic_indices(model)) active_dofs.push_back(k);
  std::vector<Mode> modes =
      (free != nullptr && rigid.size() == 5) ? *free : modes_of(model, active_dofs);
  modes.erase(modes.begin(), modes.begin() + std::min<std::size_t>(rigid.size(), modes.size()));
  if (opt.elastic_mode_count > 0) {
    if (static_cast<int>(modes.size()) > opt.elastic_mode_count) modes.resize(opt.elastic_mode_count);
    ss.mode_selection = "the lowest " + std::to_string(modes.size()) + " (elastic_mode_count = " +
                        std::to_string(opt.elastic_mode_count) + ")";
  } else {
    std::size_t keep = 0;
    while (keep < modes.size() && modes[keep].frequency_hz <= opt.mode_cutoff_frequency_hz) ++keep;
    modes.resize(keep);
    ss.mode_selection = "every mode up to mode_cutoff_frequency_hz = " + format_value(opt.mode_cutoff_frequency_hz) +
                        " Hz (" + std::to_string(keep) + " modes)";
  }
  ss.retained_modes = static_cast<int>(modes.size());
  ss.aerodynamics = to_string(model.aero_method());
  ss.highest_retained_hz = modes.empty() ? 0.0 : modes.back().frequency_hz;
  const int nr = static_cast<int>(rigid.size()), nm = static_cast<int>(modes.size());
  const int nxi = nr + nm;
  MatrixXd t = MatrixXd::Zero(n, nxi);
  std::vector<std::string> labels;
  for (int i = 0; i < nr; ++i) {
    t(rigid[i], i) = 1;
    labels.push_back(model.dofs()[rigid[i]].label);
  }
  for (int j = 0; j < nm; ++j) {
    t.col(nr + j) = modes[j].shape;
    labels.push_back("mode " + std::to_string(j + 1) + " (" + modes[j].description + ")");
  }
  ss.coordinates = t;
  // Unsteady strips: the circulatory lift answers a change of angle at once
  // with phi(0) = 1 - A1 - A2 of its steady value, the rest through the lag
  // states below (Wagner); the pitch-damping term stays quasi-steady.
  const bool unsteady = model.aircraft().aerodynamics.unsteady;
  const double phi0 = unsteady ? 1 - kWagner[0].amplitude - kWagner[1].amplitude : 1.0;
  const MatrixXd keff = model.stiffness() - phi0 * model.aero_stiffness() -
                        model.follower_stiffness(trim.q, trim.controls, trim.thrust_N);
  const MatrixXd mx = t.transpose() * model.mass() * t;
  const MatrixXd kx = t.transpose() * keff * t;
  MatrixXd cx = -(t.transpose() * (phi0 * (model.aero_damping() - model.pitch_damping()) + model.pitch_damping()) * t);
  for (int j = 0; j < nm; ++j) {
    cx(nr + j, nr + j) += 2 * opt.structural_damping_ratio * 2 * M_PI * modes[j].frequency_hz;
  }
  MatrixXd bu_dyn = model.control_force();
  bu_dyn.leftCols(kThrust) *= phi0;  // the surfaces' controls lag like any angle; thrust does not
  const MatrixXd bx = t.transpose() * bu_dyn;
  // The control law is designed on the quasi-steady rigid aircraft whatever
  // the aerodynamics, so that the unsteady option changes the aircraft only.
  const double lag = 1 - phi0;
  const MatrixXd kx_design = kx - lag * (t.transpose() * model.aero_stiffness() * t);
  const MatrixXd cx_design = cx - lag * (t.transpose() * (model.aero_damping() - model.pitch_damping()) * t);
  const MatrixXd bx_design = t.transpose() * model.control_force();
  const MatrixXd gx = t.transpose() * model.gust_force();
  // Displacement states: all coordinates but the lateral and vertical translations.
  std::vector<int> disp;
  for (int i = 0; i < nxi; ++i) {
    if (i < nr && (rigid[i] == 0 || rigid[i] == 1)) continue;
    disp.push_back(i);
  }
  const int nd = static_cast<int>(disp.size());
  const int ne = static_cast<int>(model.strips().size());
  const int nlag = unsteady ? 2 * ne : 0;
  const int nx = nd + nxi + nlag;
  MatrixXd s = MatrixXd::Zero(nd, nxi);
  for (int i = 0; i < nd; ++i) s(i, disp[i]) = 1;
  Eigen::LLT<MatrixXd> llt(mx);
  if (llt.info() != Eigen::Success) {
    throw InvalidInput("the generalized mass matrix is not positive definite: a DOF without inertia");
  }
  ss.a = MatrixXd::Zero(nx, nx);
  ss.a.block(0, nd, nd, nxi) = s;
  ss.a.block(nd, 0, nxi, nd) = -llt.solve(kx * s.transpose());
  ss.a.block(nd, nd, nxi, nxi) = -llt.solve(cx);
  ss.b_control = MatrixXd::Zero(nx, kControlCount);
  ss.b_control.block(nd, 0, nxi, kControlCount) = llt.solve(bx);
  ss.b_gust = MatrixXd::Zero(nx, gx.cols());
  ss.b_gust.block(nd, 0, nxi, gx.cols()) = llt.solve(gx);
  if (unsteady) {
    // Wagner lag states per strip and exponential k: z_k' = beta_k (A_k alpha - z_k),
    // beta_k = b_k 2V/c, alpha the strip's quasi-steady angle change; the
    // strip's circulatory angle is phi(0) alpha + z_1 + z_2 (R.T. Jones).
    ss.unsteady = true;
    ss.lag_state_begin = nd + nxi;
    const MatrixXd& fq = model.circulatory_force();  // n x ne, per rad of each strip's angle
    MatrixXd alpha_q(ne, n), alpha_qd(ne, n), alpha_u(ne, kControlCount);
    for (int e = 0; e < ne; ++e) {
      alpha_q.row(e) = model.strips()[e].alpha_q;
      alpha_qd.row(e) = model.strips()[e].alpha_qdot;
      alpha_u.row(e) = model.strips()[e].alpha_u;
    }
    ss.lag_alpha_state = MatrixXd::Zero(ne, nx);
    ss.lag_alpha_state.leftCols(nd) = alpha_q * t * s.transpose();
    ss.lag_alpha_state.block(0, nd, ne, nxi) = alpha_qd * t;
    ss.lag_alpha_control = alpha_u;
    const MatrixXd lag_force = llt.solve(t.transpose() * fq);  // nxi x ne
    ss.kussner_rates_per_s = MatrixXd(ne, 2);
    for (int k = 0; k < 2; ++k) {
      const int z = ss.lag_state_begin + k * ne;
      VectorXd beta(ne);
      for (int e = 0; e < ne; ++e) {
        const double semichord_time = 0.5 * model.strips()[e].chord_m / model.airspeed_m_per_s();
        beta(e) = kWagner[k].rate / semichord_time;
        ss.kussner_rates_per_s(e, k) = kKussner[k].rate / semichord_time;
      }
      ss.a.block(nd, z, nxi, ne) = lag_force;
      ss.a.block(z, 0, ne, nx) += kWagner[k].amplitude * beta.asDiagonal() * ss.lag_alpha_state;
      ss.a.block(z, z, ne, ne) -= MatrixXd(beta.asDiagonal());
      ss.b_control.block(z, 0, ne, kControlCount) = kWagner[k].amplitude * beta.asDiagonal() * alpha_u;
    }
  }
  ss.displacement_states = nd;
  ss.displacement_coordinates = disp;
  for (int i = 0; i < nd; ++i) ss.state_labels.push_back(labels[disp[i]]);
  for (int i = 0; i < nxi; ++i) ss.state_labels.push_back("d/dt " + labels[i]);
  for (int k = 0; k < (unsteady ? 2 : 0); ++k) {
    for (int e = 0; e < ne; ++e) {
      ss.state_labels.push_back("Wagner lag " + std::to_string(k + 1) + " of element " + std::to_string(e));
    }
  }
  for (int i = 0; i < nr; ++i) if (rigid[i] == 1) ss.plunge_velocity_state = nd + i;
  ss.load_output = MatrixXd::Zero(model.load_recovery().rows(), nx);
  ss.load_output.leftCols(nd) = model.load_recovery() * t * s.transpose();
  // n_z - 1 = a_z(c.g.) / g: the plunge row of M q'' is the total mass times
  // the vertical acceleration of the centre of mass.
  ss.nz_acceleration = model.mass().row(1) * t / (model.mass()(1, 1) * kGravity_m_per_s2);
  for (int i = 0; i < nd; ++i) {
    if (disp[i] < nr && rigid[disp[i]] == 3) ss.pitch_state = i;
  }
  for (int i = 0; i < nr; ++i) if (rigid[i] == 3) ss.pitch_rate_state = nd + i;
  for (const auto& strip : model.strips()) ss.strip_delays_s.push_back(strip.penetration_delay_s);

  // Closed-loop gain: LQR on the rigid aircraft (elastic coordinates held),
  // applied to the flexible one; its stability is checked on the full model.
  ss.gain = MatrixXd::Zero(kControlCount, nx);
  if (opt.control_law == ControlLaw::Lqr && nr > 0) {
    std::vector<int> rdisp;
    for (int i = 0; i < nd; ++i) if (disp[i] < nr) rdisp.push_back(i);
    const int nrd = static_cast<int>(rdisp.size());
    std::vector<int> rig(nr);
    for (int i = 0; i < nr; ++i) rig[i] = i;
    const MatrixXd mr = pick(mx, rig, rig), kr = pick(kx_design, rig, rig), cr = pick(cx_design, rig, rig);
    MatrixXd sr = MatrixXd::Zero(nrd, nr);
    for (int i = 0; i < nrd; ++i) sr(i, disp[rdisp[i]]) = 1;
    const std::vector<int> controls = {kElevator, kAileron, kRudder};
    MatrixXd br(nr, controls.size());
    for (std::size_t c = 0; c < controls.size(); ++c) br.col(c) = bx_design.block(0, controls[c], nr, 1);
    const int nxr = nrd + nr;
    MatrixXd ar = MatrixXd::Zero(nxr, nxr);
    Eigen::LLT<MatrixXd> lr(mr);
    ar.topRightCorner(nrd, nr) = sr;
    ar.bottomLeftCorner(nr, nrd) = -lr.solve(kr * sr.transpose());
    ar.bottomRightCorner(nr, nr) = -lr.solve(cr);
    MatrixXd brx = MatrixXd::Zero(nxr, controls.size());
    brx.bottomRows(nr) = lr.solve(br);
    const MatrixXd q = opt.lqr_state_weight * MatrixXd::Identity(nxr, nxr);
    MatrixXd r = opt.lqr_control_weight * MatrixXd::Identity(controls.size(), controls.size());
    for (std::size_t c = 0; c < controls.size(); ++c) {
      if (brx.col(c).norm() == 0) r(c, c) = 1.0;  // no such control surface: weight irrelevant
    }
    const MatrixXd gr = lqr_gain(ar, brx, q, r, &ss.care);
    for (std::size_t c = 0; c < controls.size(); ++c) {
      for (int i = 0; i < nrd; ++i) ss.gain(controls[c], rdisp[i]) = gr(c, i);
      for (int i = 0; i < nr; ++i) ss.gain(controls[c], nd + i) = gr(c, nrd + i);
    }
    ss.lqr = true;
  }
  ss.a_closed = ss.a - ss.b_control * ss.gain;
  return ss;
}

Stability stability(const StateSpace& ss, double tolerance) {
  Stability out;
  out.tolerance_per_s = tolerance;
  Eigen::EigenSolver<MatrixXd> cl(ss.a_closed, false), ol(ss.a, false);
  out.max_real_part_per_s = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < cl.eigenvalues().size(); ++i) {
    const std::complex<double> e = cl.eigenvalues()(i);
    out.eigenvalues.push_back(e);
    if (std::abs(e) <= tolerance) {
      ++out.neutral_count;  // a neutral rigid-body mode (heading, say): neither growing nor decaying
      continue;
    }
    out.max_real_part_per_s = std::max(out.max_real_part_per_s, e.real());
  }
  for (int i = 0; i < ol.eigenvalues().size(); ++i) out.open_loop.push_back(ol.eigenvalues()(i));
  out.stable = out.max_real_part_per_s <= tolerance;
  const std::string neutral =
      out.neutral_count == 0 ? ""
                             : "; " + std::to_string(out.neutral_count) + " neutral eigenvalue(s) within " +
                                   format_value(tolerance) + " 1/s of zero";
  out.message = out.stable ? "no closed-loop eigenvalue has a real part above " + format_value(tolerance) + " 1/s" + neutral
                           : "UNSTABLE: a closed-loop eigenvalue has real part " +
                                 format_value(out.max_real_part_per_s) + " 1/s > " + format_value(tolerance) + neutral;
  return out;
}

std::vector<GustCase> gust_cases(const Aircraft& a) {
  const double rho = air_density(a.flight);
  const double v = a.flight.true_airspeed_m_per_s;
  std::vector<double> gradients = a.gust.gradients_m;
  if (a.gust.duration_s > 0) gradients = {0.5 * v * a.gust.duration_s};
  std::vector<GustCase> out;
  for (double h : gradients) {
    double u_eas = a.gust.design_velocity_eas_m_per_s;
    if (u_eas == 0) {
      const double fg = cs25_alleviation_factor(a.gust.max_landing_mass_kg, a.gust.max_takeoff_mass_kg,
                                                a.gust.max_zero_fuel_mass_kg,
                                                a.gust.max_operating_altitude_m, a.flight.altitude_m);
      u_eas = cs25_design_gust_velocity_eas_m_per_s(
          cs25_reference_gust_velocity_eas_m_per_s(a.flight.altitude_m), fg, h);
    }
    const double u = eas_to_tas(u_eas, rho);
    out.push_back({h, 1.0, u});
    if (a.gust.up_and_down) out.push_back({h, -1.0, u});
  }
  return out;
}

double kussner_one_minus_cos(double amplitude, double gradient_m, double v, double t, double rate1, double rate2) {
  if (t <= 0) return 0;
  const double period = 2 * gradient_m / v, omega = 2 * M_PI / period;
  double out = 0;
  const double rates[2] = {rate1, rate2};
  for (int k = 0; k < 2; ++k) {
    const double a = kKussner[k].amplitude, b = rates[k];
    const double tt = std::min(t, period);
    // z' = b (a u - z), u = U/2 (1 - cos omega t), z(0) = 0, up to the gust's end ...
    double z = a * 0.5 * amplitude *
               ((1 - std::exp(-b * tt)) -
                b * (b * std::cos(omega * tt) + omega * std::sin(omega * tt) - b * std::exp(-b * tt)) /
                    (b * b + omega * omega));
    // ... then the free decay.
    if (t > period) z *= std::exp(-b * (t - period));
    out += z;
  }
  return out;
}

namespace {

// Whether the strips see the gust through Kussner's lag (unsteady strips):
// their inputs then decay after the gust, never end.
bool kussner_lagged(const StateSpace& ss) {
  return ss.kussner_rates_per_s.rows() == static_cast<Eigen::Index>(ss.strip_delays_s.size());
}

// When the gust has passed the last strip (quasi-steady strips: every strip
// velocity is zero from then on).
double gust_end_s(const StateSpace& ss, const GustCase& g, double v) {
  double delay = 0;
  for (double d : ss.strip_delays_s) delay = std::max(delay, d);
  return delay + 2 * g.gradient_m / v;
}

}  // namespace

VectorXd gust_inputs(const StateSpace& ss, const GustCase& g, double v, double t) {
  VectorXd w(ss.strip_delays_s.size());
  gust_inputs_into(ss, g, v, t, w);
  return w;
}

void gust_inputs_into(const StateSpace& ss, const GustCase& g, double v, double t, Eigen::Ref<VectorXd> w) {
  const bool lagged = kussner_lagged(ss);
  for (std::size_t s = 0; s < ss.strip_delays_s.size(); ++s) {
    const double local = t - ss.strip_delays_s[s];
    w(s) = g.sign * (lagged ? kussner_one_minus_cos(g.amplitude_tas_m_per_s, g.gradient_m, v, local,
                                                    ss.kussner_rates_per_s(s, 0), ss.kussner_rates_per_s(s, 1))
                            : one_minus_cos(g.amplitude_tas_m_per_s, g.gradient_m, v * local));
  }
}

namespace {

struct CvodeData {
  const MatrixXd* a;
  const StateSpace* ss;
  GustCase gust;
  double v;
};

int cvode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<CvodeData*>(user);
  const int n = static_cast<int>(d->a->rows());
  Eigen::Map<const VectorXd> x(N_VGetArrayPointer(y), n);
  Eigen::Map<VectorXd> dx(N_VGetArrayPointer(ydot), n);
  dx.noalias() = (*d->a) * x;
  dx.noalias() += d->ss->b_gust * gust_inputs(*d->ss, d->gust, d->v, t);
  return 0;
}

int cvode_jac(sunrealtype, N_Vector, N_Vector, SUNMatrix j, void* user, N_Vector, N_Vector, N_Vector) {
  auto* d = static_cast<CvodeData*>(user);
  const auto n = static_cast<std::size_t>(d->a->rows());
  std::memcpy(SUNDenseMatrix_Data(j), d->a->data(), n * n * sizeof(double));  // both column-major
  return 0;
}

std::vector<double> output_times(const IntegrationOptions& o) {
  const int count = static_cast<int>(std::floor(o.time_span_s * o.output_rate_hz + 1e-9));
  std::vector<double> t(count + 1);
  for (int i = 0; i <= count; ++i) t[i] = i / o.output_rate_hz;
  return t;
}

// A direct SUNLinearSolver on Eigen's partial-pivoting LU: SUNDIALS's own
// dense LU is unvectorized and was 80 % of the integration time here.
struct EigenLuContent {
  Eigen::PartialPivLU<MatrixXd> lu;
  int last_flag = 0;
};

SUNLinearSolver_Type eigen_lu_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID eigen_lu_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int eigen_lu_setup(SUNLinearSolver s, SUNMatrix a) {
  auto* c = static_cast<EigenLuContent*>(s->content);
  const auto n = static_cast<Eigen::Index>(SUNDenseMatrix_Rows(a));
  c->lu.compute(Eigen::Map<const MatrixXd>(SUNDenseMatrix_Data(a), n, n));
  const double det = std::abs(c->lu.matrixLU().diagonal().prod());
  c->last_flag = (det == 0 || !std::isfinite(det)) ? 1 : 0;
  return c->last_flag;  // > 0: recoverable, CVODE retries with a smaller step
}
int eigen_lu_solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  auto* c = static_cast<EigenLuContent*>(s->content);
  const auto n = static_cast<Eigen::Index>(N_VGetLength(b));
  Eigen::Map<VectorXd>(N_VGetArrayPointer(x), n) = c->lu.solve(Eigen::Map<const VectorXd>(N_VGetArrayPointer(b), n));
  return 0;
}
sunindextype eigen_lu_last_flag(SUNLinearSolver s) { return static_cast<EigenLuContent*>(s->content)->last_flag; }
int eigen_lu_free(SUNLinearSolver s) {
  delete static_cast<EigenLuContent*>(s->content);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return 0;
}

SUNLinearSolver make_eigen_lu(SUNContext ctx) {
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  s->ops->gettype = eigen_lu_type;
  s->ops->getid = eigen_lu_id;
  s->ops->setup = eigen_lu_setup;
  s->ops->solve = eigen_lu_solve;
  s->ops->lastflag = eigen_lu_last_flag;
  s->ops->free = eigen_lu_free;
  s->content = new EigenLuContent();
  return s;
}

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE ") + what + " failed with flag " + std::to_string(flag));
}

}  // namespace

Response integrate_gust(const StateSpace& ss, const GustCase& gust, double v, const IntegrationOptions& o) {
  Response r;
  r.time_s = output_times(o);
  const MatrixXd& a = o.closed_loop ? ss.a_closed : ss.a;
  const int n = static_cast<int>(a.rows());
  r.states = MatrixXd::Zero(n, r.time_s.size());
  CvodeData data{&a, &ss, gust, v};
  // Every SUNDIALS object freed by its owner, in reverse order, whatever throws.
  struct Context {
    SUNContext ctx = nullptr;
    ~Context() { SUNContext_Free(&ctx); }
  } context;
  check(SUNContext_Create(nullptr, &context.ctx), "SUNContext_Create");
  SUNContext ctx = context.ctx;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, void (*)(N_Vector)> y(N_VNew_Serial(n, ctx), N_VDestroy);
  N_VConst(0.0, y.get());
  struct Memory {
    void* mem;
    ~Memory() { CVodeFree(&mem); }
  } cvode{CVodeCreate(CV_BDF, ctx)};
  void* mem = cvode.mem;
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, void (*)(SUNMatrix)> jm(SUNDenseMatrix(n, n, ctx), SUNMatDestroy);
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, int (*)(SUNLinearSolver)> ls(make_eigen_lu(ctx),
                                                                                      SUNLinSolFree);
  if (y == nullptr || mem == nullptr || jm == nullptr || ls == nullptr) {
    throw std::runtime_error("CVODE: could not allocate the integrator for " + std::to_string(n) + " states");
  }
  check(CVodeInit(mem, cvode_rhs, 0.0, y.get()), "CVodeInit");
  std::unique_ptr<std::remove_pointer_t<N_Vector>, void (*)(N_Vector)> atol(nullptr, N_VDestroy);
  if (o.absolute_tolerances.size() > 0) {
    if (o.absolute_tolerances.size() != n || !(o.absolute_tolerances.array() > 0).all()) {
      throw InvalidInput("integrate_gust: " + std::to_string(o.absolute_tolerances.size()) +
                         " absolute tolerances for " + std::to_string(n) + " states; each must be > 0");
    }
    atol.reset(N_VNew_Serial(n, ctx));
    if (atol == nullptr) throw std::runtime_error("CVODE: could not allocate the absolute tolerances");
    Eigen::Map<VectorXd>(N_VGetArrayPointer(atol.get()), n) = o.absolute_tolerances;
    check(CVodeSVtolerances(mem, o.relative_tolerance, atol.get()), "CVodeSVtolerances");
  } else {
    check(CVodeSStolerances(mem, o.relative_tolerance, o.absolute_tolerance), "CVodeSStolerances");
  }
  check(CVodeSetUserData(mem, &data), "CVodeSetUserData");
  check(CVodeSetLinearSolver(mem, ls.get(), jm.get()), "CVodeSetLinearSolver");
  check(CVodeSetJacFn(mem, cvode_jac), "CVodeSetJacFn");
  check(CVodeSetMaxNumSteps(mem, 1000000), "CVodeSetMaxNumSteps");
  check(CVodeSetStabLimDet(mem, SUNTRUE), "CVodeSetStabLimDet");
  // Steps never jump over the gust: at most a tenth of its shortest rise.
  check(CVodeSetMaxStep(mem, std::max(1e-4, 0.1 * gust.gradient_m / v)), "CVodeSetMaxStep");
  sunrealtype t = 0;
  for (std::size_t k = 1; k < r.time_s.size(); ++k) {
    check(CVode(mem, r.time_s[k], y.get(), &t, CV_NORMAL), "CVode");
    r.states.col(k) = Eigen::Map<VectorXd>(N_VGetArrayPointer(y.get()), n);
  }
  long v1 = 0;
  CVodeGetNumSteps(mem, &v1); r.stats.steps = v1;
  CVodeGetNumRhsEvals(mem, &v1); r.stats.rhs_evaluations = v1;
  CVodeGetNumJacEvals(mem, &v1); r.stats.jacobian_evaluations = v1;
  CVodeGetNumErrTestFails(mem, &v1); r.stats.error_test_failures = v1;
  CVodeGetNumNonlinSolvIters(mem, &v1); r.stats.nonlinear_iterations = v1;
  sunrealtype h = 0;
  CVodeGetLastStep(mem, &h);
  r.stats.last_step_s = h;
  return r;
}

DiscreteSystem discretise(const MatrixXd& a, const MatrixXd& b, double h) {
  if (!(h > 0)) throw InvalidInput("discretise: the step " + format_value(h) + " s must be > 0");
  const int n = static_cast<int>(a.rows());
  // B on its column space (rank r <= n): the exponential is of n + 4 r, not n + 4 m.
  const Eigen::ColPivHouseholderQR<MatrixXd> qr(b);
  const int r = static_cast<int>(qr.rank());
  const MatrixXd q = MatrixXd(qr.householderQ()).leftCols(r);
  const MatrixXd rb = q.transpose() * b;  // b = q rb
  // x' = A x + q u0, u0' = u1, u1' = u2, u2' = u3, u3' = 0: u0(s) = c0 + c1 s
  // + c2 s^2/2 + c3 s^3/6 from u_j(0) = c_j. Its exponential over h gives
  // x(h) = phi x(0) + sum_j e_j c_j (e_j: blocks of the top row).
  MatrixXd m = MatrixXd::Zero(n + 4 * r, n + 4 * r);
  m.topLeftCorner(n, n) = a * h;
  m.block(0, n, n, r) = q * h;
  for (int j = 0; j < 3; ++j) m.block(n + j * r, n + (j + 1) * r, r, r) = MatrixXd::Identity(r, r) * h;
  const MatrixXd e = m.exp();
  DiscreteSystem d;
  d.step_s = h;
  d.phi = e.topLeftCorner(n, n);
  // The cubic through w(0), w(h/3), w(2h/3), w(h) in the basis s^j / j!.
  Eigen::Matrix4d v;
  for (int i = 0; i < 4; ++i) {
    const double s = i * h / 3;
    for (int j = 0; j < 4; ++j) v(i, j) = std::pow(s, j) / std::tgamma(j + 1.0);
  }
  const Eigen::Matrix4d vinv = v.inverse();  // c = vinv w
  const auto m_inputs = b.cols();
  d.holds.resize(n, 4 * m_inputs);
  for (int i = 0; i < 4; ++i) {
    MatrixXd hold = MatrixXd::Zero(n, r);
    for (int j = 0; j < 4; ++j) hold += e.block(0, n + j * r, n, r) * vinv(j, i);
    d.holds.middleCols(i * m_inputs, m_inputs) = hold * rb;
  }
  return d;
}

Response integrate_gust_discrete(const StateSpace& ss, const GustCase& gust, double v, const IntegrationOptions& o,
                                 const DiscreteSystem* system) {
  Response r;
  r.time_s = output_times(o);
  const MatrixXd& a = o.closed_loop ? ss.a_closed : ss.a;
  const int n = static_cast<int>(a.rows());
  r.states = MatrixXd::Zero(n, r.time_s.size());
  const double h = 1.0 / o.output_rate_hz;
  DiscreteSystem own;
  if (system == nullptr) {
    own = discretise(a, ss.b_gust, h);
    system = &own;
  }
  const Eigen::Index m = ss.b_gust.cols();
  if (std::abs(system->step_s - h) > 1e-12 * h || system->phi.rows() != n || system->holds.cols() != 4 * m) {
    throw InvalidInput("integrate_gust_discrete: the discrete system's step " + format_value(system->step_s) +
                       " s or size " + std::to_string(system->phi.rows()) + " x " +
                       std::to_string(system->holds.cols()) + " hold columns is not the output step " +
                       format_value(h) + " s, the " + std::to_string(n) + " states and 4 x " + std::to_string(m) +
                       " gust inputs");
  }
  // The forcing of every step at once: the inputs at t, t + h/3, t + 2h/3
  // and t + h of each step stacked in a column, times [hold0 .. hold3] in
  // one product (a matrix-vector product per step and input was most of
  // the time). Steps whose inputs are all exactly zero (after a gust
  // without lag, whose strip velocities end) need only x <- phi x.
  const std::size_t steps = r.time_s.size() - 1;
  // Without lag a strip's velocity is exactly zero once the gust has passed
  // it (one_minus_cos outside [0, 2H]): no inputs to compute after the last
  // strip's, plus a step of margin. With Kuessner lag they decay, never end.
  const std::size_t input_steps =
      kussner_lagged(ss) ? steps : std::min(steps, static_cast<std::size_t>(std::ceil(gust_end_s(ss, gust, v) / h)) + 2);
  MatrixXd inputs(4 * m, static_cast<Eigen::Index>(input_steps));
  VectorXd w0 = gust_inputs(ss, gust, v, 0.0);
  Eigen::Index forced = 0;  // steps up to the last one with an input
  for (std::size_t k = 1; k <= input_steps; ++k) {
    const double t = r.time_s[k - 1];
    const auto c = static_cast<Eigen::Index>(k - 1);
    inputs.col(c).segment(0, m) = w0;
    gust_inputs_into(ss, gust, v, t + h / 3, inputs.col(c).segment(m, m));
    gust_inputs_into(ss, gust, v, t + 2 * h / 3, inputs.col(c).segment(2 * m, m));
    gust_inputs_into(ss, gust, v, t + h, w0);
    inputs.col(c).segment(3 * m, m) = w0;
    if (!inputs.col(c).isZero(0.0)) forced = c + 1;
  }
  MatrixXd forcing(n, forced);
  forcing.noalias() = system->holds * inputs.leftCols(forced);
  for (std::size_t k = 1; k <= steps; ++k) {
    const auto c = static_cast<Eigen::Index>(k);
    r.states.col(c).noalias() = system->phi * r.states.col(c - 1);
    if (c - 1 < forced) r.states.col(c) += forcing.col(c - 1);
    r.stats.steps++;
  }
  return r;
}

Response integrate_gust_rk4(const StateSpace& ss, const GustCase& gust, double v,
                            const IntegrationOptions& o, double h) {
  Response r;
  r.time_s = output_times(o);
  const MatrixXd& a = o.closed_loop ? ss.a_closed : ss.a;
  const int n = static_cast<int>(a.rows());
  r.states = MatrixXd::Zero(n, r.time_s.size());
  auto f = [&](double t, const VectorXd& x) -> VectorXd { return a * x + ss.b_gust * gust_inputs(ss, gust, v, t); };
  VectorXd x = VectorXd::Zero(n);
  double t = 0;
  for (std::size_t k = 1; k < r.time_s.size(); ++k) {
    const int steps = static_cast<int>(std::round((r.time_s[k] - t) / h));
    for (int s = 0; s < steps; ++s) {
      const VectorXd k1 = f(t, x), k2 = f(t + h / 2, x + h / 2 * k1), k3 = f(t + h / 2, x + h / 2 * k2),
                     k4 = f(t + h, x + h * k3);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      t += h;
      r.stats.steps++;
    }
    t = r.time_s[k];
    r.states.col(k) = x;
  }
  return r;
}

VectorXd cvode_absolute_tolerances(const StateSpace& ss, const GustCase& gust, double v, const IntegrationOptions& io,
                                   const DiscreteSystem* system) {
  const Response d = integrate_gust_discrete(ss, gust, v, io, system);
  const VectorXd peak = d.states.cwiseAbs().rowwise().maxCoeff();
  // At least 1e-6 of the case's: a state that stays zero (an antisymmetric
  // mode in a symmetric gust) must not make round-off count as error.
  return (io.relative_tolerance * peak.array()).max(1e-6 * io.absolute_tolerance).min(io.absolute_tolerance).matrix();
}

namespace {

std::vector<Response> integrate_all(const StateSpace& ss, const std::vector<GustCase>& gusts, double v,
                                    const IntegrationOptions& io, int threads) {
  // The response is linear in the gust and starts from the trimmed state
  // (zero perturbation): a gust of the other sign but the same gradient and
  // amplitude has exactly the opposite states, so only one of each pair is
  // integrated (CVODE's steps are the same for y and -y: its error weights
  // use |y|). `mirror_of[g]` is the integrated case g is the negative of.
  std::vector<int> mirror_of(gusts.size(), -1), to_integrate;
  for (std::size_t g = 0; g < gusts.size(); ++g) {
    for (int k : to_integrate) {
      const GustCase& o = gusts[k];
      if (o.gradient_m == gusts[g].gradient_m && o.amplitude_tas_m_per_s == gusts[g].amplitude_tas_m_per_s &&
          o.sign == -gusts[g].sign) {
        mirror_of[g] = k;
        break;
      }
    }
    if (mirror_of[g] < 0) to_integrate.push_back(static_cast<int>(g));
  }
  std::vector<Response> responses(gusts.size());
  // The discrete integrator's matrices, once for every gust: its responses,
  // or, for CVODE, the peaks its per-state tolerances take (cvode_absolute_tolerances).
  DiscreteSystem discrete;
  if (!to_integrate.empty()) {
    discrete = discretise(io.closed_loop ? ss.a_closed : ss.a, ss.b_gust, 1.0 / io.output_rate_hz);
  }
  auto cvode_options = [&](const GustCase& gust) {
    IntegrationOptions o = io;
    o.absolute_tolerances = cvode_absolute_tolerances(ss, gust, v, io, &discrete);
    return o;
  };
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(std::max(1, threads));
  auto work = [&](int w) {
    try {
      for (std::size_t i = next++; i < to_integrate.size(); i = next++) {
        const int g = to_integrate[i];
        responses[g] = io.integrator == Integrator::Discrete ? integrate_gust_discrete(ss, gusts[g], v, io, &discrete)
                                                              : integrate_gust(ss, gusts[g], v, cvode_options(gusts[g]));
      }
    } catch (...) {
      errors[w] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  for (auto& e : errors) if (e) std::rethrow_exception(e);
  for (std::size_t g = 0; g < gusts.size(); ++g) {
    if (mirror_of[g] < 0) continue;
    const Response& m = responses[mirror_of[g]];
    responses[g].time_s = m.time_s;
    responses[g].states = -m.states;
    responses[g].stats = CvodeStats{};  // not integrated: the mirror of another case
    responses[g].stats.mirrored = true;
  }
  return responses;
}

// The model's coordinates, their rates and accelerations, the controls and
// the strip gust velocities at one output time of a response.
struct Instant {
  VectorXd q, qd, qdd, dx, w;
  VectorXd alpha_offset;  // unsteady: each element's lagged angle minus its quasi-steady one
  Eigen::Vector4d u = Eigen::Vector4d::Zero();
};

Instant instant_of(const StateSpace& ss, const TrimResult& trim, const VectorXd& x, const VectorXd& w, bool closed_loop) {
  Instant in;
  const int nd = ss.displacement_states;
  const int nxi = static_cast<int>(ss.coordinates.cols());
  in.w = w;
  in.dx = (closed_loop ? ss.a_closed : ss.a) * x + ss.b_gust * w;
  VectorXd xi = VectorXd::Zero(nxi);
  for (int i = 0; i < nd; ++i) xi(ss.displacement_coordinates[i]) = x(i);
  in.q = trim.q + ss.coordinates * xi;
  in.qd = ss.coordinates * x.segment(nd, nxi);
  in.qdd = ss.coordinates * in.dx.segment(nd, nxi);
  in.u = trim.controls;
  if (closed_loop) in.u -= ss.gain * x;
  if (ss.unsteady) {
    const int ne = static_cast<int>(ss.lag_alpha_state.rows());
    const VectorXd alpha = ss.lag_alpha_state * x + ss.lag_alpha_control * (in.u - trim.controls);
    in.alpha_offset = -(kWagner[0].amplitude + kWagner[1].amplitude) * alpha + x.segment(ss.lag_state_begin, ne) +
                      x.segment(ss.lag_state_begin + ne, ne);
  }
  return in;
}

// Dynamic load increments of one response, 6 rows per station x times:
// spring forces of the modal coordinates, or, for a rigid aircraft (no
// springs), force summation of external and inertial loads outboard.
// Written into `dyn`, whose memory is reused from gust to gust (a new 6 MB
// matrix per gust cost more in page faults than its product).
void dynamic_loads(const LinearModel& model, const StateSpace& ss, const TrimResult& trim, const GustCase& gust,
                   const Response& r, bool closed_loop, MatrixXd& dyn) {
  const auto nst = static_cast<int>(model.stations().size());
  // Stations by force summation: every one of a rigid aircraft, and those
  // no spring crosses (a rigid component, a rigid link) of an elastic one.
  std::vector<int> summed;
  const bool elastic = model.aircraft().options.include_elastic;
  for (int st = 0; st < nst; ++st) {
    if (!elastic || model.stations()[st].by_force_summation) summed.push_back(st);
  }
  if (elastic) {
    // The spring loads depend on the displacement states alone (state_space
    // leaves the other columns of load_output zero): the product over those
    // columns only, half the work, the same sums (a term 0 * x adds nothing).
    const Eigen::Index nd = ss.displacement_states;
    dyn.resize(ss.load_output.rows(), r.states.cols());
    dyn.noalias() = ss.load_output.leftCols(nd) * r.states.topRows(nd);
  } else {
    dyn.resize(6 * nst, r.states.cols());
  }
  if (summed.empty()) return;
  const auto fixed = model.force_summation(trim.q, trim.controls);
  for (int k = 0; k < r.states.cols(); ++k) {
    const VectorXd w = gust_inputs(ss, gust, model.airspeed_m_per_s(), r.time_s[k]);
    const Instant in = instant_of(ss, trim, r.states.col(k), w, closed_loop);
    const auto fs = model.force_summation(in.q, in.qd, in.qdd, in.u, w, elastic ? summed : std::vector<int>{},
                                          ss.unsteady ? &in.alpha_offset : nullptr, &trim.normal_forces_N);
    for (int st : summed) dyn.block<6, 1>(6 * st, k) = fs[st] - fixed[st];
  }
}

StationEnvelope empty_envelope() {
  StationEnvelope e;
  for (int c = 0; c < 6; ++c) {
    EnvelopePoint mx, mn;
    mx.quantity = mn.quantity = c;
    mx.maximum = true;
    mn.maximum = false;
    mx.value = -std::numeric_limits<double>::infinity();
    mn.value = std::numeric_limits<double>::infinity();
    e.points.push_back(mx);
    e.points.push_back(mn);
  }
  return e;
}

// An envelope point set to the loads `total` of instant k (time t) of a gust.
void set_point(EnvelopePoint& p, const LoadVector& total, int gust, double t, double gust_end_s, const GustMotion& m,
               Eigen::Index k) {
  p.value = total(p.quantity);
  p.correlated = total;
  p.gust = gust;
  p.time_s = t;
  p.after_gust = t > gust_end_s;
  p.load_factor = m.history(k, kLoadFactor);
  p.elevator_rad = m.history(k, kElevatorDeflection);
}

void reduce(StationEnvelope& e, const LoadVector& total, int gust, double t, double gust_end_s, const GustMotion& m,
            int k) {
  for (auto& p : e.points) {
    const double v = total(p.quantity);
    if ((p.maximum && v > p.value) || (!p.maximum && v < p.value)) set_point(p, total, gust, t, gust_end_s, m, k);
  }
}

// Every station's envelope updated with one gust's loads (static + dynamic,
// `dyn` 6 per station x times): each point takes the first instant of its
// extreme when that beats it, which is what reduce() called instant by
// instant in time order finds (strict comparisons: the same point, bit for
// bit), in one pass over dyn instead of a call per station and instant.
void reduce_gust(std::vector<StationEnvelope>& envelopes, const std::vector<LoadVector>& static_loads,
                 const MatrixXd& dyn, double sign, int gust, const std::vector<double>& time_s, double gust_end_s,
                 const GustMotion& m) {
  const Eigen::Index rows = dyn.rows(), nt = dyn.cols();
  std::vector<double> base(static_cast<std::size_t>(rows)), hi(base.size(), -std::numeric_limits<double>::infinity()),
      lo(base.size(), std::numeric_limits<double>::infinity());
  std::vector<Eigen::Index> k_hi(base.size(), -1), k_lo(base.size(), -1);
  for (Eigen::Index r = 0; r < rows; ++r) base[static_cast<std::size_t>(r)] = static_loads[static_cast<std::size_t>(r / 6)](r % 6);
  // The loads are base + sign * dyn; with sign -1, base - dyn is base + (-dyn) bit for bit.
  auto pass = [&](auto load) {
    for (Eigen::Index k = 0; k < nt; ++k) {
      const double* column = dyn.col(k).data();
      for (std::size_t r = 0; r < base.size(); ++r) {
        const double v = load(base[r], column[r]);
        if (v > hi[r]) {
          hi[r] = v;
          k_hi[r] = k;
        }
        if (v < lo[r]) {
          lo[r] = v;
          k_lo[r] = k;
        }
      }
    }
  };
  if (sign > 0) {
    pass([](double b, double d) { return b + d; });
  } else {
    pass([](double b, double d) { return b - d; });
  }
  for (std::size_t s = 0; s < envelopes.size(); ++s) {
    for (auto& p : envelopes[s].points) {
      const std::size_t r = 6 * s + static_cast<std::size_t>(p.quantity);
      const Eigen::Index k = p.maximum ? k_hi[r] : k_lo[r];
      if (k < 0) continue;
      const double v = p.maximum ? hi[r] : lo[r];
      if ((p.maximum && v > p.value) || (!p.maximum && v < p.value)) {
        const LoadVector total = static_loads[s] + sign * dyn.block<6, 1>(static_cast<Eigen::Index>(6 * s), k);
        set_point(p, total, gust, time_s[static_cast<std::size_t>(k)], gust_end_s, m, k);
      }
    }
  }
}

// The envelope's round-off floor. A symmetric gust on a symmetric aircraft
// leaves the lateral loads (Fy, Mx, Mz) at zero, but round-off gives them
// increments of about 1e-13 of the loads that act; their extremes, and so
// the correlated loads that become design load cases downstream, would
// fall on instants that round-off picks (a change of summation order
// moved them). A quantity whose increment never exceeds kSteadyFloor of the
// largest load of its kind (forces, moments) at any station of the sweep is
// steady: its extremes are taken at the sweep's first instant, as those of
// a quantity whose increment is exactly zero already are.
constexpr double kSteadyFloor = 1e-9;

// The largest |load| of each kind, forces and moments, over static loads
// and every envelope point.
std::array<double, 2> load_scales(const std::vector<StationEnvelope>& envelopes, const std::vector<LoadVector>& statics) {
  std::array<double, 2> scale{0, 0};
  for (const auto& l : statics) {
    for (int c = 0; c < 6; ++c) scale[c / 3] = std::max(scale[c / 3], std::abs(l(c)));
  }
  for (const auto& e : envelopes) {
    for (const auto& p : e.points) {
      if (std::isfinite(p.value)) scale[p.quantity / 3] = std::max(scale[p.quantity / 3], std::abs(p.value));
    }
  }
  return scale;
}

// The first instant of a sweep (its first gust's first output time): per
// station its loads (static + dynamic), and that gust's motion then.
struct FirstInstant {
  std::vector<LoadVector> totals;
  int gust = 0;
  double time_s = 0, gust_end_s = 0;
  const GustMotion* motion = nullptr;
};

// Each steady quantity's two extremes (kSteadyFloor) set to the first instant.
void settle_round_off(std::vector<StationEnvelope>& envelopes, const std::vector<LoadVector>& statics,
                      const FirstInstant& first, const std::array<double, 2>& scale) {
  if (!first.motion) return;  // no gust
  for (std::size_t s = 0; s < envelopes.size(); ++s) {
    for (int c = 0; c < 6; ++c) {
      double increment = 0;
      for (const auto& p : envelopes[s].points) {
        if (p.quantity == c) increment = std::max(increment, std::abs(p.value - statics[s](c)));
      }
      if (!(increment <= kSteadyFloor * scale[c / 3])) continue;
      for (auto& p : envelopes[s].points) {
        if (p.quantity == c) set_point(p, first.totals[s], first.gust, first.time_s, first.gust_end_s, *first.motion, 0);
      }
    }
  }
}

GustMotion motion_of(const LinearModel& model, const StateSpace& ss, const TrimResult& trim, const GustCase& gust,
                     const Response& r, bool closed_loop) {
  GustMotion m;
  const int nt = static_cast<int>(r.time_s.size());
  const int nd = ss.displacement_states;
  const int nxi = static_cast<int>(ss.coordinates.cols());
  m.history = MatrixXd::Zero(nt, kMotionCount);
  const MatrixXd& a = closed_loop ? ss.a_closed : ss.a;
  // n_z - 1 = nz xi'' with xi'' the rate rows of dx = A x + B w: the rows
  // nz A and nz B once, then a dot product per instant (not A x per instant).
  const Eigen::RowVectorXd nz_a = ss.nz_acceleration * a.middleRows(nd, nxi);
  const Eigen::RowVectorXd nz_b = ss.nz_acceleration * ss.b_gust.middleRows(nd, nxi);
  const Eigen::RowVectorXd nz_x = nz_a * r.states;
  const Eigen::RowVectorXd elevator_x =
      closed_loop ? Eigen::RowVectorXd(ss.gain.row(kElevator) * r.states) : Eigen::RowVectorXd::Zero(nt);
  VectorXd w(nz_b.size());
  for (int k = 0; k < nt; ++k) {
    const auto x = r.states.col(k);
    gust_inputs_into(ss, gust, model.airspeed_m_per_s(), r.time_s[k], w);
    m.history(k, kLoadFactor) = 1 + nz_x(k) + nz_b.dot(w);
    if (ss.plunge_velocity_state >= 0) m.history(k, kPlungeVelocity) = x(ss.plunge_velocity_state);
    m.history(k, kPitch) = trim.q(3) + (ss.pitch_state >= 0 ? x(ss.pitch_state) : 0.0);
    if (ss.pitch_rate_state >= 0) m.history(k, kPitchRate) = x(ss.pitch_rate_state);
    m.history(k, kElevatorDeflection) = trim.controls(kElevator) - elevator_x(k);
  }
  Eigen::Index imax = 0, imin = 0;
  m.load_factor_max = m.history.col(kLoadFactor).maxCoeff(&imax);
  m.load_factor_min = m.history.col(kLoadFactor).minCoeff(&imin);
  m.load_factor_max_time_s = r.time_s[imax];
  m.load_factor_min_time_s = r.time_s[imin];
  m.elevator_max_rad = m.history.col(kElevatorDeflection).maxCoeff();
  m.elevator_min_rad = m.history.col(kElevatorDeflection).minCoeff();
  return m;
}

// A monitoring station's loads from the cut just outboard of node i of its
// beam: no load acts between two nodes, so the force is the same along the
// element and the moment about the cut moves with it, M(s) = M_i - (s - s_i) d x F;
// then, when asked, turned into body axes.
struct MonitoringMap {
  int station = 0;
  Eigen::Matrix<double, 6, 6> transfer = Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
};

MonitoringMap monitoring_map(const LinearModel& model, const MonitoringStation& m) {
  const auto& beams = model.aircraft().beams;
  std::size_t b = 0;
  while (beams[b].name != m.beam) ++b;  // validated: the beam exists
  const auto& stations = model.stations();
  int best = -1;
  for (std::size_t s = 0; s < stations.size(); ++s) {
    if (stations[s].beam == static_cast<int>(b) && stations[s].station_m <= m.station_m + 1e-12) best = static_cast<int>(s);
  }
  MonitoringMap map;
  map.station = best;
  const LoadStation& st = stations[best];
  const auto& next = stations[best + 1];  // validated: the cut lies before the tip
  const Eigen::Vector3d d_body = (next.position_m - st.position_m).normalized();
  const Eigen::Vector3d d = st.axes.transpose() * d_body;
  const double delta = m.station_m - st.station_m;
  Eigen::Matrix3d skew;
  skew << 0, -d.z(), d.y(), d.z(), 0, -d.x(), -d.y(), d.x(), 0;
  Eigen::Matrix<double, 6, 6> t = Eigen::Matrix<double, 6, 6>::Identity();
  t.block<3, 3>(3, 0) = -delta * skew;
  map.axes = m.body_axes ? Eigen::Matrix3d::Identity() : st.axes;
  Eigen::Matrix<double, 6, 6> rot = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::Matrix3d r = m.body_axes ? st.axes : Eigen::Matrix3d::Identity();
  rot.block<3, 3>(0, 0) = r;
  rot.block<3, 3>(3, 3) = r;
  map.transfer = rot * t;
  return map;
}

// Every gust's loads reduced to envelopes (static + dynamic), with the
// motions; `each` sees every gust's dynamic loads (sign * dyn), motion and
// end time before they are dropped.
template <typename Each>
SweepEnvelope sweep(const LinearModel& model, const StateSpace& ss, const TrimResult& trim,
                    const std::vector<GustCase>& gusts, const std::vector<Response>& responses, bool closed_loop,
                    int threads, Each&& each) {
  SweepEnvelope out;
  const std::size_t nst = model.stations().size();
  out.stations.assign(nst, empty_envelope());
  FirstInstant first;
  // A mirrored response (the opposite-sign gust's states negated) has the
  // negated spring loads, bitwise: the previous case's are reused when it is
  // the partner (force summation has constant terms, so not with it).
  bool summation = !model.aircraft().options.include_elastic;
  for (const auto& st : model.stations()) summation = summation || st.by_force_summation;
  std::vector<bool> partner(gusts.size(), false);
  for (std::size_t g = 1; g < gusts.size(); ++g) {
    const Response& r = responses[g];
    partner[g] = r.stats.mirrored && !summation && responses[g - 1].states.cols() == r.states.cols() &&
                 gusts[g - 1].gradient_m == gusts[g].gradient_m &&
                 gusts[g - 1].amplitude_tas_m_per_s == gusts[g].amplitude_tas_m_per_s &&
                 gusts[g - 1].sign == -gusts[g].sign && !responses[g - 1].stats.mirrored;
  }
  // Each gust's dynamic loads in one of two buffers: with a second thread,
  // the next gust's are computed while this one's are reduced (the same
  // products, so the same numbers). A partner uses its predecessor's,
  // negated where used, not in memory (a pass over 6 MB a gust).
  MatrixXd dyn[2];
  int current = threads > 1 ? 1 : 0;  // one thread: dyn[0] only
  std::future<void> ahead;  // the next gust of its own loads, into dyn[1 - current]
  for (std::size_t g = 0; g < gusts.size(); ++g) {
    const Response& r = responses[g];
    double sign = 1;
    if (partner[g]) {
      sign = -1;
    } else {
      if (threads > 1) current = 1 - current;
      if (ahead.valid()) {
        ahead.get();
      } else {
        dynamic_loads(model, ss, trim, gusts[g], r, closed_loop, dyn[current]);
      }
      std::size_t next = g + 1;
      while (next < gusts.size() && partner[next]) ++next;
      if (threads > 1 && next < gusts.size()) {
        ahead = std::async(std::launch::async, [&, next, into = 1 - current] {
          dynamic_loads(model, ss, trim, gusts[next], responses[next], closed_loop, dyn[into]);
        });
      }
    }
    out.motions.push_back(motion_of(model, ss, trim, gusts[g], r, closed_loop));
    const double end = gust_end_s(ss, gusts[g], model.airspeed_m_per_s());
    reduce_gust(out.stations, trim.loads, dyn[current], sign, static_cast<int>(g), r.time_s, end, out.motions.back());
    if (g == 0) {
      for (std::size_t s = 0; s < nst; ++s) {
        first.totals.push_back(trim.loads[s] + sign * dyn[current].block<6, 1>(static_cast<Eigen::Index>(6 * s), 0));
      }
      first.time_s = r.time_s[0];
      first.gust_end_s = end;
    }
    each(g, dyn[current], sign, out.motions.back(), end);
  }
  if (!out.motions.empty()) first.motion = &out.motions.front();
  settle_round_off(out.stations, trim.loads, first, load_scales(out.stations, trim.loads));
  return out;
}

}  // namespace

AnalysisResult analyze(const Aircraft& aircraft, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  AnalysisResult out;
  const LinearModel model(aircraft, threads);
  out.trim = trim(model);
  out.free_modes = free_modes(model);
  for (const auto& m : out.free_modes) {
    if (out.first_wing_bending_hz == 0 && m.frequency_hz > 0.05 && m.description == "wing bending (symmetric)") {
      out.first_wing_bending_hz = m.frequency_hz;
    }
    if (out.first_fuselage_bending_hz == 0 && m.frequency_hz > 0.05 &&
        m.description.rfind("fuselage", 0) == 0 && m.description.find("bending") != std::string::npos) {
      out.first_fuselage_bending_hz = m.frequency_hz;
    }
  }
  // Equilibrium: spring forces at every beam root against force summation.
  const auto summed = model.force_summation(out.trim.q, out.trim.controls);
  const VectorXd spring = model.load_recovery() * out.trim.q;
  for (std::size_t s = 0; s < model.stations().size() && aircraft.options.include_elastic; ++s) {
    if (model.stations()[s].node != 0 || model.stations()[s].by_force_summation) continue;
    const bool fus = is_fuselage(aircraft.beams[model.stations()[s].beam].role);
    const LoadVector stiff = LinearModel::stiff_components(fus);
    const double scale = std::max(1.0, summed[s].cwiseAbs().maxCoeff());
    for (int c = 0; c < 6; ++c) {
      if (stiff(c) == 0) continue;
      out.max_trim_equilibrium_error =
          std::max(out.max_trim_equilibrium_error, std::abs(spring(6 * s + c) - summed[s](c)) / scale);
    }
  }
  const StateSpace ss = state_space(model, out.trim, &out.free_modes);
  out.stability = stability(ss, aircraft.options.stability_tolerance_per_s);
  out.gusts = gust_cases(aircraft);
  IntegrationOptions io;
  io.time_span_s = aircraft.options.time_span_s;
  io.output_rate_hz = aircraft.options.output_rate_hz;
  io.relative_tolerance = aircraft.options.cvode_relative_tolerance;
  io.integrator = aircraft.options.integrator;
  io.absolute_tolerance = aircraft.options.cvode_absolute_tolerance;
  const std::size_t nst = model.stations().size();
  std::vector<int> roots;
  for (std::size_t s = 0; s < nst; ++s) if (model.stations()[s].node == 0) roots.push_back(static_cast<int>(s));
  std::vector<MonitoringMap> maps;
  for (const auto& m : aircraft.monitoring_stations) {
    maps.push_back(monitoring_map(model, m));
    MonitoringResult res;
    res.station = m;
    res.axes = maps.back().axes;
    res.static_loads = maps.back().transfer * out.trim.loads[maps.back().station];
    res.envelope = empty_envelope();
    out.monitoring.push_back(std::move(res));
  }
  const std::vector<Response> responses = integrate_all(ss, out.gusts, model.airspeed_m_per_s(), io, threads);
  FirstInstant monitoring_first;
  SweepEnvelope closed = sweep(model, ss, out.trim, out.gusts, responses, true, threads,
                               [&](std::size_t g, const MatrixXd& dyn, double sign, const GustMotion& motion, double end) {
    const Response& r = responses[g];
    out.cvode.push_back(r.stats);
    if (out.time_s.empty()) out.time_s = r.time_s;
    std::vector<MatrixXd> hist;
    for (int s : roots) hist.push_back((sign * dyn.block(6 * s, 0, 6, dyn.cols())).transpose());
    out.root_histories.push_back(std::move(hist));
    for (std::size_t m = 0; m < maps.size(); ++m) {
      auto& res = out.monitoring[m];
      const MatrixXd loads = sign * dyn.block(6 * maps[m].station, 0, 6, dyn.cols());
      const MatrixXd h = (maps[m].transfer * loads).transpose();
      if (g == 0) {
        monitoring_first.totals.push_back(res.static_loads + h.row(0).transpose());
        monitoring_first.time_s = r.time_s[0];
        monitoring_first.gust_end_s = end;
      }
      for (int k = 0; k < h.rows(); ++k) {
        const LoadVector total = res.static_loads + h.row(k).transpose();
        reduce(res.envelope, total, static_cast<int>(g), r.time_s[k], end, motion, k);
      }
      res.histories.push_back(h);
    }
    if (!aircraft.options.force_summation_check || !aircraft.options.include_elastic) return;
    // Force summation at the beam roots from q, q', q'' of the response.
    out.force_summation_difference.resize(roots.size(), 0.0);
    std::vector<double> scale(roots.size(), 0.0);
    std::vector<double> worst(roots.size(), 0.0);
    for (int k = 0; k < dyn.cols(); ++k) {
      const VectorXd w = gust_inputs(ss, out.gusts[g], model.airspeed_m_per_s(), r.time_s[k]);
      const Instant in = instant_of(ss, out.trim, r.states.col(k), w, true);
      const auto fs = model.force_summation(in.q, in.qd, in.qdd, in.u, w, roots, ss.unsteady ? &in.alpha_offset : nullptr,
                                            &out.trim.normal_forces_N);
      for (std::size_t b = 0; b < roots.size(); ++b) {
        const int s = roots[b];
        const LoadVector stiff = LinearModel::stiff_components(is_fuselage(aircraft.beams[model.stations()[s].beam].role));
        const LoadVector mdm = out.trim.loads[s] + sign * dyn.block<6, 1>(6 * s, k);
        for (int c = 0; c < 6; ++c) {
          if (stiff(c) == 0) continue;
          scale[b] = std::max(scale[b], std::abs(mdm(c)));
          worst[b] = std::max(worst[b], std::abs(mdm(c) - fs[s](c)));
        }
      }
    }
    // Relative to the beam's largest root load, or to 1e-3 of the largest
    // of any beam when the beam carries less: a fin in a vertical gust on a
    // symmetric aircraft carries round-off, and round-off over round-off
    // says nothing.
    const double floor = 1e-3 * *std::max_element(scale.begin(), scale.end());
    for (std::size_t b = 0; b < roots.size(); ++b) {
      const double denominator = std::max(scale[b], floor);
      out.force_summation_difference[b] =
          std::max(out.force_summation_difference[b], denominator > 0 ? worst[b] / denominator : 0.0);
    }
  });
  if (!maps.empty() && !closed.motions.empty()) {
    // The monitoring cuts' envelopes with the same round-off floor, taken
    // relative to the largest loads of the model's stations and theirs.
    std::vector<StationEnvelope> cuts;
    std::vector<LoadVector> statics;
    for (const auto& m : out.monitoring) {
      cuts.push_back(m.envelope);
      statics.push_back(m.static_loads);
    }
    const auto model_scale = load_scales(closed.stations, out.trim.loads), cut_scale = load_scales(cuts, statics);
    monitoring_first.motion = &closed.motions.front();
    settle_round_off(cuts, statics, monitoring_first,
                     {std::max(model_scale[0], cut_scale[0]), std::max(model_scale[1], cut_scale[1])});
    for (std::size_t m = 0; m < cuts.size(); ++m) out.monitoring[m].envelope = std::move(cuts[m]);
  }
  out.envelope = std::move(closed.stations);
  out.motions = std::move(closed.motions);
  if (aircraft.options.fixed_control_loads && ss.lqr) {
    IntegrationOptions fixed = io;
    fixed.closed_loop = false;
    const auto open = integrate_all(ss, out.gusts, model.airspeed_m_per_s(), fixed, threads);
    out.fixed_controls = sweep(model, ss, out.trim, out.gusts, open, false, threads, [](std::size_t, const MatrixXd&, double, const GustMotion&, double) {});
  }
  out.state_space = ss;
  out.aft_fuselage_source = model.aft_fuselage_source();
  out.aero = model.aero_summary();
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace flexmdo::loads
