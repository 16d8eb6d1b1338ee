#include "flexmdo/domain/thin_walled.hpp"

#include "flexmdo/util/errors.hpp"

#include <cmath>

namespace flexmdo::domain {

namespace {
using Eigen::Vector2d;

void check(const std::vector<PanelGeometry>& p) {
  if (p.size() < 3) throw InvalidInput("section: " + std::to_string(p.size()) + " panels; a closed cell needs at least 3");
  for (std::size_t i = 0; i < p.size(); ++i) {
    require_positive("section panel " + std::to_string(i + 1), "axial_stiffness_N_per_m", p[i].axial_stiffness_N_per_m);
    if ((p[i].end_m - p[i].start_m).norm() <= 0) {
      throw InvalidInput("section panel " + std::to_string(i + 1) + " has zero length");
    }
    const auto& next = p[(i + 1) % p.size()];
    if ((p[i].end_m - next.start_m).norm() > 1e-9) {
      throw InvalidInput("section panel " + std::to_string(i + 1) + " does not end where panel " +
                         std::to_string((i + 1) % p.size() + 1) + " starts: the outline is not closed");
    }
  }
}

// Integral over a straight panel of f(y, z) = c0 + cy y + cz z etc.: the
// helpers below integrate polynomials exactly with Simpson's rule (exact to cubic).
template <class F>
double integrate(const PanelGeometry& p, F f) {
  const double l = (p.end_m - p.start_m).norm();
  const Vector2d m = 0.5 * (p.start_m + p.end_m);
  return l / 6.0 * (f(p.start_m) + 4 * f(m) + f(p.end_m));
}
}  // namespace

std::vector<PanelGeometry> elliptic_polygon(int n, double a, double b, double k) {
  require_in_range("section", "panel count", n, 3, 400);
  require_positive("section", "half_width_m", a);
  require_positive("section", "half_height_m", b);
  std::vector<PanelGeometry> out(n);
  const double step = 2 * M_PI / n;
  auto vertex = [&](int i) {
    // Panel 1 centred on the crown: vertices at 90 deg + step/2 - i step.
    const double t = M_PI / 2 + step / 2 - i * step;
    return Vector2d(a * std::cos(t), b * std::sin(t));
  };
  for (int i = 0; i < n; ++i) out[i] = {vertex(i), vertex(i + 1), k};
  return out;
}

std::vector<PanelGeometry> regular_polygon(int n, double r, double k) { return elliptic_polygon(n, r, r, k); }

SectionProperties properties(const std::vector<PanelGeometry>& p) {
  check(p);
  SectionProperties s;
  Vector2d first = Vector2d::Zero();
  for (const auto& q : p) {
    const double l = (q.end_m - q.start_m).norm();
    s.ea_N += q.axial_stiffness_N_per_m * l;
    first += q.axial_stiffness_N_per_m * l * 0.5 * (q.start_m + q.end_m);
  }
  s.centroid_m = first / s.ea_N;
  for (const auto& q : p) {
    const Vector2d c = s.centroid_m;
    s.iyy += q.axial_stiffness_N_per_m * integrate(q, [&](const Vector2d& x) { return (x.y() - c.y()) * (x.y() - c.y()); });
    s.izz += q.axial_stiffness_N_per_m * integrate(q, [&](const Vector2d& x) { return (x.x() - c.x()) * (x.x() - c.x()); });
    s.iyz += q.axial_stiffness_N_per_m * integrate(q, [&](const Vector2d& x) { return (x.x() - c.x()) * (x.y() - c.y()); });
    // Enclosed area (shoelace), positive for either orientation.
    s.enclosed_area_m2 += 0.5 * (q.start_m.x() * q.end_m.y() - q.end_m.x() * q.start_m.y());
  }
  s.enclosed_area_m2 = std::abs(s.enclosed_area_m2);
  return s;
}

std::vector<PanelLoads> panel_loads(const std::vector<PanelGeometry>& p, const InternalLoads& l) {
  const SectionProperties s = properties(p);
  for (double v : {l.fx_N, l.fy_N, l.fz_N, l.mx_N_m, l.my_N_m, l.mz_N_m}) {
    require_finite("section root loads", "value", v);
  }
  const Vector2d c = s.centroid_m;
  // Strain eps = e0 + ky (y - yc) + kz (z - zc):  M_y = ky Iyz + kz Iyy,  M_z = -(ky Izz + kz Iyz)
  // (moments about the centroid; about O they differ by N x offset).
  const double my = l.my_N_m - l.fx_N * c.y();
  const double mz = l.mz_N_m + l.fx_N * c.x();
  Eigen::Matrix2d a;
  a << s.iyz, s.iyy, -s.izz, -s.iyz;
  const Eigen::Vector2d k = a.fullPivLu().solve(Eigen::Vector2d(my, mz));
  const double e0 = l.fx_N / s.ea_N;
  auto strain = [&](const Vector2d& x) { return e0 + k(0) * (x.x() - c.x()) + k(1) * (x.y() - c.y()); };
  // Shear: along x, dNx/dx + dq/ds = 0. The shear forces set the rates of
  // the curvatures; the open flow is linear in the rates, so the rates that
  // give (S_y, S_z) come from a 2 x 2 system. The open flow closes to zero
  // around the cell (first moments about the centroid vanish).
  const std::size_t n = p.size();
  struct Flow {
    std::vector<double> s, m, e;  // at start, middle, end of each panel
  };
  auto open_flow = [&](double dky, double dkz) {
    Flow f{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
    double q = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto& g = p[i];
      auto rate = [&](const Vector2d& x) {
        return g.axial_stiffness_N_per_m * (dky * (x.x() - c.x()) + dkz * (x.y() - c.y()));
      };
      const double len = (g.end_m - g.start_m).norm();
      const Vector2d mid = 0.5 * (g.start_m + g.end_m);
      f.s[i] = q;
      f.m[i] = q - 0.5 * len * 0.5 * (rate(g.start_m) + rate(mid));  // rate is linear: exact
      f.e[i] = q - len * 0.5 * (rate(g.start_m) + rate(g.end_m));
      q = f.e[i];
    }
    return f;
  };
  // (S_y, S_z, T about O) of a flow plus a constant q0.
  auto resultant = [&](const Flow& f, double q0) {
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const auto& g = p[i];
      const double len = (g.end_m - g.start_m).norm();
      const Vector2d t = (g.end_m - g.start_m) / len;
      const double iq = len / 6.0 * (f.s[i] + 4 * f.m[i] + f.e[i]) + q0 * len;  // q quadratic: Simpson exact
      r(0) += iq * t.x();
      r(1) += iq * t.y();
      r(2) += iq * (g.start_m.x() * t.y() - g.start_m.y() * t.x());
    }
    return r;
  };
  const Flow u1 = open_flow(1, 0), u2 = open_flow(0, 1);
  const Eigen::Vector3d r1 = resultant(u1, 0), r2 = resultant(u2, 0), rq = resultant(open_flow(0, 0), 1.0);
  Eigen::Matrix2d m2;
  m2 << r1(0), r2(0), r1(1), r2(1);
  const Eigen::Vector2d rates = m2.fullPivLu().solve(Eigen::Vector2d(l.fy_N, l.fz_N));
  const Flow f = open_flow(rates(0), rates(1));
  const double torque_open = resultant(f, 0)(2);
  const double q0 = (l.mx_N_m - torque_open) / rq(2);  // rq(2) = +-2 A
  std::vector<PanelLoads> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& g = p[i];
    const Vector2d mid = 0.5 * (g.start_m + g.end_m);
    out[i].nx_start_N_per_m = g.axial_stiffness_N_per_m * strain(g.start_m);
    out[i].nx_mid_N_per_m = g.axial_stiffness_N_per_m * strain(mid);
    out[i].nx_end_N_per_m = g.axial_stiffness_N_per_m * strain(g.end_m);
    const double qs = f.s[i] + q0, qm = f.m[i] + q0, qe = f.e[i] + q0;
    out[i].nxy_mean_N_per_m = (qs + 4 * qm + qe) / 6.0;
    // Largest |q| of the parabola through (0, qs), (1/2, qm), (1, qe).
    double worst = std::max({std::abs(qs), std::abs(qm), std::abs(qe)});
    const double a2 = 2 * qs - 4 * qm + 2 * qe, a1 = -3 * qs + 4 * qm - qe;
    if (a2 != 0) {
      const double xv = -a1 / (2 * a2);
      if (xv > 0 && xv < 1) worst = std::max(worst, std::abs(qs + a1 * xv + a2 * xv * xv));
    }
    out[i].nxy_max_abs_N_per_m = worst;
  }
  return out;
}

