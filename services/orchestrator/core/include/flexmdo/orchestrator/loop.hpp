#pragma once
// The closed loop's arithmetic (no DDS): when a study has converged, whether
// a structure is stable, whether new aft fuselage matrices change the
// aircraft enough to call the loads again, and the aft fuselage mass the
// loads model gets (docs/orchestrator.md).
#include "flexmdo/domain/loads.hpp"

#include <Eigen/Dense>

#include <array>
#include <string>
#include <vector>

namespace flexmdo::orchestrator {

/// The study part of a case file (`study:`, docs/case-file.md).
struct StudyOptions {
  std::vector<std::string> concepts;     ///< runs of sections.concepts to study; empty: all
  int max_iterations = 6;                ///< outer iterations at most, [1, 50]
  double mass_tolerance = 0.01;          ///< relative change of the aft fuselage structural mass, (0, 1)
  double root_load_tolerance = 0.02;     ///< relative change of the design root loads, (0, 1)
  double layout_tolerance_m = 0.02;      ///< largest change of a section length [m], (0, 1]
  /// A section keeps the last iteration's pitch when that costs at most
  /// this much mass per length (relative), [0, 0.05].
  double layout_keep_tolerance = 0.02;
  /// The design loads along the aft fuselage moved less than this since the
  /// last iteration (section::load_table_change): the sections keep the last
  /// layout without a pitch search, their panels sized again, [0, 0.05]; 0:
  /// always search (docs/orchestrator.md, "A layout kept without a search").
  double layout_search_tolerance = 0.02;
  double loads_reuse_tolerance = 0.005;  ///< frequencies and static stiffness change below this: reuse the loads, [0, 1)
  /// Structure already inside the aft fuselage beam's section masses [kg],
  /// replaced by the condensed structure; [0, the beam's mass).
  double structural_mass_in_beam_kg = 0;
  int frequency_count = 4;               ///< frequencies compared for the loads reuse, [1, 20]
};

/// Throws InvalidInput naming the study.* key, its value and range.
void validate(const StudyOptions& options, const std::string& source);


/// What the convergence test compares from one iteration to the next.
struct IterationState {
  double structural_mass_kg = 0;          ///< the aft fuselage's sized sections and frames
  /// The aft fuselage design root loads the sections were sized for: the
  /// largest magnitude of each over the 1 g case and the gust envelope.
  domain::InternalLoads root_loads;
  std::vector<double> section_lengths_m;  ///< the layout, root first
};

struct ConvergenceCheck {
  double mass_change = 0;        ///< |m - m_prev| / m
  double root_load_change = 0;   ///< largest |L - L_prev| / max(|L|, 5 % of the largest of its group, forces or moments)
  double layout_change_m = 0;    ///< largest change of a section length; inf if the count changed
  bool layout_stable = false;
  bool converged = false;
  std::string summary;           ///< one line for the terminal and results.json
};

/// Compares two successive iterations against the tolerances.
ConvergenceCheck check_convergence(const IterationState& previous, const IterationState& current,
                                   const StudyOptions& options);

/// Whether the loop alternates between two designs: `current`'s design
/// (structural mass and layout, to study.mass_tolerance and
/// study.layout_tolerance_m) is that of two iterations before, but not the
/// last one's. A discrete choice at its boundary does that (one ply more or
/// less on a panel): each design is sized for the loads the other gives,
/// and the loop would alternate until its last iteration
/// (docs/orchestrator.md, "Two designs in turn").
bool designs_alternate(const IterationState& before_last, const IterationState& last, const IterationState& current,
                       const StudyOptions& options);

/// The stability of condensed matrices: K symmetric positive semi-definite
/// (a cantilever: definite), M symmetric positive definite.
struct MatrixCheck {
  bool stiffness_ok = false, mass_ok = false;
  double min_stiffness_eigenvalue_ratio = 0;  ///< lambda_min / lambda_max of K
  double min_mass_eigenvalue_ratio = 0;       ///< lambda_min / lambda_max of M
  double asymmetry = 0;                       ///< max |A - A^T| / max |A| of K and M
  std::string message;
};
MatrixCheck check_matrices(const Eigen::MatrixXd& stiffness, const Eigen::MatrixXd& mass);

/// How much a new structure changes the aircraft, as the loads would see it.
struct StructureChange {
  std::vector<double> frequencies_before_hz, frequencies_after_hz;
  double frequency_change = 0;   ///< largest relative change of the first `count` frequencies
  double stiffness_change = 0;   ///< largest relative change of the chosen diagonal entries of K^-1 (static flexibility)
  double change() const { return frequency_change > stiffness_change ? frequency_change : stiffness_change; }
};
/// Compares the first `count` natural frequencies (the aircraft's elastic
/// modes) and the static flexibility of the changed component: the diagonal
/// entries `flexibility_rows` of K^-1 of its root-held stiffness (the
/// orchestrator takes the tip's TY, TZ, RX: tip deflection under a tip
/// force, tip twist under a tip torque); empty: every row.
StructureChange structure_change(const std::vector<double>& frequencies_before_hz,
                                 const std::vector<double>& frequencies_after_hz,
                                 const Eigen::MatrixXd& stiffness_before, const Eigen::MatrixXd& stiffness_after,
                                 int count, const std::vector<int>& flexibility_rows = {});

/// The lowest `count` natural frequencies of K x = w^2 M x [Hz] (M positive definite).
std::vector<double> natural_frequencies_hz(const Eigen::MatrixXd& stiffness, const Eigen::MatrixXd& mass, int count);

/// The rigid heave mass of a mass matrix in the loads' label layout: u^T M u
/// with u = 1 on every TRANSLATION_Z row (`heave_rows`).
double heave_mass_kg(const Eigen::MatrixXd& mass, const std::vector<int>& heave_rows);

/// The aft fuselage mass matrix for the loads: the beam's own mass with its
/// structural share taken out (scaled by 1 - structural / heave mass), plus
/// the condensed structure's. Throws InvalidInput when the share is not in
/// [0, the beam's heave mass).
Eigen::MatrixXd combine_mass(const Eigen::MatrixXd& own_mass, const std::vector<int>& heave_rows,
                             double structural_mass_in_beam_kg, const Eigen::MatrixXd& condensed_mass);

/// The verdict of one concept's study.
enum class Verdict { Running, Converged, NotConverged, Unstable, Infeasible, Failed };
const char* verdict_name(Verdict verdict);  ///< converged, not-converged, unstable, infeasible, failed

/// The loop's transitions after an iteration's condensation (the node runs
/// the steps, this decides between them): stop with a verdict, or the next
/// iteration with the loads called again or reused.
struct LoopDecision {
  bool stop = false;
  Verdict verdict = Verdict::Running;  ///< when stopping
  std::string message;                 ///< when stopping
  /// Not converged: the structure changed by less than
  /// study.loads_reuse_tolerance, so the next loads would be the last ones
  /// (also said at the last iteration, for the record).
  bool reuse_loads = false;
};

/// How iteration `iteration` (0-based) ended, as the decision needs it.
struct IterationOutcome {
  int iteration = 0;
  bool converged = false;            ///< check_convergence against the previous iteration (false for the first)
  bool closed_loop_stable = true;    ///< the loads' closed loop has no eigenvalue with a positive real part
  bool matrices_ok = true;           ///< check_matrices: K positive semi-definite, M positive definite
  std::string matrix_message;        ///< check_matrices' message
  /// StructureChange::change() of the new matrices against those the loads
  /// used; needed only when not converged.
  double structure_change = 0;
};

/// Converged: stop, Converged when stable (closed loop and matrices), else
/// Unstable. Not converged: the loads reused when the structure changed by
/// less than study.loads_reuse_tolerance, called again otherwise; and at
/// the last iteration (study.max_iterations) stop, NotConverged (Unstable
/// when not stable).
LoopDecision decide(const IterationOutcome& outcome, const StudyOptions& options);

}  // namespace flexmdo::orchestrator
