#include "flexmdo/condensation/beam.hpp"

#include "outline.hpp"

#include "flexmdo/domain/thin_walled.hpp"
#include "flexmdo/util/errors.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace flexmdo::condensation {

namespace {
using Eigen::MatrixXd;
using Eigen::Vector2d;

const SectionProperties& section_at(const ShellModelSpec& s, double x) {
  for (const auto& q : s.sections) {
    if (x >= q.start_m && x <= q.end_m) return q;
  }
  return s.sections.back();
}

/// 12 x 12 Timoshenko element along x, DOFs ux, uy, uz, rx, ry, rz per node.
Eigen::Matrix<double, 12, 12> timoshenko(double l, const BeamSection& b) {
  Eigen::Matrix<double, 12, 12> k = Eigen::Matrix<double, 12, 12>::Zero();
  auto put = [&](const int (&d)[2], double v) {
    k(d[0], d[0]) += v;
    k(d[1], d[1]) += v;
    k(d[0], d[1]) -= v;
    k(d[1], d[0]) -= v;
  };
  put({0, 6}, b.ea_N / l);
  put({3, 9}, b.gj_N_m2 / l);
  // x-y plane: uy, rz with EI_z; x-z plane: uz, ry with EI_y (signs for ry).
  auto bend = [&](int u1, int r1, int u2, int r2, double ei, double ga, double sign) {
    const double phi = 12 * ei / (ga * l * l), c = ei / ((1 + phi) * l * l * l);
    const int d[4] = {u1, r1, u2, r2};
    const double m[4][4] = {{12, 6 * l * sign, -12, 6 * l * sign},
                            {6 * l * sign, (4 + phi) * l * l, -6 * l * sign, (2 - phi) * l * l},
                            {-12, -6 * l * sign, 12, -6 * l * sign},
                            {6 * l * sign, (2 - phi) * l * l, -6 * l * sign, (4 + phi) * l * l}};
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) k(d[i], d[j]) += c * m[i][j];
    }
  };
  bend(1, 5, 7, 11, b.ei_z_N_m2, b.ga_y_N, 1);
  bend(2, 4, 8, 10, b.ei_y_N_m2, b.ga_z_N, -1);
  return k;
}
}  // namespace

BeamSection beam_section(const ShellModelSpec& s, const SectionProperties& q, double x) {
  const auto [a, b] = domain::half_axes_at(s.outline, x);
  auto outline = domain::elliptic_polygon(s.outline.panel_count, a, b, 1.0);
  std::vector<double> shear_stiffness;
  for (std::size_t p = 0; p < outline.size(); ++p) {
    const Eigen::Matrix3d compliance = q.panels[p].a.inverse();
    outline[p].axial_stiffness_N_per_m = 1 / compliance(0, 0);
    shear_stiffness.push_back(1 / compliance(2, 2));
  }
  const domain::SectionProperties sp = domain::properties(outline);
  BeamSection out;
  out.ea_N = sp.ea_N;
  out.ei_y_N_m2 = sp.iyy;
  out.ei_z_N_m2 = sp.izz;
  out.ei_yz_N_m2 = sp.iyz;
  out.centroid_y_m = sp.centroid_m.x();
  out.centroid_z_m = sp.centroid_m.y();
  double compliance_sum = 0;
  for (std::size_t p = 0; p < outline.size(); ++p) {
    const double l = (outline[p].end_m - outline[p].start_m).norm();
    compliance_sum += l / shear_stiffness[p];
    const double m = q.panels[p].mass_per_area_kg_per_m2;
    // Mass moments of a straight panel: integral of y^2, z^2 (Simpson, exact for quadratics).
    const Vector2d p0 = outline[p].start_m, p1 = outline[p].end_m, pm = 0.5 * (p0 + p1);
    const double iy = l / 6 * (p0.y() * p0.y() + 4 * pm.y() * pm.y() + p1.y() * p1.y());
    const double iz = l / 6 * (p0.x() * p0.x() + 4 * pm.x() * pm.x() + p1.x() * p1.x());
    out.mass_per_length_kg_per_m += m * l;
    out.inertia_y_kg_m += m * iy;  // about y: z^2
    out.inertia_z_kg_m += m * iz;  // about z: y^2
  }
  out.inertia_x_kg_m = out.inertia_y_kg_m + out.inertia_z_kg_m;
  out.gj_N_m2 = 4 * sp.enclosed_area_m2 * sp.enclosed_area_m2 / compliance_sum;
  // Effective shear stiffness: complementary energy of the shear flow of a
  // unit shear force, integral q^2 / Gt ds, on panels split in 8.
  constexpr int kSplit = 8;
  std::vector<domain::PanelGeometry> fine;
  std::vector<double> fine_g;
  for (std::size_t p = 0; p < outline.size(); ++p) {
    for (int k = 0; k < kSplit; ++k) {
      const Vector2d d = (outline[p].end_m - outline[p].start_m) / kSplit;
      fine.push_back({outline[p].start_m + d * k, outline[p].start_m + d * (k + 1), outline[p].axial_stiffness_N_per_m});
      fine_g.push_back(shear_stiffness[p]);
    }
  }
  for (int dir = 0; dir < 2; ++dir) {
    domain::InternalLoads unit;
    (dir == 0 ? unit.fy_N : unit.fz_N) = 1;
    const auto flow = domain::panel_loads(fine, unit);
    double energy = 0;
    for (std::size_t i = 0; i < fine.size(); ++i) {
      energy += flow[i].nxy_mean_N_per_m * flow[i].nxy_mean_N_per_m * (fine[i].end_m - fine[i].start_m).norm() / fine_g[i];
    }
    (dir == 0 ? out.ga_y_N : out.ga_z_N) = 1 / energy;
  }
  return out;
}

