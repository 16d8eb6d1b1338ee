#pragma once
// Internal to the condensation core: the spec's outline as the section
// sizer's (one geometry for sizing, shell model and beam), and the checks
// both implementations apply to their condensed matrices.
#include "flexmdo/condensation/condense.hpp"
#include "flexmdo/section/section_analysis.hpp"
#include "flexmdo/section/section_sizing.hpp"

namespace flexmdo::condensation {

inline section::FuselageOutline outline_of(const ShellModelSpec& s) {
  section::FuselageOutline o;
  o.length_m = s.length_m;
  o.panel_count = s.panel_count;
  o.profile_station_m = s.profile_station_m;
  o.half_width_m = s.half_width_m;
  o.half_height_m = s.half_height_m;
  return o;
}

/// Symmetrises k and m into out and runs the checks every result must pass
/// (symmetry, positive definite with the root held, real non-negative
/// frequencies); throws std::runtime_error naming what failed.
void finish_checks(CondensedMatrices& out, const Eigen::MatrixXd& k, const Eigen::MatrixXd& m);

}  // namespace flexmdo::condensation
