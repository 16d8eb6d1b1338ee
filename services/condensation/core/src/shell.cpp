#include "flexmdo/condensation/shell.hpp"

#include "flexmdo/util/errors.hpp"

#include <array>
#include <cmath>

namespace flexmdo::condensation {

namespace {
using Mat24 = Eigen::Matrix<double, 24, 24>;
constexpr std::array<double, 4> kXi = {-1, 1, 1, -1};
constexpr std::array<double, 4> kEta = {-1, -1, 1, 1};
const double kGauss = 1.0 / std::sqrt(3.0);

// Derivatives of the bilinear shape functions with respect to x1, x2.
void shape(double xi, double eta, double a, double b, double n[4], double dx[4], double dy[4]) {
  for (int i = 0; i < 4; ++i) {
    n[i] = 0.25 * (1 + kXi[i] * xi) * (1 + kEta[i] * eta);
    dx[i] = 0.25 * kXi[i] * (1 + kEta[i] * eta) * 2 / a;
    dy[i] = 0.25 * kEta[i] * (1 + kXi[i] * xi) * 2 / b;
  }
}

// Membrane B (3 x 12: u1, u2 of 4 nodes then the 4 incompatible modes
// alpha1..4: u1 += a1 (1 - xi^2) + a2 (1 - eta^2), u2 += a3 (1 - xi^2) + a4 (1 - eta^2)).
Eigen::Matrix<double, 3, 12> membrane_b(double xi, double eta, double a, double b) {
  double n[4], dx[4], dy[4];
  shape(xi, eta, a, b, n, dx, dy);
  Eigen::Matrix<double, 3, 12> bm = Eigen::Matrix<double, 3, 12>::Zero();
  for (int i = 0; i < 4; ++i) {
    bm(0, 2 * i) = dx[i];
    bm(1, 2 * i + 1) = dy[i];
    bm(2, 2 * i) = dy[i];
    bm(2, 2 * i + 1) = dx[i];
  }
  const double p1x = -2 * xi * 2 / a, p2y = -2 * eta * 2 / b;  // d(1 - xi^2)/dx1, d(1 - eta^2)/dx2
  bm(0, 8) = p1x;   // a1 in u1
  bm(2, 9) = p2y;   // a2 in u1 (d/dx2)
  bm(1, 11) = p2y;  // a4 in u2
  bm(2, 10) = p1x;  // a3 in u2 (d/dx1)
  return bm;
}

// Bending B (3 x 12: w, r1, r2 per node): beta_x = r2, beta_y = -r1.
Eigen::Matrix<double, 3, 12> bending_b(double xi, double eta, double a, double b) {
  double n[4], dx[4], dy[4];
  shape(xi, eta, a, b, n, dx, dy);
  Eigen::Matrix<double, 3, 12> bb = Eigen::Matrix<double, 3, 12>::Zero();
  for (int i = 0; i < 4; ++i) {
    bb(0, 3 * i + 2) = dx[i];   // k1 = d beta_x / dx1
    bb(1, 3 * i + 1) = -dy[i];  // k2 = d beta_y / dx2
    bb(2, 3 * i + 2) = dy[i];   // k12 = d beta_x / dx2 + d beta_y / dx1
    bb(2, 3 * i + 1) = -dx[i];
  }
  return bb;
}

// Displacement-based transverse shear rows at a point: g13 = dw/dx1 + beta_x, g23 = dw/dx2 + beta_y.
Eigen::Matrix<double, 2, 12> shear_b_direct(double xi, double eta, double a, double b) {
  double n[4], dx[4], dy[4];
  shape(xi, eta, a, b, n, dx, dy);
  Eigen::Matrix<double, 2, 12> bs = Eigen::Matrix<double, 2, 12>::Zero();
  for (int i = 0; i < 4; ++i) {
    bs(0, 3 * i) = dx[i];
    bs(0, 3 * i + 2) = n[i];
    bs(1, 3 * i) = dy[i];
    bs(1, 3 * i + 1) = -n[i];
  }
  return bs;
}

// MITC4: g13 tied at the midpoints of the edges eta = -1, +1, g23 at xi = +1, -1.
Eigen::Matrix<double, 2, 12> shear_b_mitc(double xi, double eta, double a, double b) {
  Eigen::Matrix<double, 2, 12> bs;
  bs.row(0) = 0.5 * (1 - eta) * shear_b_direct(0, -1, a, b).row(0) + 0.5 * (1 + eta) * shear_b_direct(0, 1, a, b).row(0);
  bs.row(1) = 0.5 * (1 + xi) * shear_b_direct(1, 0, a, b).row(1) + 0.5 * (1 - xi) * shear_b_direct(-1, 0, a, b).row(1);
  return bs;
}

// Drilling: r3 - omega, omega = (du2/dx1 - du1/dx2) / 2 (24 columns, local DOFs).
Eigen::Matrix<double, 1, 24> drilling_b(double xi, double eta, double a, double b) {
  double n[4], dx[4], dy[4];
  shape(xi, eta, a, b, n, dx, dy);
  Eigen::Matrix<double, 1, 24> bd = Eigen::Matrix<double, 1, 24>::Zero();
  for (int i = 0; i < 4; ++i) {
    bd(6 * i + 5) = n[i];
    bd(6 * i + 1) = -0.5 * dx[i];
    bd(6 * i + 0) = 0.5 * dy[i];
  }
  return bd;
}

struct Membrane {
  Eigen::Matrix<double, 8, 8> k;                 ///< condensed
  Eigen::Matrix<double, 4, 8> alpha_of_u;        ///< incompatible modes from nodal u
};

Membrane membrane(double a, double b, const Eigen::Matrix3d& am) {
  Eigen::Matrix<double, 12, 12> k = Eigen::Matrix<double, 12, 12>::Zero();
  for (double xi : {-kGauss, kGauss}) {
    for (double eta : {-kGauss, kGauss}) {
      const auto bm = membrane_b(xi, eta, a, b);
      k += bm.transpose() * am * bm * (a * b / 4);
    }
  }
  Membrane m;
  const Eigen::Matrix4d kaa = k.block<4, 4>(8, 8);
  const Eigen::Matrix<double, 4, 8> kau = k.block<4, 8>(8, 0);
  m.alpha_of_u = -kaa.ldlt().solve(kau);
  m.k = k.block<8, 8>(0, 0) + k.block<8, 4>(0, 8) * m.alpha_of_u;
  return m;
}

void check(double a, double b, const ShellSection& s) {
  require_positive("shell element", "a_m", a);
  require_positive("shell element", "b_m", b);
  require_positive("shell element", "transverse_shear_N_per_m", s.transverse_shear_N_per_m);
  if (s.a(0, 0) <= 0 || s.a(1, 1) <= 0 || s.a(2, 2) <= 0 || s.d(0, 0) <= 0 || s.d(1, 1) <= 0 || s.d(2, 2) <= 0) {
    throw InvalidInput("shell element: A and D must have positive diagonals (A11 = " + format_value(s.a(0, 0)) +
                       ", D11 = " + format_value(s.d(0, 0)) + ")");
  }
}
}  // namespace

ShellSection isotropic_section(double e, double nu, double t, double rho) {
  ShellSection s;
  Eigen::Matrix3d q;
  q << 1, nu, 0, nu, 1, 0, 0, 0, (1 - nu) / 2;
  q *= e / (1 - nu * nu);
  s.a = q * t;
  s.d = q * t * t * t / 12;
  s.transverse_shear_N_per_m = 5.0 / 6.0 * e / (2 * (1 + nu)) * t;
  s.mass_per_area_kg_per_m2 = rho * t;
  return s;
}

Eigen::Matrix<double, 24, 24> rectangle_stiffness(double a, double b, const ShellSection& s, const ElementOptions& o) {
  check(a, b, s);
  Mat24 k = Mat24::Zero();
  // Membrane into u1, u2.
  const Membrane m = membrane(a, b, s.a);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      for (int p = 0; p < 2; ++p) {
        for (int q = 0; q < 2; ++q) k(6 * i + p, 6 * j + q) += m.k(2 * i + p, 2 * j + q);
      }
    }
  }
  // Bending and MITC4 shear into w, r1, r2.
  Eigen::Matrix<double, 12, 12> kb = Eigen::Matrix<double, 12, 12>::Zero();
  const Eigen::Matrix2d g = Eigen::Matrix2d::Identity() * s.transverse_shear_N_per_m;
  for (double xi : {-kGauss, kGauss}) {
    for (double eta : {-kGauss, kGauss}) {
      const auto bb = bending_b(xi, eta, a, b);
      const auto bs = shear_b_mitc(xi, eta, a, b);
      kb += (bb.transpose() * s.d * bb + bs.transpose() * g * bs) * (a * b / 4);
    }
  }
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      for (int p = 0; p < 3; ++p) {
        for (int q = 0; q < 3; ++q) k(6 * i + 2 + p, 6 * j + 2 + q) += kb(3 * i + p, 3 * j + q);
      }
    }
  }
  // Drilling penalty (zero for rigid in-plane rotation).
  const double kd = o.drilling_factor * s.a(2, 2);
  for (double xi : {-kGauss, kGauss}) {
    for (double eta : {-kGauss, kGauss}) {
      const auto bd = drilling_b(xi, eta, a, b);
      k += kd * bd.transpose() * bd * (a * b / 4);
    }
  }
  return 0.5 * (k + k.transpose());
}

Eigen::Matrix<double, 6, 1> rectangle_resultants(double a, double b, const ShellSection& s,
                                                 const Eigen::Matrix<double, 24, 1>& u) {
  const Membrane m = membrane(a, b, s.a);
  Eigen::Matrix<double, 12, 1> um;
  Eigen::Matrix<double, 8, 1> nodal;
  for (int i = 0; i < 4; ++i) {
    nodal(2 * i) = u(6 * i);
    nodal(2 * i + 1) = u(6 * i + 1);
  }
  um.head<8>() = nodal;
  um.tail<4>() = m.alpha_of_u * nodal;
  Eigen::Matrix<double, 12, 1> ub;
  for (int i = 0; i < 4; ++i) {
    ub(3 * i) = u(6 * i + 2);
    ub(3 * i + 1) = u(6 * i + 3);
    ub(3 * i + 2) = u(6 * i + 4);
  }
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>() = s.a * membrane_b(0, 0, a, b) * um;
  r.tail<3>() = s.d * bending_b(0, 0, a, b) * ub;
  return r;
}

}  // namespace flexmdo::condensation
