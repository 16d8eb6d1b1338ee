#include "flexmdo/panel/buckling.hpp"

#include "flexmdo/util/errors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace flexmdo::panel {

double d22_over_d11_fourth_root(const PlateD& d) { return std::pow(d.d22 / d.d11, 0.25); }

CompressionBuckling compression_buckling(const PlateD& d, double a, double b) {
  return compression_buckling(d, a, b, d22_over_d11_fourth_root(d));
}

CompressionBuckling compression_buckling(const PlateD& d, double a, double b, double fourth_root) {
  require_positive("compression_buckling", "a_m", a);
  require_positive("compression_buckling", "b_m", b);
  const double ar = a / b;
  auto n_of = [&](int m) {
    const double mm = static_cast<double>(m) * m;
    return M_PI * M_PI * (d.d11 * mm * mm + 2 * (d.d12 + 2 * d.d66) * mm * ar * ar + d.d22 * ar * ar * ar * ar) /
           (a * a * mm);
  };
  // N(m) = pi^2 [D11 m^2 / a^2 + 2 H / b^2 + D22 a^2 / (m^2 b^4)] is convex in m^2 with its
  // minimum at m* = AR (D22 / D11)^(1/4): only the integers around m* need checking.
  const double m_star = ar * fourth_root;
  const int m_lo = std::max(1, static_cast<int>(std::floor(m_star)));
  CompressionBuckling best{n_of(m_lo), m_lo};
  if (n_of(m_lo + 1) < best.n_cr_N_per_m) best = {n_of(m_lo + 1), m_lo + 1};
  return best;
}

double long_plate_compression_buckling(const PlateD& d, double b) {
  return 2 * M_PI * M_PI / (b * b) * (std::sqrt(d.d11 * d.d22) + d.d12 + 2 * d.d66);
}

namespace {
// shear_buckling's coarse grid in ln tan(alpha): i * kShearGridStep, |i| <= kShearGrid.
constexpr int kShearGrid = 16;
constexpr double kShearGridStep = 0.25;

// tan(alpha) at the grid's points, the same numbers std::exp gives, computed once.
const std::array<double, 2 * kShearGrid + 1>& shear_grid_tangents() {
  static const auto table = [] {
    std::array<double, 2 * kShearGrid + 1> t{};
    for (int i = -kShearGrid; i <= kShearGrid; ++i) t[i + kShearGrid] = std::exp(i * kShearGridStep);
    return t;
  }();
  return table;
}
}  // namespace

double shear_buckling(const PlateD& d, double b) {
  require_positive("shear_buckling", "b_m", b);
  // Kassapoglou eq. 6.28 for the infinitely long plate of width b, with
  // t = tan(alpha) and X = AR^2:
  //   N = pi^2 / (2 b^2 t) [D11/X + 6 D11 t^2 + D11 t^4 X + 2H (1 + t^2 X) + D22 X],  H = D12 + 2 D66.
  // The minimum over X is closed form, X* = sqrt(D11 / (D11 t^4 + 2 H t^2 + D22)), which leaves
  //   N(t) = pi^2 / (2 b^2 t) [2 sqrt(D11 (D11 t^4 + 2 H t^2 + D22)) + 6 D11 t^2 + 2 H],
  // minimized over t by golden-section search in log t.
  const double h = d.d12 + 2 * d.d66;
  auto n_at = [&](double t) {
    const double t2 = t * t;
    return M_PI * M_PI / (2 * b * b * t) *
           (2 * std::sqrt(d.d11 * (d.d11 * t2 * t2 + 2 * h * t2 + d.d22)) + 6 * d.d11 * t2 + 2 * h);
  };
  auto n = [&](double lt) { return n_at(std::exp(lt)); };
  // Bracket on a coarse log grid, then golden section.
  const auto& tangents = shear_grid_tangents();
  double best_lt = 0, best = std::numeric_limits<double>::infinity();
  for (int i = -kShearGrid; i <= kShearGrid; ++i) {
    const double v = n_at(tangents[i + kShearGrid]);
    if (v < best) {
      best = v;
      best_lt = i * kShearGridStep;
    }
  }
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double lo = best_lt - 0.25, hi = best_lt + 0.25;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = n(x1), f2 = n(x2);
  for (int it = 0; it < 34; ++it) {  // bracket 0.5 * 0.618^34: 4e-8 in log t
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = n(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = n(x2);
    }
  }
  return std::min({best, f1, f2});
}

