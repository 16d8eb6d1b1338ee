#include "flexmdo/loads/gust.hpp"

#include "flexmdo/util/errors.hpp"

#include <algorithm>
#include <cmath>

namespace flexmdo::loads {

double cs25_reference_gust_velocity_eas_m_per_s(double h) {
  require_finite("CS-25 gust", "altitude_m", h);
  if (h <= 0) return 17.07;
  if (h <= 4572.0) return 17.07 + (13.41 - 17.07) * h / 4572.0;
  if (h <= 18288.0) return 13.41 + (6.36 - 13.41) * (h - 4572.0) / (18288.0 - 4572.0);
  return 6.36;
}

double cs25_alleviation_factor(double mlw, double mtow, double mzfw, double zmo, double h) {
  const std::string where = "CS-25 gust alleviation factor";
  require_positive(where, "max_takeoff_mass_kg", mtow);
  require_in_range(where, "max_landing_mass_kg", mlw, 1e-9, mtow);
  require_in_range(where, "max_zero_fuel_mass_kg", mzfw, 1e-9, mtow);
  require_in_range(where, "max_operating_altitude_m", zmo, 0.0, 76200.0);
  const double r1 = mlw / mtow;
  const double r2 = mzfw / mtow;
  const double fgm = std::sqrt(r2 * std::tan(M_PI * r1 / 4.0));
  const double fgz = 1.0 - zmo / 76200.0;
  const double fg0 = 0.5 * (fgz + fgm);
  if (zmo <= 0 || h >= zmo) return 1.0;
  const double x = std::max(0.0, h) / zmo;
  return fg0 + (1.0 - fg0) * x;
}

double cs25_design_gust_velocity_eas_m_per_s(double u_ref, double fg, double gradient_m) {
  require_positive("CS-25 gust", "gradient_m", gradient_m);
  return u_ref * fg * std::pow(gradient_m / 107.0, 1.0 / 6.0);
}

double eas_to_tas(double v_eas, double rho) { return v_eas * std::sqrt(kSeaLevelDensity_kg_per_m3 / rho); }

double one_minus_cos(double u, double h, double s) {
  if (s <= 0 || s >= 2 * h) return 0.0;
  return 0.5 * u * (1.0 - std::cos(M_PI * s / h));
}

}  // namespace flexmdo::loads
