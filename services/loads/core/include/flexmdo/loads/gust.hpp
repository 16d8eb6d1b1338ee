#pragma once
// CS-25.341(a) discrete gust: 1-cos shape, reference gust velocity, flight
// profile alleviation factor. Sources and worked numbers: docs/loads.md.

namespace flexmdo::loads {

inline constexpr double kSeaLevelDensity_kg_per_m3 = 1.225;
inline constexpr double kGravity_m_per_s2 = 9.80665;

/// CS-25.341(a)(5) reference gust velocity at V_C [m/s EAS]: 17.07 at sea level,
/// 13.41 at 4572 m, 6.36 at 18288 m, linear in between (constant beyond).
double cs25_reference_gust_velocity_eas_m_per_s(double altitude_m);

/// CS-25.341(a)(6) flight profile alleviation factor at an altitude:
/// Fg(0) = (Fgz + Fgm) / 2, Fgm = sqrt(R2 tan(pi R1 / 4)), Fgz = 1 - Zmo / 76200 m,
/// R1 = MLW/MTOW, R2 = MZFW/MTOW; linear to 1 at Zmo, 1 above.
double cs25_alleviation_factor(double max_landing_mass_kg, double max_takeoff_mass_kg,
                               double max_zero_fuel_mass_kg, double max_operating_altitude_m,
                               double altitude_m);

/// Design gust velocity U_ds = U_ref Fg (H / 107 m)^(1/6) [m/s EAS].
double cs25_design_gust_velocity_eas_m_per_s(double u_ref_eas_m_per_s, double fg,
                                             double gradient_m);

/// EAS to TAS: v_eas sqrt(rho0 / rho).
double eas_to_tas(double v_eas_m_per_s, double density_kg_per_m3);

/// 1-cos gust velocity at penetration distance s [m]: U/2 (1 - cos(pi s / H))
/// for 0 <= s <= 2H, 0 elsewhere.
double one_minus_cos(double amplitude_m_per_s, double gradient_m, double distance_m);

}  // namespace flexmdo::loads
