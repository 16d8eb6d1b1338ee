#include "flexmdo/panel/laminate.hpp"

#include "flexmdo/util/errors.hpp"

#include <cmath>
#include <limits>

namespace flexmdo::panel {

Eigen::Matrix3d reduced_stiffness(const PlyMaterial& m) {
  const double nu21 = m.nu12 * m.e2_Pa / m.e1_Pa;
  const double den = 1 - m.nu12 * nu21;
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  q(0, 0) = m.e1_Pa / den;
  q(1, 1) = m.e2_Pa / den;
  q(0, 1) = q(1, 0) = m.nu12 * m.e2_Pa / den;
  q(2, 2) = m.g12_Pa;
  return q;
}

Eigen::Matrix3d stress_to_material(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix3d t;
  t << c * c, s * s, 2 * s * c, s * s, c * c, -2 * s * c, -s * c, s * c, c * c - s * s;
  return t;
}

Eigen::Matrix3d rotated_stiffness(const PlyMaterial& m, double theta) {
  const Eigen::Matrix3d q = reduced_stiffness(m);
  const Eigen::Matrix3d t = stress_to_material(theta);
  // Engineering-strain Reuter matrix: Qbar = T^-1 Q R T R^-1 = T^-1 Q T^-T.
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  r(2, 2) = 2;
  return t.inverse() * q * r * t * r.inverse();
}

double Laminate::thickness_m() const {
  double h = 0;
  for (double t : thicknesses_m) h += t;
  return h;
}

double Laminate::mass_per_area_kg_per_m2() const {
  double m = 0;
  for (std::size_t k = 0; k < thicknesses_m.size(); ++k) m += thicknesses_m[k] * materials[k]->density_kg_per_m3;
  return m;
}

Laminate make_laminate(const PlyMaterial& m, const std::vector<double>& angles_deg) {
  Laminate l;
  for (double a : angles_deg) {
    l.angles_rad.push_back(a * M_PI / 180.0);
    l.thicknesses_m.push_back(m.ply_thickness_m);
    l.materials.push_back(&m);
  }
  return l;
}

Eigen::Matrix<double, 6, 6> Abd::full() const {
  Eigen::Matrix<double, 6, 6> m;
  m << a, b, b, d;
  return m;
}

Abd abd(const Laminate& l) {
  Abd out;
  out.a.setZero();
  out.b.setZero();
  out.d.setZero();
  double z = -0.5 * l.thickness_m();
  for (std::size_t k = 0; k < l.angles_rad.size(); ++k) {
    const double z1 = z + l.thicknesses_m[k];
    const Eigen::Matrix3d q = rotated_stiffness(*l.materials[k], l.angles_rad[k]);
    out.a += q * (z1 - z);
    out.b += q * 0.5 * (z1 * z1 - z * z);
    out.d += q * (z1 * z1 * z1 - z * z * z) / 3.0;
    z = z1;
  }
  return out;
}

Eigen::Matrix<double, 6, 1> midplane_strains(const Laminate& l, const Eigen::Matrix<double, 6, 1>& loads) {
  return abd(l).full().fullPivLu().solve(loads);
}

std::vector<PlyStress> ply_stresses(const Laminate& l, const Eigen::Matrix<double, 6, 1>& loads) {
  const Eigen::Matrix<double, 6, 1> e = midplane_strains(l, loads);
  std::vector<PlyStress> out;
  double z = -0.5 * l.thickness_m();
  for (std::size_t k = 0; k < l.angles_rad.size(); ++k) {
    const double z1 = z + l.thicknesses_m[k];
    const Eigen::Matrix3d qbar = rotated_stiffness(*l.materials[k], l.angles_rad[k]);
    const Eigen::Matrix3d t = stress_to_material(l.angles_rad[k]);
    PlyStress p;
    p.ply = static_cast<int>(k);
    p.bottom_Pa = t * (qbar * (e.head<3>() + z * e.tail<3>()));
    p.top_Pa = t * (qbar * (e.head<3>() + z1 * e.tail<3>()));
    out.push_back(p);
    z = z1;
  }
  return out;
}

double tsai_hill_index(const PlyMaterial& m, const Eigen::Vector3d& s) {
  const double x = s(0) >= 0 ? m.xt_Pa : m.xc_Pa;
  const double y = s(1) >= 0 ? m.yt_Pa : m.yc_Pa;
  // As ratios (x * x underflows for a strength of 1e-300). An index that is
  // not a finite number (a stress or strength out of range) is a failure.
  const double r0 = s(0) / x, r1 = s(1) / y, r01 = s(1) / x, r2 = s(2) / m.s12_Pa;
  const double index = r0 * r0 - r0 * r01 + r1 * r1 + r2 * r2;
  return std::isfinite(index) ? index : std::numeric_limits<double>::infinity();
}

}  // namespace flexmdo::panel
