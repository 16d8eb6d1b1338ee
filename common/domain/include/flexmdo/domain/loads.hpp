#pragma once
// The six internal loads of a beam cut, in one canonical order and with one
// set of names for every discipline, file and plot: Fx Fy Fz Mx My Mz, body
// axes (x aft, y starboard, z up), what the outboard (aft) part applies to
// the inboard (forward) one. The IDL's LoadQuantity enumerates them in
// another order (Fx Fy Fz My Mz Mx); flexmdo::idl_translate maps it.
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace flexmdo::domain {

enum LoadComponent : int { Fx = 0, Fy = 1, Fz = 2, Mx = 3, My = 4, Mz = 5 };
inline constexpr int kLoadComponents = 6;

/// Short names, as plots and tables print them.
inline constexpr std::array<const char*, 6> kLoadSymbol = {"Fx", "Fy", "Fz", "Mx", "My", "Mz"};
/// Keys of the file formats (load tables, results.json, CSV headers).
inline constexpr std::array<const char*, 6> kLoadKey = {"shear_x_N",   "shear_y_N",           "shear_z_N",
                                                         "torsion_N_m", "bending_moment_y_N_m", "bending_moment_z_N_m"};
/// What each one is, for messages.
inline constexpr std::array<const char*, 6> kLoadMeaning = {"axial force",      "lateral shear",      "vertical shear",
                                                             "torsion moment",   "vertical bending",   "lateral bending"};
inline constexpr std::array<const char*, 6> kLoadUnit = {"N", "N", "N", "N m", "N m", "N m"};

/// The six loads as a vector in the canonical order (what the loads core computes with).
using LoadVector = Eigen::Matrix<double, 6, 1>;

/// The six loads of one cut, by name and by component.
struct InternalLoads {
  double fx_N = 0, fy_N = 0, fz_N = 0;        ///< axial force, lateral and vertical shear
  double mx_N_m = 0, my_N_m = 0, mz_N_m = 0;  ///< torsion, vertical and lateral bending

  double operator[](LoadComponent c) const { return *field(const_cast<InternalLoads*>(this), c); }
  double& operator[](LoadComponent c) { return *field(this, c); }
  LoadVector vector() const {
    LoadVector v;
    v << fx_N, fy_N, fz_N, mx_N_m, my_N_m, mz_N_m;
    return v;
  }
  static InternalLoads from(const LoadVector& v) { return {v[Fx], v[Fy], v[Fz], v[Mx], v[My], v[Mz]}; }

 private:
  static double* field(InternalLoads* l, LoadComponent c) {
    switch (c) {
      case Fx: return &l->fx_N;
      case Fy: return &l->fy_N;
      case Fz: return &l->fz_N;
      case Mx: return &l->mx_N_m;
      case My: return &l->my_N_m;
      case Mz: break;
    }
    return &l->mz_N_m;
  }
};

/// How far `now` moved from `before`: the largest |now - before| over the
/// six loads, each over max(|now|, 5 % of its group's scale; forces Fx Fy Fz
/// and moments Mx My Mz are the two groups), so that a load far below its
/// group (the torsion of a symmetric gust) counts against that floor, not
/// against its own round-off. What the study's convergence test and its
/// kept layout compare (docs/orchestrator.md).
inline double relative_load_change(const LoadVector& now, const LoadVector& before, double force_scale,
                                   double moment_scale) {
  double change = 0;
  for (int k = 0; k < kLoadComponents; ++k) {
    const double scale = k < 3 ? force_scale : moment_scale;
    const double ref = std::max({std::abs(now[k]), 0.05 * scale, 1e-300});
    change = std::max(change, std::abs(now[k] - before[k]) / ref);
  }
  return change;
}

}  // namespace flexmdo::domain