double shear_buckling_lower_bound(const PlateD& d, double b) {
  // With t = tan(alpha), N(t) = pi^2 / (2 b^2) F(t), F(t) = 2 sqrt(D11) sqrt(D11 t^2 + 2H + D22 / t^2)
  // + 6 D11 t + 2H / t. For H >= 0, sqrt(D11 t^2 + 2H + D22 / t^2) >= (sqrt(D11) t + sqrt(D22) / t) / sqrt(2),
  // so F(t) >= (6 + sqrt(2)) D11 t + (sqrt(2) sqrt(D11 D22) + 2H) / t >= 2 sqrt((6 + sqrt(2)) D11
  // (sqrt(2) sqrt(D11 D22) + 2H)): both parts at one t (bounding each at its own minimum, as before,
  // gave 2 sqrt(2) D11^(3/4) D22^(1/4) + 2 sqrt(12 D11 H), never more than this).
  const double h = d.d12 + 2 * d.d66;
  if (!(h >= 0)) return 0;
  const double f = 2 * std::sqrt((6 + std::sqrt(2.0)) * d.d11 * (std::sqrt(2.0) * std::sqrt(d.d11 * d.d22) + 2 * h));
  return (1 - 1e-12) * M_PI * M_PI / (2 * b * b) * f;
}

double shear_buckling_least_d11(const PlateD& d, double b, double nxy) {
  require_positive("shear_buckling_least_d11", "b_m", b);
  // At each grid point, N(t) = pi^2 / (2 b^2 t) [2 sqrt(D11 (D11 t^4 + 2 H t^2 + D22)) + 6 D11 t^2 + 2 H]
  // = |Nxy| is, with c = 2 b^2 t |Nxy| / pi^2 - 2 H and the root squared
  // out, 32 t^4 D11^2 - (12 t^2 c + 8 H t^2 + 4 D22) D11 + c^2 = 0: its
  // smaller root (the larger has 6 D11 t^2 > c). N(t) grows with D11.
  const double h = d.d12 + 2 * d.d66, n = std::abs(nxy);
  double d11 = 0;
  for (int i = -kShearGrid; i <= kShearGrid; ++i) {
    const double t = shear_grid_tangents()[i + kShearGrid], t2 = t * t;
    const double c = 2 * b * b * t * n / (M_PI * M_PI) - 2 * h;
    if (!(c > 0)) continue;
    const double q = 12 * t2 * c + 8 * h * t2 + 4 * d.d22;
    d11 = std::max(d11, 2 * c * c / (q + std::sqrt(std::max(0.0, q * q - 128 * t2 * t2 * c * c))));
  }
  return (1 - 1e-9) * d11;
}

double combined_reserve_factor(double nx_c, double nx_cr, double nxy, double nxy_cr) {
  const double rc = std::max(0.0, nx_c) / nx_cr;
  const double rs = std::abs(nxy) / nxy_cr;
  if (rc == 0 && rs == 0) return std::numeric_limits<double>::infinity();
  if (rs == 0) return 1 / rc;
  // lambda rc + lambda^2 rs^2 = 1
  return (-rc + std::sqrt(rc * rc + 4 * rs * rs)) / (2 * rs * rs);
}

double wrinkling_stress_Pa(double ef, double ec, double gc) { return 0.5 * std::cbrt(ef * ec * gc); }

double shear_crimping_N_per_m(double gc, double tc, double tf) { return gc * (tc + tf) * (tc + tf) / tc; }

double sandwich_buckling_N_per_m(double nb, double ns) { return 1.0 / (1.0 / nb + 1.0 / ns); }

double column_buckling_N_per_m(double ei, double l) { return M_PI * M_PI * ei / (l * l); }

double crippling_ratio_one_edge_free(double bt) { return std::min(1.0, 1.63 / std::pow(bt, 0.717)); }

}  // namespace flexmdo::panel
