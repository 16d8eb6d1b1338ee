#pragma once
// Buckling and sandwich instability formulas, each from a named source
// (docs/panel.md): orthotropic plates (Kassapoglou, Design and Analysis of
// Composite Structures, ch. 6), sandwich face wrinkling (Hoff-Mautner),
// shear crimping, sandwich overall buckling with core shear, crippling.
// SI units; D in N m, running loads in N/m.

namespace flexmdo::panel {

/// Bending stiffnesses of a specially orthotropic plate.
struct PlateD {
  double d11 = 0, d12 = 0, d22 = 0, d66 = 0;
};

struct CompressionBuckling {
  double n_cr_N_per_m = 0;
  int half_waves = 1;   ///< along the loaded length a
};

/// Simply supported a x b plate under Nx (along a): Kassapoglou eq. 6.6,
/// N = pi^2 [D11 m^4 + 2 (D12 + 2 D66) m^2 AR^2 + D22 AR^4] / (a^2 m^2),
/// AR = a / b, minimized over the half-wave count m.
CompressionBuckling compression_buckling(const PlateD& d, double a_m, double b_m);
/// The same, bit for bit, with (D22 / D11)^(1/4) given (for a plate whose D
/// is fixed while a and b vary: the power once, not per call).
CompressionBuckling compression_buckling(const PlateD& d, double a_m, double b_m, double d22_over_d11_fourth_root);
/// (D22 / D11)^(1/4), as compression_buckling computes it.
double d22_over_d11_fourth_root(const PlateD& d);

/// Long-plate limit 2 pi^2 / b^2 (sqrt(D11 D22) + D12 + 2 D66).
double long_plate_compression_buckling(const PlateD& d, double b_m);

/// Infinitely long simply supported plate of width b under shear:
/// Kassapoglou eqs. 6.28 to 6.30 (single-term Ritz, minimized over the wave
/// angle and the wavelength ratio). About 5.7 % above the exact isotropic value.
double shear_buckling(const PlateD& d, double b_m);

/// A closed-form lower bound of shear_buckling (0 unless H = D12 + 2 D66 >= 0):
/// Kassapoglou's N(t) bounded below at one wave angle t for both its parts,
/// pi^2 / (2 b^2) 2 sqrt((6 + sqrt 2) D11 (sqrt 2 sqrt(D11 D22) + 2 H)), less
/// 1e-12 for round-off (docs/panel.md). For skipping the search where it cannot matter.
double shear_buckling_lower_bound(const PlateD& d, double b_m);

/// The least D11 with which shear_buckling can reach |nxy| for the plate's
/// D12, D22, D66 (its D11 is not used): the search returns at most N(t) at
/// each point of its coarse grid in t = tan(alpha), and N(t) grows with D11,
/// so below this D11 (the largest over the grid of the D11 that makes N(t) =
/// |nxy|, less 1e-9 for round-off) shear_buckling < |nxy|. 0 when no D11 is needed.
double shear_buckling_least_d11(const PlateD& d, double b_m, double nxy_N_per_m);

/// Combined compression and shear: interaction Rc + Rs^2 = 1, returns the
/// reserve factor lambda with lambda Nx / Nx_cr + (lambda Nxy / Nxy_cr)^2 = 1
/// (compression positive; tension in x does not reduce the shear allowable).
double combined_reserve_factor(double nx_compression_N_per_m, double nx_cr, double nxy_N_per_m, double nxy_cr);

/// Face wrinkling stress 0.5 (E_f E_c G_c)^(1/3) (homogeneous core) [Pa].
double wrinkling_stress_Pa(double face_modulus_Pa, double core_modulus_Pa, double core_shear_modulus_Pa);

/// Shear crimping load G_c (t_c + t_f)^2 / t_c [N/m].
double shear_crimping_N_per_m(double core_shear_modulus_Pa, double core_thickness_m, double face_thickness_m);

/// Overall buckling of a sandwich with core shear: 1/N = 1/N_bending + 1/N_shear.
double sandwich_buckling_N_per_m(double bending_buckling_N_per_m, double shear_crimping_N_per_m);

/// Column (wide-panel) buckling between frames, pinned: pi^2 EI / L^2 per width [N/m].
double column_buckling_N_per_m(double bending_stiffness_N_m, double length_m);

/// Crippling ratio sigma_crip / sigma_cu of a one-edge-free flange,
/// 1.63 / (b/t)^0.717, capped at 1 (Kassapoglou, empirical).
double crippling_ratio_one_edge_free(double width_to_thickness);

}  // namespace flexmdo::panel
