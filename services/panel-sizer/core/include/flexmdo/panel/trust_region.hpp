#pragma once
// A trust-region sequential linear programming method for three bounded
// variables and a handful of smooth inequality constraints (docs/panel.md,
// "The inner optimiser"): the stiffened panel's geometry (h, w1, w2) for
// minimum mass under its reserve factors. No DDS, no NLopt.
#include <array>
#include <functional>
#include <vector>

namespace flexmdo::panel {

using Vector3 = std::array<double, 3>;

/// A half-space n . d >= b.
struct HalfSpace {
  Vector3 n{};
  double b = 0;
};

/// Solves min g . d over lo <= d <= hi and every half-space. An optimum of
/// a linear programme in three variables lies at a vertex where three of
/// its planes meet; with the box there, each vertex has q = 0..3 of the
/// half-spaces' planes active and 3 - q of the box's faces. Those vertices
/// are enumerated for a growing set of the half-spaces (cutting planes:
/// each round adds the one the set's optimum violates most, until it
/// violates none). Returns true with the least vertex satisfying every
/// half-space (to 1e-12 of its scale); false when none does, with d the
/// vertex of least total violation, the step towards feasibility.
/// lo <= hi is required.
bool solve_box_lp(const Vector3& g, const std::vector<HalfSpace>& half_spaces, const Vector3& lo, const Vector3& hi,
                  Vector3& d);

struct TrustRegionOptions {
  double initial_radius = 0.1;   ///< of the box [0, 1]^3 (infinity norm)
  double max_radius = 0.5;
  double tolerance = 1e-3;       ///< a feasible step, or the radius, below this ends the search
  int max_evaluations = 100;     ///< constraint evaluations, the finite differences included
  double margin = 1e-7;          ///< each linearized constraint is asked to be at least this
  double penalty = 20;           ///< on the total violation in the merit function
  double difference_step = 1e-7; ///< forward differences of the constraints
};

struct TrustRegionResult {
  Vector3 u{};              ///< the lightest feasible point met, else the last
  bool feasible = false;    ///< every constraint >= 0 there (and every linear one)
  int evaluations = 0;
};

/// The problem, in variables u in [0, 1]^3:
/// - objective(u): smooth, cheap (its gradient is taken by differences);
/// - constraints(u, derivative, c): fills c (always the same count), each
///   to be >= 0; false where u is outside where they hold. `derivative` is
///   true for the difference points of the last point evaluated with false,
///   so that a constraint evaluated by a different formula far from its
///   limit (a bound instead of a search) is evaluated by the same one there;
/// - linear: half-spaces n . u >= b, kept exactly by every step.
struct TrustRegionProblem {
  std::function<double(const double* u)> objective;
  std::function<bool(const double* u, bool derivative, std::vector<double>& c)> constraints;
  std::vector<HalfSpace> linear;
};

/// From u0: at each point the constraints and their gradients (forward
/// differences, 3 more evaluations), then the step of least linearized
/// objective within the trust region [u - r, u + r] ∩ [0, 1]^3 that keeps
/// every linearized constraint that could reach 0 there at least `margin`
/// (solve_box_lp), accepted when it lowers the merit objective + penalty x
/// violation by at least a tenth of what the linear model predicted; the
/// radius doubles after a good full step and halves after a rejected one.
/// Each constraint's plane is moved by what its model over-predicted along
/// the last step (its curvature), scaled to the radius, so that steps along
/// a curved limit land on it. A vertex optimum (as many limits active as
/// variables free) is reached at the rate of Newton's method; where fewer
/// are active the steps creep along the curve (docs/panel.md).
/// Not reentrant: the problem's functions must not call it (its work
/// vectors are kept per thread).
TrustRegionResult minimise_trust_region(const TrustRegionProblem& problem, const Vector3& u0,
                                        const TrustRegionOptions& options = {});

}  // namespace flexmdo::panel