CondensedMatrices condense_beam(const ShellModelSpec& s) {
  validate(s);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<double> nodes = model_stations(s);
  const int nn = static_cast<int>(nodes.size()), n = 6 * nn;
  MatrixXd k = MatrixXd::Zero(n, n), m = MatrixXd::Zero(n, n);
  double structural_mass = 0;
  for (int e = 0; e + 1 < nn; ++e) {
    const double l = nodes[e + 1] - nodes[e], mid = 0.5 * (nodes[e] + nodes[e + 1]);
    const BeamSection b = beam_section(s, section_at(s, mid), mid);
    // Elastic axis through the stiffness-weighted centroid, offset from the nodes on the x axis.
    Eigen::Matrix<double, 12, 12> t = Eigen::Matrix<double, 12, 12>::Identity();
    const Eigen::Vector3d off(0, b.centroid_y_m, b.centroid_z_m);
    Eigen::Matrix3d skew;
    skew << 0, -off.z(), off.y(), off.z(), 0, -off.x(), -off.y(), off.x(), 0;
    t.block<3, 3>(0, 3) = -skew;
    t.block<3, 3>(6, 9) = -skew;
    const Eigen::Matrix<double, 12, 12> ke = t.transpose() * timoshenko(l, b) * t;
    k.block<6, 6>(6 * e, 6 * e) += ke.block<6, 6>(0, 0);
    k.block<6, 6>(6 * e, 6 * e + 6) += ke.block<6, 6>(0, 6);
    k.block<6, 6>(6 * e + 6, 6 * e) += ke.block<6, 6>(6, 0);
    k.block<6, 6>(6 * e + 6, 6 * e + 6) += ke.block<6, 6>(6, 6);
    structural_mass += b.mass_per_length_kg_per_m * l;
    for (int end : {e, e + 1}) {
      for (int p = 0; p < 3; ++p) m(6 * end + p, 6 * end + p) += 0.5 * b.mass_per_length_kg_per_m * l;
      m(6 * end + 3, 6 * end + 3) += 0.5 * b.inertia_x_kg_m * l;
      m(6 * end + 4, 6 * end + 4) += 0.5 * b.inertia_y_kg_m * l;
      m(6 * end + 5, 6 * end + 5) += 0.5 * b.inertia_z_kg_m * l;
    }
  }
  for (const auto& q : s.sections) {
    if (q.frame_mass_kg <= 0) continue;
    const int at = nearest_station(nodes, q.start_m);
    const auto [a, b] = domain::half_axes_at(s.outline, q.start_m);
    for (int p = 0; p < 3; ++p) m(6 * at + p, 6 * at + p) += q.frame_mass_kg;
    m(6 * at + 3, 6 * at + 3) += q.frame_mass_kg * 0.5 * (a * a + b * b);
    m(6 * at + 4, 6 * at + 4) += q.frame_mass_kg * 0.5 * b * b;
    m(6 * at + 5, 6 * at + 5) += q.frame_mass_kg * 0.5 * a * a;
    structural_mass += q.frame_mass_kg;
  }
  CondensedMatrices out;
  std::vector<int> retained, condensed;
  std::vector<bool> is_retained(n, false);
  for (int mst = 1; mst < static_cast<int>(s.master_station_m.size()); ++mst) {
    if (!s.retained_stations.empty() &&
        std::find(s.retained_stations.begin(), s.retained_stations.end(), mst) == s.retained_stations.end()) {
      continue;
    }
    const int node = nearest_station(nodes, s.master_station_m[mst]);
    for (DofKind kind : s.retained) {
      retained.push_back(6 * node + static_cast<int>(kind));
      is_retained[6 * node + static_cast<int>(kind)] = true;
      out.labels.push_back({mst, s.master_station_m[mst], kind});
    }
  }
  for (int d = 6; d < n; ++d) {
    if (!is_retained[d]) condensed.push_back(d);
  }
  out.assembly_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto pick = [](const MatrixXd& a, const std::vector<int>& r, const std::vector<int>& c) {
    MatrixXd o(r.size(), c.size());
    for (std::size_t i = 0; i < r.size(); ++i) {
      for (std::size_t j = 0; j < c.size(); ++j) o(i, j) = a(r[i], c[j]);
    }
    return o;
  };
  const auto t1 = std::chrono::steady_clock::now();
  const Eigen::LDLT<MatrixXd> kss(pick(k, condensed, condensed));
  if (kss.info() != Eigen::Success || !kss.isPositive()) {
    throw std::runtime_error("condensation-beam: the beam model is singular (a section without stiffness?)");
  }
  const MatrixXd ksm = pick(k, condensed, retained);
  const MatrixXd x = -kss.solve(ksm);
  out.factorisation_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  const MatrixXd msm = pick(m, condensed, retained);
  const MatrixXd kr = pick(k, retained, retained) + ksm.transpose() * x;
  const MatrixXd mr = pick(m, retained, retained) + msm.transpose() * x + x.transpose() * msm +
                      x.transpose() * pick(m, condensed, condensed) * x;
  finish_checks(out, kr, mr);
  out.checks.structural_mass_kg = structural_mass;
  out.size.nodes = nn;
  out.size.elements = nn - 1;
  out.size.full_dofs = n;
  out.size.condensed_dofs = static_cast<int>(condensed.size());
  out.size.retained_dofs = static_cast<int>(retained.size());
  out.condensation_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  return out;
}

}  // namespace flexmdo::condensation
