#pragma once
// Internal to the condensation core: the checks both implementations apply
// to their condensed matrices.
#include "flexmdo/condensation/condense.hpp"
#include "flexmdo/domain/outline.hpp"

namespace flexmdo::condensation {

/// Symmetrises k and m into out and runs the checks every result must pass
/// (symmetry, positive definite with the root held, real non-negative
/// frequencies); throws std::runtime_error naming what failed.
void finish_checks(CondensedMatrices& out, const Eigen::MatrixXd& k, const Eigen::MatrixXd& m);

}  // namespace flexmdo::condensation
