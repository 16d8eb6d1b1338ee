#pragma once
// The loads analysis: natural modes, trim (zero order), first-order state
// space about trim with a closed-loop gain, discrete-gust responses
// integrated with CVODE, internal loads and their envelopes.
#include "flexmdo/loads/lqr.hpp"
#include "flexmdo/loads/structure.hpp"

#include <Eigen/Dense>

#include <complex>
#include <optional>
#include <string>
#include <vector>

namespace flexmdo::loads {

struct Mode {
  double frequency_hz = 0;
  std::string description;   ///< e.g. "wing bending (symmetric)"
  Eigen::VectorXd shape;     ///< over the model DOFs, mass-normalized
};

/// Elastic modes with the body frame held (the aircraft clamped at O_f).
std::vector<Mode> clamped_modes(const LinearModel& model);
/// Modes of the free aircraft in vacuo (rigid-body modes at ~0 Hz first).
std::vector<Mode> free_modes(const LinearModel& model);

struct TrimResult {
  double angle_of_attack_rad = 0;   ///< body pitch attitude in level flight
  double elevator_rad = 0;
  double thrust_N = 0;
  Eigen::VectorXd q;                ///< static state over the model DOFs
  Eigen::Vector4d controls = Eigen::Vector4d::Zero();
  double lift_N = 0;                ///< vertical aerodynamic force
  Eigen::VectorXd normal_forces_N;  ///< each strip's (or lattice panel's) normal force
  double weight_N = 0;
  double residual_norm = 0;         ///< max |residual| / max |applied force| over the solved equations
  std::vector<LoadVector> loads;    ///< static internal loads per station (spring forces)
};

/// Trims for steady level flight: solves lift = weight, zero pitching moment,
/// thrust = drag and the static elastic deformation together (the strip
/// model is linear in them, so the zero-order equations are solved exactly).
TrimResult trim(const LinearModel& model);

/// First-order model about trim, x' = A x + B_u u + B_g w_g(t), with the
/// closed loop A_cl = A - B_u G.
struct StateSpace {
  Eigen::MatrixXd a, a_closed, b_control, b_gust, gain;
  Eigen::MatrixXd load_output;      ///< internal-load increments from x (6 per station)
  Eigen::MatrixXd coordinates;      ///< q = coordinates * xi (xi: rigid + modal)
  std::vector<std::string> state_labels;
  int displacement_states = 0;      ///< x = [displacements; velocities of xi]
  std::vector<int> displacement_coordinates;  ///< index in xi of each displacement state
  int plunge_velocity_state = -1;   ///< index in x of the plunge velocity, -1 if absent
  std::vector<double> strip_delays_s;
  CareResult care;
  bool lqr = false;
  /// Load factor increment at the aircraft's c.g. from the accelerations of
  /// the coordinates xi: n_z - 1 = nz_acceleration xi'' (vertical c.g.
  /// acceleration over g; +: up). xi'' is the velocity part of x'.
  Eigen::RowVectorXd nz_acceleration;
  int pitch_state = -1;             ///< index in x of the pitch attitude, -1 if absent
  int pitch_rate_state = -1;        ///< index in x of the pitch rate, -1 if absent
  int retained_modes = 0;           ///< elastic modes in the model
  double highest_retained_hz = 0;   ///< frequency of the highest of them
  std::string mode_selection;       ///< how they were chosen, e.g. "every mode up to 50 Hz (30 modes)"
  std::string aerodynamics = "strip";  ///< the aerodynamic method that built the matrices
  /// Unsteady strips: x = [displacements; velocities; Wagner lags 1; Wagner lags 2].
  bool unsteady = false;
  int lag_state_begin = -1;         ///< index in x of the first lag state
  Eigen::MatrixXd lag_alpha_state;  ///< elements x states: each element's quasi-steady angle change
  Eigen::MatrixXd lag_alpha_control;  ///< elements x controls
  /// Elements x 2: the Kussner exponentials' rates [1/s]; the gust inputs
  /// are then the Kussner-filtered gust (empty: the gust itself).
  Eigen::MatrixXd kussner_rates_per_s;
};

/// An indicial-function exponential: 1 - sum amplitude exp(-rate s), s in semichords travelled.
struct IndicialTerm {
  double amplitude = 0;
  double rate = 0;
};
/// Wagner function, R.T. Jones: phi(s) = 1 - 0.165 e^(-0.0455 s) - 0.335 e^(-0.3 s).
inline constexpr IndicialTerm kWagner[2] = {{0.165, 0.0455}, {0.335, 0.3}};
/// Kussner function, Sears and Sparks: psi(s) = 1 - 0.5 e^(-0.13 s) - 0.5 e^(-s).
inline constexpr IndicialTerm kKussner[2] = {{0.5, 0.13}, {0.5, 1.0}};

/// The 1-cos gust of amplitude U and gradient H seen through the Kussner
/// function, at time t after the element meets it (exact: the two first-order
/// lags of psi integrated in closed form). rate_k = b_k 2V/c [1/s].
double kussner_one_minus_cos(double amplitude_m_per_s, double gradient_m, double airspeed_m_per_s, double t_s,
                             double rate1_per_s, double rate2_per_s);

/// `free` (optional): the model's free modes when already computed; used when
/// every rigid-body DOF is active (they are then the same eigenproblem).
StateSpace state_space(const LinearModel& model, const TrimResult& trim,
                       const std::vector<Mode>* free = nullptr);

struct Stability {
  bool stable = false;
  double max_real_part_per_s = 0;   ///< largest real part apart from the neutral eigenvalues
  double tolerance_per_s = 0;       ///< options.stability_tolerance_per_s
  int neutral_count = 0;            ///< eigenvalues within the tolerance of zero (heading, ...)
  std::vector<std::complex<double>> eigenvalues;   ///< closed loop
  std::vector<std::complex<double>> open_loop;
  std::string message;
};

/// Closed-loop verdict: stable when no eigenvalue has a real part above
/// tolerance_per_s; eigenvalues within the tolerance of the origin are
/// neutral (a free aircraft's heading) and reported apart.
Stability stability(const StateSpace& ss, double tolerance_per_s = 1e-6);

struct GustCase {
  double gradient_m = 0;
  double sign = 1;                  ///< +1 up, -1 down
  double amplitude_tas_m_per_s = 0; ///< U_ds, true airspeed
};

/// The gust cases of the definition: gradients (or the duration), both signs when asked.
std::vector<GustCase> gust_cases(const Aircraft& aircraft);

struct CvodeStats {
  long steps = 0, rhs_evaluations = 0, jacobian_evaluations = 0, error_test_failures = 0,
       nonlinear_iterations = 0;
  double last_step_s = 0;
  /// Not integrated: the exact negative of the opposite-sign gust's response
  /// (the response is linear from the trimmed state), so every count is 0.
  bool mirrored = false;
};

struct Response {
  std::vector<double> time_s;
  Eigen::MatrixXd states;           ///< states x times
  CvodeStats stats;
};

struct IntegrationOptions {
  double time_span_s = 10;
  double output_rate_hz = 200;
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-9;
  /// Per-state absolute tolerances for CVODE (empty: absolute_tolerance for
  /// every state). analyze() sets them to relative_tolerance x the state's
  /// largest |value| in the discrete solution, within [1e-6, 1] x
  /// absolute_tolerance, so a stiff mode's small states are not left
  /// uncontrolled.
  Eigen::VectorXd absolute_tolerances;
  bool closed_loop = true;
  Integrator integrator = Integrator::Cvode;
};

/// Integrates the gust response with SUNDIALS CVODE (BDF, dense direct solver,
/// exact Jacobian), from the trimmed state.
Response integrate_gust(const StateSpace& ss, const GustCase& gust, double airspeed_m_per_s,
                        const IntegrationOptions& options);

/// The same response by a fixed-step classical Runge-Kutta 4 (the reference
/// for CVODE's convergence test).
Response integrate_gust_rk4(const StateSpace& ss, const GustCase& gust, double airspeed_m_per_s,
                            const IntegrationOptions& options, double step_s);

/// The linear time-invariant system x' = A x + B w(t) discretised exactly
/// over one output step h: x(t + h) = phi x(t) + sum_i H_i w(t + i h / 3),
/// the gust inputs w held within the step as the cubic through those four
/// points (error about 5e-4 (Omega h)^4 of the gust's amplitude, Omega its
/// angular frequency). phi = e^{A h}; the holds from one matrix exponential.
struct DiscreteSystem {
  double step_s = 0;
  Eigen::MatrixXd phi;
  /// [H_0 H_1 H_2 H_3] (n x 4 inputs): one product with the stacked inputs
  /// of every step gives the whole forcing of a gust.
  Eigen::MatrixXd holds;
};
DiscreteSystem discretise(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double step_s);

/// CVODE's absolute tolerance per state for one gust: relative_tolerance x
/// the state's largest |value| in the discrete solution (`system` as in
/// integrate_gust_discrete), within [1e-6, 1] x absolute_tolerance. With
/// every mode kept, a stiff mode's states lie far below the scalar
/// absolute_tolerance, which then controlled nothing of them.
Eigen::VectorXd cvode_absolute_tolerances(const StateSpace& ss, const GustCase& gust, double airspeed_m_per_s,
                                          const IntegrationOptions& options, const DiscreteSystem* system = nullptr);

/// The gust response by a DiscreteSystem of the state space over the output
/// step (computed once and given, or made here when `system` is null).
Response integrate_gust_discrete(const StateSpace& ss, const GustCase& gust, double airspeed_m_per_s,
                                 const IntegrationOptions& options, const DiscreteSystem* system = nullptr);

/// Strip gust velocities at time t (penetration delays applied).
Eigen::VectorXd gust_inputs(const StateSpace& ss, const GustCase& gust, double airspeed_m_per_s, double t);
/// The same written into w (one entry per strip), without allocating.
void gust_inputs_into(const StateSpace& ss, const GustCase& gust, double airspeed_m_per_s, double t,
                      Eigen::Ref<Eigen::VectorXd> w);

struct EnvelopePoint {
  int quantity = 0;                 ///< a domain::LoadComponent (Fx Fy Fz Mx My Mz)
  bool maximum = true;
  double value = 0;
  LoadVector correlated = LoadVector::Zero();
  int gust = -1;                    ///< index into the gust cases
  double time_s = 0;
  bool after_gust = false;          ///< reached after the gust has left the aircraft (the free response)
  double load_factor = 1;           ///< n_z at the c.g. at that instant
  double elevator_rad = 0;          ///< elevator deflection at that instant (trim + control law)
};

struct StationEnvelope {
  std::vector<EnvelopePoint> points;  ///< max and min of each of the 6 quantities
};

/// Rigid-body motion of the aircraft in one gust.
struct GustMotion {
  Eigen::MatrixXd history;          ///< times x kMotionCount
  double load_factor_max = 1, load_factor_min = 1;   ///< n_z at the c.g., total (1 g + increment)
  double load_factor_max_time_s = 0, load_factor_min_time_s = 0;
  double elevator_max_rad = 0, elevator_min_rad = 0;  ///< total deflection (trim + control law)
};
/// Columns of GustMotion::history.
enum MotionIndex { kLoadFactor = 0, kPlungeVelocity = 1, kPitch = 2, kPitchRate = 3, kElevatorDeflection = 4 };
inline constexpr int kMotionCount = 5;
inline constexpr const char* kMotionNames[kMotionCount] = {"load_factor", "plunge_velocity_m_per_s", "pitch_rad",
                                                           "pitch_rate_rad_per_s", "elevator_rad"};

/// Loads at a monitoring station: static, envelope, and per gust the
/// dynamic increments (times x 6), in the station's reporting axes.
struct MonitoringResult {
  MonitoringStation station;
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< columns: the reporting axes in body axes
  LoadVector static_loads = LoadVector::Zero();
  StationEnvelope envelope;
  std::vector<Eigen::MatrixXd> histories;
};

/// The envelopes of one control configuration over the gust sweep.
struct SweepEnvelope {
  std::vector<StationEnvelope> stations;   ///< per model station, static + dynamic
  std::vector<GustMotion> motions;         ///< per gust
};

struct AnalysisResult {
  TrimResult trim;
  std::vector<Mode> free_modes;
  std::vector<GustCase> gusts;
  std::vector<StationEnvelope> envelope;   ///< per station, static + dynamic
  std::vector<GustMotion> motions;         ///< per gust: n_z, rigid-body motion, elevator
  std::vector<MonitoringResult> monitoring;  ///< the case's monitoring stations
  /// With options.fixed_control_loads: the same sweep with the controls held at trim.
  std::optional<SweepEnvelope> fixed_controls;
  std::vector<CvodeStats> cvode;           ///< per gust
  StateSpace state_space;                  ///< the linear model the gusts ran on
  /// Dynamic increments at each beam's root station: per gust, times x 6.
  std::vector<std::vector<Eigen::MatrixXd>> root_histories;
  std::vector<double> time_s;
  Stability stability;
  double first_wing_bending_hz = 0;
  double first_fuselage_bending_hz = 0;
  double max_trim_equilibrium_error = 0;   ///< force summation vs spring forces, relative
  /// With options.force_summation_check: per beam, the largest difference of
  /// the dynamic root loads (stiff components) between the mode displacement
  /// method and force summation, relative to the beam's largest root load
  /// (or to 1e-3 of the largest of any beam, for a beam that carries less:
  /// a fin in a vertical gust).
  std::vector<double> force_summation_difference;
  double wall_time_s = 0;
  std::string aft_fuselage_source;         ///< "beam sections" or the override's source
  LinearModel::AeroSummary aero;
};

/// The whole analysis of one aircraft. Gust cases are independent: with
/// threads > 1 they are integrated in parallel.
AnalysisResult analyze(const Aircraft& aircraft, int threads = 1);

}  // namespace flexmdo::loads
