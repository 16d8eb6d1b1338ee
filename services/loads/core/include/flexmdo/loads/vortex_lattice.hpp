#pragma once
// A quasi-steady vortex lattice: horseshoe vortices on the quarter-chord
// lines of the panels, trailing legs parallel to the free stream (+x, body
// axes: x aft) to infinity, flow tangency at each panel's three-quarter-chord
// control point (Katz & Plotkin, Low-Speed Aerodynamics, 12.3; Bertin &
// Smith, Aerodynamics for Engineers, 7.3). The influence matrix is built
// and factorised once per lattice. Not yet wired into the loads model
// (docs/loads.md, "Vortex lattice").
#include <Eigen/Dense>

#include <vector>

namespace flexmdo::loads {

/// One panel: its bound vortex from `bound_a_m` to `bound_b_m` (left to
/// right seen from behind when `normal` points up, so that a positive
/// circulation lifts along `normal`), its control point and its area.
struct LatticePanel {
  Eigen::Vector3d bound_a_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d bound_b_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d control_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit
  double area_m2 = 0;
};

/// Panels of one lifting surface from its chordwise sections, ordered from
/// the left edge to the right edge seen from behind: each section a leading
/// edge point and a chord along +x; `chordwise` panels between leading and
/// trailing edge, one panel spanwise between neighbouring sections.
/// Throws InvalidInput for fewer than 2 sections, a chord <= 0 or
/// chordwise < 1.
std::vector<LatticePanel> surface_panels(const std::vector<Eigen::Vector3d>& leading_edge_m,
                                         const std::vector<double>& chord_m, int chordwise);
/// Equal divisions as fractions: 0, 1/n, ..., 1.
std::vector<double> equal_fractions(int n);

/// The same with the chordwise divisions given as fractions of the chord,
/// rising from 0 to 1 (CAERO1's LCHORD): panel i spans fractions[i] ..
/// fractions[i + 1]. InvalidInput for a list that does not rise from 0 to 1.
std::vector<LatticePanel> surface_panels(const std::vector<Eigen::Vector3d>& leading_edge_m,
                                         const std::vector<double>& chord_m, const std::vector<double>& chord_fractions);

/// Velocity induced at `point_m` by a horseshoe vortex of unit circulation
/// [m/s per m^2/s]: trailing leg from +infinity to a, bound segment a -> b,
/// trailing leg b -> +infinity (legs along +x). Zero on the filaments.
Eigen::Vector3d horseshoe_velocity(const Eigen::Vector3d& point_m, const Eigen::Vector3d& a_m,
                                   const Eigen::Vector3d& b_m);

class VortexLattice {
 public:
  /// Builds the normalwash influence matrix and factorises it. Throws
  /// InvalidInput when it is singular (coincident panels).
  explicit VortexLattice(std::vector<LatticePanel> panels);

  int size() const { return static_cast<int>(panels_.size()); }
  const std::vector<LatticePanel>& panels() const { return panels_; }
  /// Normal force on each panel per dynamic pressure for the angles of
  /// attack of every panel: N = q * normal_force_per_pressure() * alpha
  /// [m^2 per rad]. The strip model's counterpart is diag(area x lift slope).
  const Eigen::MatrixXd& normal_force_per_pressure() const { return force_; }
  /// Circulations [m^2/s] for the panels' angles of attack [rad] at airspeed V [m/s].
  Eigen::VectorXd circulation(const Eigen::VectorXd& alpha_rad, double airspeed_m_per_s) const;
  /// Velocity induced at a point by the circulations [m/s].
  Eigen::Vector3d induced_velocity(const Eigen::Vector3d& point_m, const Eigen::VectorXd& circulation) const;

 private:
  std::vector<LatticePanel> panels_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  Eigen::MatrixXd force_;
};

}  // namespace flexmdo::loads
