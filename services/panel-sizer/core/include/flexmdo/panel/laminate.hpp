#pragma once
// Classical laminate theory: ply stiffness, ABD matrices, ply strains and
// stresses in material axes. SI units: Pa, m, N/m, N, N m.
#include "flexmdo/domain/materials.hpp"

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace flexmdo::panel {

using domain::PlyMaterial;
using domain::validate;

/// Reduced stiffness Q in material axes [Pa] (1-2 plane, engineering shear).
Eigen::Matrix3d reduced_stiffness(const PlyMaterial& m);
/// Stress transformation from laminate (x, y, xy) to material (1, 2, 12) axes.
Eigen::Matrix3d stress_to_material(double theta_rad);
/// Q-bar of a ply at angle theta [rad] to the laminate x axis.
Eigen::Matrix3d rotated_stiffness(const PlyMaterial& m, double theta_rad);

/// A laminate: plies listed from the bottom (z = -h/2) to the top.
struct Laminate {
  std::vector<double> angles_rad;
  std::vector<double> thicknesses_m;   ///< one per ply
  std::vector<const PlyMaterial*> materials;  ///< one per ply
  double thickness_m() const;
  double mass_per_area_kg_per_m2() const;
};

/// A laminate of one material from angles in degrees, bottom first.
Laminate make_laminate(const PlyMaterial& m, const std::vector<double>& angles_deg);

struct Abd {
  Eigen::Matrix3d a;  ///< N/m
  Eigen::Matrix3d b;  ///< N
  Eigen::Matrix3d d;  ///< N m
  Eigen::Matrix<double, 6, 6> full() const;
};

Abd abd(const Laminate& laminate);

/// Stresses of every ply in material axes (sigma1, sigma2, tau12) [Pa], at
/// the ply's top and bottom faces, under running loads
/// (Nx, Ny, Nxy [N/m], Mx, My, Mxy [N]).
struct PlyStress {
  int ply = 0;
  Eigen::Vector3d bottom_Pa, top_Pa;
};
std::vector<PlyStress> ply_stresses(const Laminate& laminate, const Eigen::Matrix<double, 6, 1>& loads);

/// Mid-plane strains and curvatures from the running loads.
Eigen::Matrix<double, 6, 1> midplane_strains(const Laminate& laminate, const Eigen::Matrix<double, 6, 1>& loads);

/// Tsai-Hill failure index (>= 1 fails): (s1/X)^2 - s1 s2 / X^2 + (s2/Y)^2 + (t12/S)^2,
/// with X, Y the tension or compression strength as the sign of the stress requires.
double tsai_hill_index(const PlyMaterial& m, const Eigen::Vector3d& stress_Pa);

}  // namespace flexmdo::panel
