#pragma once
// The alternate condensation (flexmdo-condensation-beam): the same input
// and output as condense_shell, computed from thin-walled beam theory
// instead of a shell model: section properties from the equivalent panels,
// Timoshenko beam elements between stations, lumped masses, and the same
// static condensation to the retained master DOFs (docs/condensation.md).
#include "flexmdo/condensation/condense.hpp"

namespace flexmdo::condensation {

/// Beam properties of a thin-walled single-cell section of flat panels.
struct BeamSection {
  double ea_N = 0;
  double ei_y_N_m2 = 0, ei_z_N_m2 = 0, ei_yz_N_m2 = 0;  ///< about the stiffness-weighted centroid
  double gj_N_m2 = 0;                                   ///< Bredt: 4 A^2 / sum(l / Gt)
  double ga_y_N = 0, ga_z_N = 0;                        ///< effective shear stiffness from the shear flow's energy
  double mass_per_length_kg_per_m = 0;
  double inertia_x_kg_m = 0, inertia_y_kg_m = 0, inertia_z_kg_m = 0;  ///< mass moments per length about the axis
  double centroid_y_m = 0, centroid_z_m = 0;
};

/// The section at a station: panel p has width of the polygon's side and
/// the axial stiffness 1/a11 and shear stiffness 1/a66 of its A matrix.
BeamSection beam_section(const ShellModelSpec& spec, const SectionProperties& properties, double station_m);

/// Timoshenko beam elements (nodes at the master stations, the section
/// boundaries and every max_element_length_m), root master held, condensed
/// to the retained master DOFs. Same labels and checks as condense_shell.
CondensedMatrices condense_beam(const ShellModelSpec& spec);

}  // namespace flexmdo::condensation
