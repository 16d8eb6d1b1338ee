#include "flexmdo/panel/buckling.hpp"

#include "flexmdo/util/errors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flexmdo::panel {

CompressionBuckling compression_buckling(const PlateD& d, double a, double b) {
  require_positive("compression_buckling", "a_m", a);
  require_positive("compression_buckling", "b_m", b);
  const double ar = a / b;
  CompressionBuckling best{std::numeric_limits<double>::infinity(), 1};
  for (int m = 1; m <= 200; ++m) {
    const double mm = m * m;
    const double n = M_PI * M_PI *
                     (d.d11 * mm * mm + 2 * (d.d12 + 2 * d.d66) * mm * ar * ar + d.d22 * ar * ar * ar * ar) /
                     (a * a * mm);
    if (n < best.n_cr_N_per_m) best = {n, m};
    else if (m > 2 * ar + 2) break;  // past the minimum
  }
  return best;
}

double long_plate_compression_buckling(const PlateD& d, double b) {
  return 2 * M_PI * M_PI / (b * b) * (std::sqrt(d.d11 * d.d22) + d.d12 + 2 * d.d66);
}

double shear_buckling(const PlateD& d, double b) {
  require_positive("shear_buckling", "b_m", b);
  // N(alpha, AR) of Kassapoglou eq. 6.28 with the plate width b in place of a
  // (infinitely long plate); minimized over t = tan(alpha) > 0 and AR > 0.
  auto n = [&](double t, double ar) {
    const double t2 = t * t, ar2 = ar * ar, ar4 = ar2 * ar2;
    return M_PI * M_PI / (2 * ar2 * b * b * t) *
           (d.d11 * (1 + 6 * t2 * ar2 + t2 * t2 * ar4) + 2 * (d.d12 + 2 * d.d66) * (ar2 + ar4 * t2) + d.d22 * ar4);
  };
  // Coarse grid in log space, then coordinate refinement (the function is smooth, with one minimum).
  double best = std::numeric_limits<double>::infinity(), bt = 1, ba = 1;
  for (int i = -12; i <= 12; ++i) {
    for (int j = -12; j <= 12; ++j) {
      const double t = std::pow(10.0, i / 6.0), ar = std::pow(10.0, j / 6.0);
      const double v = n(t, ar);
      if (v < best) {
        best = v;
        bt = t;
        ba = ar;
      }
    }
  }
  double step = std::pow(10.0, 1 / 6.0);
  for (int it = 0; it < 200 && step > 1 + 1e-12; ++it) {
    bool moved = false;
    for (const auto& [dt, da] : {std::pair{step, 1.0}, {1 / step, 1.0}, {1.0, step}, {1.0, 1 / step}}) {
      const double v = n(bt * dt, ba * da);
      if (v < best) {
        best = v;
        bt *= dt;
        ba *= da;
        moved = true;
      }
    }
    if (!moved) step = std::sqrt(step);
  }
  return best;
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