InternalLoads resultants(const std::vector<PanelGeometry>& p, const std::vector<PanelLoads>& l) {
  InternalLoads r;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& g = p[i];
    const double len = (g.end_m - g.start_m).norm();
    const Vector2d t = (g.end_m - g.start_m) / len;
    const Vector2d mid = 0.5 * (g.start_m + g.end_m);
    const auto& q = l[i];
    r.fx_N += len / 6.0 * (q.nx_start_N_per_m + 4 * q.nx_mid_N_per_m + q.nx_end_N_per_m);
    // Nx linear, z linear: the product is quadratic, Simpson is exact.
    r.my_N_m += len / 6.0 * (q.nx_start_N_per_m * g.start_m.y() + 4 * q.nx_mid_N_per_m * mid.y() +
                                           q.nx_end_N_per_m * g.end_m.y());
    r.mz_N_m -= len / 6.0 * (q.nx_start_N_per_m * g.start_m.x() + 4 * q.nx_mid_N_per_m * mid.x() +
                                           q.nx_end_N_per_m * g.end_m.x());
    const double iq = q.nxy_mean_N_per_m * len;
    r.fy_N += iq * t.x();
    r.fz_N += iq * t.y();
    r.mx_N_m += iq * (g.start_m.x() * t.y() - g.start_m.y() * t.x());
  }
  return r;
}

}  // namespace flexmdo::domain
