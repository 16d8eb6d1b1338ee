#pragma once
// The linear aircraft model: lumped-mass / spring beams in body axes with
// rigid-body DOFs, quasi-steady strip aerodynamics, gravity and thrust, and
// the recovery of internal loads. Built once per aircraft (immutable).
//
// Generalized coordinates q: 5 rigid-body DOFs of the body frame at O_f
// (lateral and vertical translation, roll, pitch, yaw; small, inertial) and
// the elastic DOFs of the beams relative to that frame: fuselage nodes
// u_y, u_z, torsion; lifting-surface nodes bending normal to the surface and
// torsion. Bending slopes are statically condensed wherever they carry no
// mass and no load (exact); they stay where a surface is attached.
//
// Equations: M q'' + (C - C_a) q' + (K - K_a) q = Q0 + B_c u + B_g w_g(t).
#include "flexmdo/domain/loads.hpp"
#include "flexmdo/loads/model.hpp"

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace flexmdo::loads {

enum class DofType { RigidLateral, RigidPlunge, RigidRoll, RigidPitch, RigidYaw, Translation, Slope, Torsion };

struct DofInfo {
  DofType type = DofType::Translation;
  int beam = -1;               ///< -1 for rigid DOFs
  int node = -1;               ///< node index within the beam
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();  ///< translation direction or rotation axis, body axes
  std::string label;           ///< e.g. "aft_fuselage/3/u_z"
};

/// Where internal loads are reported: a cut just outboard of a node.
struct LoadStation {
  int beam = 0;
  int node = 0;
  double station_m = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  /// Reporting axes (columns x, y, z): body axes for fuselage beams, beam axes
  /// (span, chord aft, normal) for lifting surfaces.
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  /// No spring crosses the cut (a rigid component, a rigid link): its loads,
  /// all six, are by force summation of what acts outboard, static and dynamic.
  bool by_force_summation = false;
};

/// Components of one internal load, in the station's reporting axes, in
/// the canonical order of flexmdo/domain/loads.hpp (Fx Fy Fz Mx My Mz).
using domain::LoadVector;

/// Controls u: elevator, aileron (right trailing edge down +), rudder [rad], thrust change [N].
inline constexpr int kControlCount = 4;
enum ControlIndex { kElevator = 0, kAileron = 1, kRudder = 2, kThrust = 3 };

/// One aerodynamic element: a strip, or a panel of the vortex lattice. Its
/// normal force is N = q (Q alpha)_i over all elements together
/// (LinearModel::aero_influence()), with alpha the effective angle below.
struct StripData {
  int beam = 0;
  int strip = 0;                  ///< the strip of the beam it comes from
  bool carry_through = false;     ///< a lattice panel continuing the surface across the fuselage
  double dynamic_pressure_Pa = 0;
  double area_m2 = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d ac_point_m = Eigen::Vector3d::Zero();   ///< where the normal force acts
  double penetration_delay_s = 0;
  /// Effective angle at q = 0, u = 0 [rad]: incidence + cl0 / a (the zero-lift
  /// angle), minus the tail's static downwash for strips.
  double alpha0_rad = 0;
  Eigen::RowVectorXd alpha_q;     ///< d(alpha)/dq
  Eigen::RowVectorXd alpha_qdot;  ///< d(alpha)/dq' [s]
  Eigen::Matrix<double, 1, kControlCount> alpha_u;
  double alpha_gust_per_m_per_s = 0;  ///< d(alpha)/d(w_gust)
  double lift_slope = 0;          ///< the strip's a [1/rad] (0 for a lattice panel: the lattice sets it)
  double chord_m = 0;             ///< the strip's chord (a panel: its strip's)
  Eigen::MatrixXd force_map;      ///< 3 x n: dQ/dF for a force at the a.c. point (J^T)
};

class LinearModel {
 public:
  /// Builds the model. Throws InvalidInput for an inconsistent aircraft
  /// (a surface with no fuselage to attach to, a singular mass matrix...).
  /// With threads > 1 the projections on the kept DOFs run on two threads
  /// (the same matrices, bit for bit: each product is computed whole by one).
  explicit LinearModel(const Aircraft& aircraft, int threads = 1);

  int size() const { return static_cast<int>(dofs_.size()); }
  const std::vector<DofInfo>& dofs() const { return dofs_; }
  /// Indices of the rigid-body DOFs (0..4) and of the elastic ones.
  static constexpr int kRigidCount = 5;

  const Eigen::MatrixXd& mass() const { return m_; }
  const Eigen::MatrixXd& stiffness() const { return k_; }
  const Eigen::MatrixXd& aero_stiffness() const { return ka_; }
  const Eigen::MatrixXd& aero_damping() const { return ca_; }
  const Eigen::VectorXd& constant_force() const { return q0_; }   ///< aero at q = 0, gravity
  const Eigen::MatrixXd& control_force() const { return bu_; }    ///< n x 4
  const Eigen::MatrixXd& gust_force() const { return bg_; }       ///< n x strips, per m/s of gust
  /// The aerodynamic elements: the strips, or the vortex lattice's panels.
  const std::vector<StripData>& strips() const { return strips_; }
  /// Q [m^2 per rad]: normal forces N = q Q alpha of all elements; diagonal
  /// (area x lift slope) for strips, the lattice's coupling otherwise.
  const Eigen::MatrixXd& aero_influence() const { return aero_q_; }
  /// Normal force of every element [N] in a state q, q', controls u and
  /// element gust velocities w; `alpha_offset` [rad], when given, is added
  /// to every element's angle (the unsteady lags' departure from quasi-steady).
  Eigen::VectorXd normal_forces_N(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::Vector4d& u,
                                  const Eigen::VectorXd& w, const Eigen::VectorXd* alpha_offset = nullptr) const;
  /// q Fn Q (n x elements): generalized force per rad of each element's angle.
  const Eigen::MatrixXd& circulatory_force() const { return circ_force_; }
  /// The strips' quasi-steady pitch-damping part of aero_damping() (not lagged).
  const Eigen::MatrixXd& pitch_damping() const { return pitch_damping_; }
  AeroMethod aero_method() const { return aircraft_.aerodynamics.method; }
  /// What the aerodynamic model amounts to, for reports.
  struct AeroSummary {
    int elements = 0;                  ///< strips, or lattice panels
    double tail_downwash_delay_s = 0;  ///< strips: the longest wing-to-tail convection delay
    double reference_area_m2 = 0;      ///< the wings' area (their strips; carry-through not counted)
    /// dC_L/d(attitude) of the rigid aircraft on the wings' area, tails and
    /// interference included [1/rad].
    double lift_slope_per_rad = 0;
  };
  AeroSummary aero_summary() const;
  double total_drag_N() const { return drag_N_; }
  double total_mass_kg() const { return mass_kg_; }
  double weight_N() const { return weight_N_; }

  /// Follower terms of the trim forces (lift rotating with roll, thrust with
  /// pitch and yaw), to add to the aero stiffness once trim forces are known.
  Eigen::MatrixXd follower_stiffness(const Eigen::VectorXd& q_trim, const Eigen::Vector4d& u_trim,
                                     double thrust_N) const;
  /// Generalized force of the trim thrust (along -x at the thrust line).
  Eigen::VectorXd thrust_force(double thrust_N) const;

  /// Kinematics (6 x size()) of the reference axis point of beam `beam` at
  /// `station_m` from its root: its translation (rows 0-2) and rotation
  /// (rows 3-5) in body axes per generalized coordinate, the rigid-body
  /// motion included; between nodes, linear. InvalidInput off the beam.
  Eigen::MatrixXd point_kinematics(int beam, double station_m) const;

  const std::vector<LoadStation>& stations() const { return stations_; }
  /// Internal loads of every station from q (6 rows per station, spring
  /// forces: stiffness x relative deformation). Rows of components that the
  /// beams carry no stiffness for (axial, in-plane) are zero.
  const Eigen::MatrixXd& load_recovery() const { return lr_; }
  /// Internal loads at every station by force summation of the external
  /// forces (aero, gravity) on everything outboard, for a static state q, u.
  std::vector<LoadVector> force_summation(const Eigen::VectorXd& q, const Eigen::Vector4d& u) const;
  /// The same in motion: external forces (aero with rates, controls and
  /// strip gust velocities w, gravity) minus inertial forces (M q'') on
  /// everything outboard. Only the stations listed (all when empty).
  /// `turned_normal_N`: the strips' normal forces that the roll angle turns
  /// (about the wind axis). Give the trimmed state's to sum the linear
  /// model's forces (its follower stiffness turns those only); null: each
  /// strip's own, which adds the second-order (dN x roll) term.
  std::vector<LoadVector> force_summation(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                                          const Eigen::VectorXd& qddot, const Eigen::Vector4d& u,
                                          const Eigen::VectorXd& w, const std::vector<int>& stations = {},
                                          const Eigen::VectorXd* alpha_offset = nullptr,
                                          const Eigen::VectorXd* turned_normal_N = nullptr) const;
  /// Which load components the spring forces carry (1) or not (0).
  static LoadVector stiff_components(bool fuselage);

  const Aircraft& aircraft() const { return aircraft_; }
  /// The aft fuselage's own springs and section masses in the override's
  /// label layout (stations 1 .. n-1 x TY, TZ, RX, RY, RZ), root held:
  /// what an override must look like. The sections' offsets and inertias
  /// are in it as they move with the elastic DOFs (every rotation).
  MatrixOverride aft_fuselage_matrices() const;
  /// "beam sections" (or "Nastran bulk data"), or the source of the override in use.
  std::string aft_fuselage_source() const;
  double airspeed_m_per_s() const { return v_; }
  /// The longest wing-to-tail convection delay of the tail's downwash [s].
  double tail_downwash_delay_s() const { return tail_downwash_delay_s_; }
  double density_kg_per_m3() const { return rho_; }

 private:
  // Construction in named stages over one workspace (structure.cpp).
  struct Assembly;
  void number_dofs(Assembly& workspace);
  // A Nastran structure instead (stick_structure.cpp).
  void stick_number_dofs(Assembly& workspace);
  void stick_node_kinematics(Assembly& workspace);
  void stick_stiffness(Assembly& workspace);
  void stick_mass(Assembly& workspace);
  /// Each GRID's DOFs turned to its mass's principal axes (basis: full ->
  /// turned), so a rotation without inertia is a DOF of its own to condense.
  void stick_mass_axes(const Assembly& workspace, Eigen::MatrixXd& basis, std::vector<DofInfo>& info) const;
  void attach_surfaces(Assembly& workspace);
  void build_node_kinematics(Assembly& workspace);
  void check_override(Assembly& workspace);
  void assemble_stiffness(Assembly& workspace);
  void assemble_mass(Assembly& workspace);
  /// `axes`: columns d (along the axis), e2 (chordwise), e3 (normal); t the torsion axis.
  void add_section_mass(Assembly& workspace, int beam, std::size_t node, const Eigen::Matrix3d& axes,
                        const Eigen::Vector3d& torsion_axis, double share);
  void build_aero_elements(Assembly& workspace);
  void build_aero_influence(Assembly& workspace);
  void assemble_aero_forces(Assembly& workspace);
  void build_aft_fuselage_matrices(Assembly& workspace);
  void add_override_mass(Assembly& workspace);
  /// A Nastran structure's aft chain: its own matrices in the label layout,
  /// and an override's springs and the forces they put on each GRID.
  void stick_aft_fuselage(Assembly& workspace, Eigen::MatrixXd& spring_forces);
  void build_outboard_sets(Assembly& workspace);
  void condense_massless_slopes(Assembly& workspace, int threads);

  Aircraft aircraft_;
  double v_ = 0, rho_ = 0, drag_N_ = 0, mass_kg_ = 0, weight_N_ = 0;
  double tail_downwash_delay_s_ = 0;
  std::vector<DofInfo> dofs_;
  Eigen::MatrixXd m_, k_, ka_, ca_, bu_, bg_, lr_, aero_q_, circ_force_, pitch_damping_;
  Eigen::VectorXd q0_;
  std::vector<StripData> strips_;
  std::vector<LoadStation> stations_;
  Eigen::MatrixXd thrust_map_;       // 3 x n
  Eigen::MatrixXd rigid_rotation_;   // 3 x n: rigid rotation vector
  // Force summation: constant external loads (gravity, drag, CM0) as a
  // force and a moment at a node; lift and inertia are added in motion.
  struct NodalApplication {
    int node = 0;           // global node id
    Eigen::Vector3d force0 = Eigen::Vector3d::Zero();
    Eigen::Vector3d moment0 = Eigen::Vector3d::Zero();
  };
  std::vector<NodalApplication> applications_;  // constant loads: gravity, drag, CM0
  struct StripLumping {             // an element's normal force, lumped to its two nodes
    int node[2] = {0, 0};
    double weight[2] = {0, 0};
    Eigen::Vector3d ac_offset = Eigen::Vector3d::Zero();
  };
  struct StripMoment {              // a strip's quasi-steady pitch damping moment
    int node[2] = {0, 0};
    double weight[2] = {0, 0};
    Eigen::Vector3d moment_axis = Eigen::Vector3d::Zero();
    Eigen::RowVectorXd pitch_rate;      // d(pitch rate)/dq'
    double pitch_damping = 0;           // moment per rad/s of pitch rate [N m s]
  };
  std::vector<StripMoment> strip_moments_;
  std::vector<StripLumping> strip_lumping_;
  struct Inertia {
    int node = 0;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // c.g. from the node
    Eigen::Matrix<double, 6, 6> body = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::MatrixXd kinematics;         // 6 x n at the c.g.
  };
  std::vector<Inertia> inertia_;
  Eigen::MatrixXd override_rows_, override_mass_;  // labelled DOFs' kinematics and mass
  std::vector<int> override_node_;
  std::vector<Eigen::Vector3d> override_axis_;
  std::vector<char> override_rotation_;
  std::vector<std::vector<char>> outboard_;  // per station: global node ids outboard
  std::vector<Eigen::Vector3d> node_position_;
  std::vector<Eigen::MatrixXd> node_kinematics_;  // per node: 6 x n, rigid part included
  std::vector<std::vector<int>> beam_nodes_;      // per beam: global node ids, root first
  MatrixOverride own_aft_;                   // the aft beam's own matrices, label layout
};

}  // namespace flexmdo::loads
