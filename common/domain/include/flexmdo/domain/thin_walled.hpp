#pragma once
// Thin-walled single-cell section of flat panels: from the six root loads of
// a section to the running loads of every panel (layer 2 of the paper).
//
// Section axes: body y (starboard) and z (up) in the plane of the section,
// x aft. Panels are numbered from the crown (panel 1 centred on +z), going
// towards +y (clockwise for a viewer looking forward, from behind).
// Loads are the internal loads of the cut (what the aft part applies to the
// forward one), as flexmdo-loads reports them for fuselage beams:
// N = integral Nx ds, M_y = integral Nx z ds, M_z = -integral Nx y ds,
// S_y, S_z the resultants of the shear flow, T its moment about the x axis.
#include "flexmdo/domain/loads.hpp"

#include <Eigen/Dense>

#include <vector>

namespace flexmdo::domain {

struct PanelGeometry {
  Eigen::Vector2d start_m, end_m;          ///< (y, z) of the panel's ends, in numbering order
  double axial_stiffness_N_per_m = 1;      ///< membrane Ex t along x, > 0
};

/// A regular polygon of `panels` equal panels inscribed... with vertices on a
/// circle of radius R (a polygon with a panel centred on the crown).
std::vector<PanelGeometry> regular_polygon(int panels, double radius_m, double axial_stiffness_N_per_m);

/// Elliptical outline with half-width a (y) and half-height b (z).
std::vector<PanelGeometry> elliptic_polygon(int panels, double half_width_m, double half_height_m,
                                            double axial_stiffness_N_per_m);

struct PanelLoads {
  double nx_start_N_per_m = 0, nx_mid_N_per_m = 0, nx_end_N_per_m = 0;  ///< linear along the panel
  double nxy_mean_N_per_m = 0;     ///< mean shear flow over the panel (positive along start -> end)
  double nxy_max_abs_N_per_m = 0;  ///< largest |shear flow| on the panel
};

struct SectionProperties {
  Eigen::Vector2d centroid_m;      ///< stiffness-weighted
  double ea_N = 0;                 ///< integral K ds
  double iyy = 0, izz = 0, iyz = 0;  ///< stiffness-weighted, about the centroid [N m]
  double enclosed_area_m2 = 0;
};

SectionProperties properties(const std::vector<PanelGeometry>& panels);

/// Running loads of every panel for the given root loads: axial flow from
/// axial force and unsymmetric bending about the stiffness-weighted
/// centroid; shear flow of the single closed cell, open part from the rate
/// of the axial flow that the shear forces imply, and the constant that
/// balances the torsion about the x axis (statically determinate).
std::vector<PanelLoads> panel_loads(const std::vector<PanelGeometry>& panels, const InternalLoads& loads);

/// The six resultants of given panel loads (for equilibrium checks).
InternalLoads resultants(const std::vector<PanelGeometry>& panels, const std::vector<PanelLoads>& loads);

}  // namespace flexmdo::domain
