#pragma once
// Flat 4-node shell element for rectangular panels and the shell model of
// a polygonal aft fuselage (docs/condensation.md).
//
// Element (in its own axes x1, x2 in the plane, x3 normal; nodes 1..4
// counter-clockwise from (0, 0), sides a along x1 and b along x2):
//   membrane: bilinear Q4 with Wilson's two incompatible modes per
//             displacement, condensed at element level (QM6): exact for
//             in-plane bending of rectangles, passes the patch test;
//   bending:  Mindlin-Reissner with MITC4 assumed transverse shear strains
//             (tying points at the edge midpoints): no shear locking;
//   drilling: a penalty k = drilling_factor x G12 t x area on the rotation
//             about the normal, against the rigid-body drilling mode;
//   mass:     lumped, a quarter of the element's mass on each node (translations).
// Six DOFs per node in global axes: ux, uy, uz, rx, ry, rz.
#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <string>
#include <vector>

namespace flexmdo::condensation {

/// Stiffness of a shell section (per unit width) in its axes.
struct ShellSection {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();  ///< membrane A [N/m]
  Eigen::Matrix3d d = Eigen::Matrix3d::Zero();  ///< bending D [N m]
  double transverse_shear_N_per_m = 0;          ///< k G13 t = k G23 t
  double mass_per_area_kg_per_m2 = 0;
};

/// Isotropic plate: A = E t / (1 - nu^2) [...], D = E t^3 / 12 (1 - nu^2) [...], shear 5/6 G t.
ShellSection isotropic_section(double e_Pa, double nu, double thickness_m, double density_kg_per_m3);

struct ElementOptions {
  double drilling_factor = 1e-3;
};

/// The 24 x 24 stiffness of a rectangle a x b in its own axes (DOFs per
/// node: u1, u2, u3, r1, r2, r3).
Eigen::Matrix<double, 24, 24> rectangle_stiffness(double a_m, double b_m, const ShellSection& section,
                                                  const ElementOptions& options = {});

/// Running loads (N1, N2, N12) and moments (M1, M2, M12) at the centre of a
/// rectangle for element nodal displacements (for patch tests and recovery).
Eigen::Matrix<double, 6, 1> rectangle_resultants(double a_m, double b_m, const ShellSection& section,
                                                 const Eigen::Matrix<double, 24, 1>& displacements);

}  // namespace flexmdo::condensation
