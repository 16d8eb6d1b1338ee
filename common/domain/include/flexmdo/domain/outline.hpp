#pragma once
// The aft fuselage outline: panel_count flat panels on an ellipse whose
// half-axes vary linearly between profile stations (measured aft from the
// aft fuselage root, the first at 0 and the last at length_m or beyond).
// One geometry for the section sizer, the shell model and the beam model.
#include "flexmdo/domain/thin_walled.hpp"

#include <utility>
#include <vector>

namespace flexmdo::domain {

struct FuselageOutline {
  double length_m = 0;  ///< Lf
  int panel_count = 12;
  std::vector<double> profile_station_m, half_width_m, half_height_m;
};

/// InvalidInput naming sections.outline, the field, value and allowed range.
void validate(const FuselageOutline& outline);
/// Half-width and half-height at a station (linear interpolation, constant beyond the ends).
std::pair<double, double> half_axes_at(const FuselageOutline& outline, double station_m);
/// The panels at a station with the given axial stiffnesses (one per panel).
std::vector<PanelGeometry> panels_at(const FuselageOutline& outline, double station_m,
                                     const std::vector<double>& axial_stiffness_N_per_m);

}  // namespace flexmdo::domain
