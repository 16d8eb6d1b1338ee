#pragma once
// The aircraft as the loads discipline sees it: 7 beams of lumped-mass
// sections joined by springs, quasi-steady aerodynamic strips, a flight
// condition, a gust definition and analysis options. Plain data, SI units.
//
// Axes (docs/loads.md): aircraft body axes at O_f, the junction of the fore
// and aft fuselage beams: x aft, y starboard, z up. Fuselage beams report in
// body axes; lifting surfaces in their beam axes (span, chord aft, normal).
#include "flexmdo/domain/structural.hpp"
#include "flexmdo/loads/stick_model.hpp"

#include <Eigen/Dense>

#include <optional>
#include <string>
#include <vector>

namespace flexmdo::loads {

enum class BeamRole {
  ForeFuselage,
  AftFuselage,
  LeftWing,
  RightWing,
  LeftHorizontalTail,
  RightHorizontalTail,
  VerticalTail
};

const char* to_string(BeamRole role);
bool is_fuselage(BeamRole role);
/// Parses "fore_fuselage", "aft_fuselage", "left_wing", ...; nullopt if unknown.
std::optional<BeamRole> beam_role_from_string(const std::string& text);

/// One lumped-mass section. Fuselage beams use ei_y, ei_z and gj; lifting
/// surfaces use ei_normal and gj. Offsets and inertias in beam axes.
struct Section {
  double station_m = 0;          ///< along the beam from its root, >= 0, increasing
  double mass_kg = 0;            ///< > 0
  double cg_offset_y_m = 0;      ///< c.g. from the reference axis: fuselage body y; surface chordwise (aft +)
  double cg_offset_z_m = 0;      ///< fuselage body z; surface normal
  double inertia_xx_kg_m2 = 0;   ///< about the reference axis (torsion), > 0
  double inertia_yy_kg_m2 = 0;   ///< about the c.g., beam axis 2 (turns with every rotation of the node)
  double inertia_zz_kg_m2 = 0;   ///< about the c.g., beam axis 3 (turns with every rotation of the node)
  double ei_y_N_m2 = 0;          ///< fuselage: bending in the x-z plane (about y)
  double ei_z_N_m2 = 0;          ///< fuselage: bending in the x-y plane (about z)
  double ei_normal_N_m2 = 0;     ///< surface: bending normal to the surface
  double gj_N_m2 = 0;            ///< torsion, > 0
};

/// Quasi-steady strip on a lifting surface.
struct Strip {
  double span_station_m = 0;     ///< strip centre along the beam
  double span_width_m = 0;       ///< > 0
  double chord_m = 0;            ///< > 0
  double lift_slope_per_rad = 0; ///< > 0
  double cl0 = 0;
  double cm0 = 0;                ///< about the quarter chord
  double cd0 = 0;                ///< >= 0
  double ref_axis_chord_fraction = 0.4;  ///< reference axis from the leading edge, [0, 1]
  double control_effectiveness = 0;      ///< d(alpha)/d(control) of the strip's control surface
};

struct Beam {
  std::string name;
  BeamRole role = BeamRole::AftFuselage;
  Eigen::Vector3d attach_m = Eigen::Vector3d::Zero();  ///< root point, body axes
  double sweep_rad = 0;          ///< surfaces: reference-axis sweep, aft positive (straight axis only)
  double dihedral_rad = 0;       ///< surfaces: dihedral, up positive (straight axis only)
  /// Lifting surfaces: the reference axis as a polyline, root first, body
  /// axes [m] (kinks in sweep and dihedral exact). Empty: a straight axis
  /// from attach_m along sweep_rad and dihedral_rad. When given, the first
  /// point is attach_m, sweep and dihedral are 0, section and strip stations
  /// are arc lengths along it and every inner point is a section's station.
  std::vector<Eigen::Vector3d> reference_axis_m;
  /// With a Nastran structure (Aircraft::stick): the beam's chain of GRID
  /// ids, root first, consecutive ones joined by a CBAR or CBEAM. Its
  /// sections are then only stations (the arc lengths along the GRIDs, which
  /// are also its reference_axis_m); mass and stiffness are the deck's.
  std::vector<int> grids;
  /// A rigid component (case-file beams): no elastic DOF of its own; its
  /// nodes move with its parent (the frame for a fuselage), its masses and
  /// strips ride on that motion, and its loads are by force summation.
  /// (A deck says it with RBE2s: a cut its chain's rigid link joins is the same.)
  bool rigid = false;
  /// With a Nastran structure and the vortex lattice: the CAERO1s whose
  /// boxes are this surface's planform (instead of its strips'); the strips
  /// still give each box its incidence, cl0 and control (the strip nearest
  /// the box's span station).
  std::vector<int> caero;
  double incidence_rad = 0;      ///< surfaces: root incidence to the body x axis
  double downwash_gradient = 0;  ///< horizontal tails: d(epsilon)/d(alpha) of the wing, [0, 1)
  std::vector<Section> sections; ///< >= 2, the first at the root (station 0)
  std::vector<Strip> strips;     ///< lifting surfaces only
};

struct FlightCondition {
  double true_airspeed_m_per_s = 0;  ///< > 0
  double altitude_m = 0;             ///< [-500, 20000]
  double air_density_kg_per_m3 = 0;  ///< 0: ISA at altitude
  double thrust_line_z_m = 0;        ///< thrust line height above O_f
};

struct GustDefinition {
  std::vector<double> gradients_m = {9, 30, 60, 107};  ///< gust gradients H, CS-25: [9, 107]
  bool up_and_down = true;
  double design_velocity_eas_m_per_s = 0;  ///< > 0: this U_ds for every H; 0: CS-25 U_ref(h) Fg (H/107)^(1/6)
  double max_landing_mass_kg = 0;          ///< for Fg (CS-25 only)
  double max_takeoff_mass_kg = 0;
  double max_zero_fuel_mass_kg = 0;
  double max_operating_altitude_m = 0;
  double duration_s = 0;                   ///< > 0: one gust of this duration (H = V t / 2), as in the paper
};

/// Rigid-body degrees of freedom the model carries (constant forward speed).
struct RigidDofs {
  bool lateral = true;  ///< side velocity
  bool plunge = true;   ///< vertical velocity
  bool roll = true;
  bool pitch = true;
  bool yaw = true;
};

enum class ControlLaw { None, Lqr };

/// How the gust responses are integrated: SUNDIALS CVODE (BDF, the
/// tolerances below; the reference), or the exact discretisation of the
/// linear time-invariant system over each output step (e^{A h}, the gust
/// held as a cubic within the step; docs/loads.md, "Integrators").
enum class Integrator { Cvode, Discrete };

struct LoadsOptions {
  double time_span_s = 10.0;             ///< (0, 600]
  double output_rate_hz = 200.0;         ///< (0, 1e5]
  double structural_damping_ratio = 0.02;  ///< [0, 1)
  double cvode_relative_tolerance = 1e-6;  ///< (0, 1e-2]
  double cvode_absolute_tolerance = 1e-9;  ///< > 0
  Integrator integrator = Integrator::Discrete;  ///< cvode: the reference (docs/loads.md, "Integrators")
  ControlLaw control_law = ControlLaw::Lqr;
  double lqr_state_weight = 1.0;         ///< > 0, on rigid-body states
  double lqr_control_weight = 1.0;       ///< > 0, on control inputs [1/rad^2]
  bool include_elastic = true;           ///< false: rigid aircraft
  RigidDofs rigid_dofs;
  bool force_summation_check = false;    ///< also recover loads by force summation
  bool penetration_delay = true;         ///< each strip meets the gust at (x - x_first) / V
  /// Elastic modes in the dynamic model: > 0 the lowest this many; 0 every
  /// mode up to mode_cutoff_frequency_hz (the default).
  int elastic_mode_count = 0;
  double mode_cutoff_frequency_hz = 50.0;  ///< (0, 1e12]; used when elastic_mode_count = 0
  /// A closed-loop eigenvalue with real part <= this counts as stable; one
  /// within +-this of zero (a free aircraft's heading, say) is neutral [1/s], [0, 1e-2].
  double stability_tolerance_per_s = 1e-6;
  bool fixed_control_loads = false;      ///< also run every gust with the controls held at trim
};

enum class AeroMethod { Strip, VortexLattice };
const char* to_string(AeroMethod method);

/// How the aerodynamic forces are computed (docs/loads.md, "Aerodynamics").
struct AerodynamicsOptions {
  AeroMethod method = AeroMethod::Strip;  ///< strips (the paper's), or a vortex lattice over every surface
  int chordwise_panels = 4;               ///< vortex lattice: panels along each strip's chord, [1, 50]
  int spanwise_panels_per_strip = 1;      ///< vortex lattice: panels across each strip's width, [1, 20]
  /// Vortex lattice: wings and horizontal tails continued across the
  /// fuselage to the plane of symmetry (their first strip's chord, moving
  /// with their root), so the lift is not lost at a gap.
  bool carry_through = true;
  /// Strips: the lift lags a change of angle of attack (Wagner, R.T. Jones's
  /// two exponentials, as 2 augmented states per strip) and a gust (Kussner,
  /// Sears-Sparks, in closed form on each strip's gust); false: quasi-steady.
  bool unsteady = false;
};

/// A user-named cut where loads are reported (histories, envelope,
/// correlated loads), like the monitoring stations of other loads codes.
struct MonitoringStation {
  std::string name;                      ///< unique, [A-Za-z0-9_-]+
  std::string beam;                      ///< the beam's name
  double station_m = 0;                  ///< along the beam from its root, [0, beam length)
  bool body_axes = false;                ///< report in body axes instead of the beam's own axes
};

// The aft fuselage's DOF labels and matrices are the shared domain's.
using domain::DofKind;
using domain::DofLabel;
/// Stiffness and mass of the aft fuselage from elsewhere (condensation),
/// replacing the beam's own springs and section masses (stations >= 1; the
/// root section at O_f stays). Root held; one label per row. It must cover,
/// at every station 1 .. n-1, TranslationY, TranslationZ, RotationX,
/// RotationY and RotationZ; the mass includes non-structural masses.
using MatrixOverride = domain::StructuralMatrices;

/// The structure as a Nastran stick model (bulk data) instead of the beams'
/// sections: its elements, masses and rigid links, free-free; the beams
/// are chains of its GRIDs that carry the strips and report the loads.
/// Basic coordinates are the body axes (x aft, y starboard, z up).
struct StickStructure {
  StickModel model;
  /// Held to the body frame in its 6 DOFs (the elastic DOFs are relative to
  /// it): the GRID at O_f, where the fore and aft fuselage chains start.
  int reference_grid = 0;
};

struct Aircraft {
  std::string name;
  std::vector<Beam> beams;
  FlightCondition flight;
  GustDefinition gust;
  LoadsOptions options;
  AerodynamicsOptions aerodynamics;
  std::vector<MonitoringStation> monitoring_stations;
  std::optional<MatrixOverride> aft_fuselage_override;
  std::optional<StickStructure> stick;  ///< the structure from bulk data (docs/loads.md#nastran-aircraft)
};

/// Checks every field; throws flexmdo::InvalidInput naming the beam, section
/// or strip, the field, its value and the allowed range.
void validate(const Aircraft& aircraft);
/// The stations of the aft fuselage beam, root (0) first; InvalidInput when
/// the aircraft has none.
std::vector<double> aft_fuselage_stations_m(const Aircraft& aircraft);

/// The length along a polyline reference axis to each of its points (0 first).
std::vector<double> polyline_stations_m(const std::vector<Eigen::Vector3d>& points);

/// Checks that the station's beam exists and the cut lies on it; `at` names it in the message.
void validate_monitoring_station(const std::vector<Beam>& beams, const MonitoringStation& m, const std::string& at);

/// Standard atmosphere density [kg/m^3] at geopotential altitude h in [-500, 20000] m.
double isa_density_kg_per_m3(double altitude_m);

/// The density the flight condition uses (given, or ISA).
double air_density(const FlightCondition& flight);

}  // namespace flexmdo::loads
