#pragma once
// A fuselage panel as the disciplines exchange it: what to size (spec and
// load cases), the sized design with its reserve factors, and its
// equivalent sandwich (the properties the shell model is built from).
#include "flexmdo/domain/materials.hpp"

#include <Eigen/Core>

#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace flexmdo::domain {

/// The two panel concepts of the paper.
enum class PanelConcept { Sandwich, Stiffened };
/// "sandwich" or "stiffened" (case files, records, messages).
const char* concept_name(PanelConcept c);

/// Running loads of one load case, panel axes (x along the fuselage, y along
/// the circumference), tension positive [N/m].
struct LoadCase {
  std::string name;
  double nx_N_per_m = 0, ny_N_per_m = 0, nxy_N_per_m = 0;
};

struct PanelSpec {
  std::string id;
  double width_m = 0;        ///< along the circumference (b), > 0
  double frame_pitch_m = 0;  ///< between frames (a = Ls), > 0
  std::vector<LoadCase> load_cases;
  PlyMaterial ply;
  CoreMaterial core;
};

/// Widths, pitch, load cases finite and given, materials valid; InvalidInput naming the panel and field.
void validate(const PanelSpec& spec);


struct ReserveFactor {
  std::string constraint;    ///< tsai_hill, face_wrinkling, crimping_compression, crimping_shear, panel_buckling
  double value = 0;          ///< >= 1 feasible
  std::string load_case;     ///< the case that drives it
};

/// The designed panel as an equivalent sandwich: two skins of fixed
/// thickness and a core, orthotropic, chosen so that the membrane (A) and
/// bending (D) stiffnesses and the mass per area of the design are reproduced.
struct EquivalentPanel {
  double skin_thickness_m = 0, core_thickness_m = 0;
  double skin_e1_Pa = 0, skin_e2_Pa = 0, skin_g12_Pa = 0, skin_nu12 = 0, skin_density_kg_per_m3 = 0;
  double core_e1_Pa = 0, core_e2_Pa = 0, core_g12_Pa = 0, core_nu12 = 0, core_density_kg_per_m3 = 0;
  double core_transverse_shear_Pa = 0;  ///< the real core's G
  double mass_per_area_kg_per_m2 = 0;
};

/// Membrane stiffness A [N/m] of an equivalent panel (skins and core at 0 deg).
Eigen::Matrix3d membrane_stiffness(const EquivalentPanel& e);
/// Bending stiffness D [N m] of an equivalent panel.
Eigen::Matrix3d bending_stiffness(const EquivalentPanel& e);
/// Axial membrane stiffness Ex t = 1 / a11 [N/m] (a = A^-1).
double axial_stiffness_N_per_m(const EquivalentPanel& e);
/// Reduced stiffness Q [Pa] of an orthotropic layer in its own axes.
Eigen::Matrix3d orthotropic_q(double e1_Pa, double e2_Pa, double g12_Pa, double nu12);

enum class SizingStatus { Feasible, Infeasible };

struct PanelDesign {
  std::string id;
  SizingStatus status = SizingStatus::Infeasible;
  std::string message;
  std::vector<double> facing_layup_deg;   ///< one facing, bottom to top (symmetric)
  double facing_thickness_m = 0;
  double core_thickness_m = 0;
  double height_m = 0;
  double mass_per_area_kg_per_m2 = 0;
  double mass_per_length_kg_per_m = 0;    ///< mass per area x width
  std::vector<ReserveFactor> reserve_factors;  ///< the smallest of each constraint over the load cases
  std::string limiting;                   ///< the smallest reserve factor's constraint
  int layups_tried = 0;
  int evaluations = 0;
  EquivalentPanel equivalent;
};

/// The stiffened concept's geometry (docs/panel.md).
struct StiffenedGeometry {
  std::vector<double> skin_layup_deg;
  int stiffener_plies = 1;
  double web_height_m = 0;      ///< h
  double spacing_m = 0;         ///< w1
  double flange_width_m = 0;    ///< w2
};

/// A sized panel as a section sees it: the design (mass, reserve factors,
/// equivalent) and, for the stiffened concept, its geometry.
struct SizedPanel {
  PanelDesign design;
  bool stiffened = false;
  StiffenedGeometry geometry;   ///< stiffened only
};

/// Sizes a batch of panels of one concept; one design per spec, in order.
/// Implementations: panel::batch_sizer (this process) and the section
/// sizer's DDS client of the panel sizers. Throws on failure.
using PanelBatchSizer = std::function<std::vector<SizedPanel>(const std::vector<PanelSpec>&)>;

/// What each panel id took when a batch sizer last sized it (its design's
/// evaluations): what it takes now, to hand a batch's costliest panels out
/// first so that no worker is left with a long one at the batch's end. Only
/// who sizes a panel follows from it, never a design. Thread-safe.
class PanelCosts {
 public:
  /// Per spec, what its id took last time (at least 1); an id not sized
  /// before counts as the costliest of the batch's known ones (1 when none is).
  std::vector<long> predict(const std::vector<PanelSpec>& specs) const;
  /// The batch's positions, the costliest first (ties in batch order).
  static std::vector<std::size_t> costliest_first(const std::vector<long>& predicted);
  void remember(const std::vector<PanelSpec>& specs, const std::vector<SizedPanel>& sized);

 private:
  mutable std::mutex mutex_;
  std::map<std::string, long> evaluations_;
};

/// How fast each worker has turned predicted panel cost (PanelCosts' units)
/// into answers, from the units it answered: the sum of their predicted
/// costs over the sum of their round trips, each older unit weighing
/// `decay` times the one after it. Workers of unequal speed (cores, clock,
/// load) then get shares of a batch by that speed (split_by_speed), so a
/// slow one does not hold every batch up. Only who sizes a panel follows
/// from it, never a design. Thread-safe.
class WorkerSpeeds {
 public:
  /// `equal_within`: speeds this close to the fastest, relative, all count
  /// as equal (a host's identical workers differ by noise), in [0, 1).
  /// `decay` in (0, 1).
  explicit WorkerSpeeds(double equal_within = 0.15, double decay = 0.9);
  /// `worker` answered a unit of `panels` panels and `predicted_cost`
  /// `wall_s` after it was sent.
  void record(const std::string& worker, long predicted_cost, std::size_t panels, double wall_s);
  /// `worker` answered a unit of `panels` panels that was first sent to
  /// another (a resend): counted in its tally, but its round trip, which
  /// took the resend's delay too, says nothing of its speed.
  void record_resent(const std::string& worker, std::size_t panels);
  /// Each worker's speed over the fastest one's (1 for the fastest); a
  /// worker not heard from yet counts as the fastest; all 1 when every
  /// speed is within equal_within of the fastest.
  std::vector<double> relative(const std::vector<std::string>& workers) const;
  /// The same workers, the fastest first (relative; alike ones in their
  /// given order): a batch of fewer panels than workers goes to the fastest.
  std::vector<std::string> fastest_first(const std::vector<std::string>& workers) const;

  /// The positions of a batch in `units` units (>= 1), unit u < workers.size()
  /// worker u's: split_by_speed on the workers' relative speeds (1 for the
  /// units beyond them). A worker left without a panel for a number of
  /// batches in a row gets the cheapest panel of the batch's largest unit,
  /// so that one found slow once (a cold start, a busy spell) is measured
  /// again: after kFirstProbe batches, then twice as many after each probe
  /// that finds it still too slow for a share, up to kLastProbe.
  std::vector<std::vector<std::size_t>> split(const std::vector<long>& predicted, const std::vector<std::string>& workers,
                                              std::size_t units);
  static constexpr int kFirstProbe = 8, kLastProbe = 256;

  /// What a worker has answered in all (not decayed), for tests and logs.
  struct Tally {
    std::size_t units = 0, panels = 0;  ///< every unit answered, resent ones included
    std::size_t resent_units = 0;       ///< of them, resent from another worker (not timed)
    long predicted_cost = 0;            ///< of the timed units
    double wall_s = 0;                  ///< of the timed units
  };
  Tally tally(const std::string& worker) const;

 private:
  struct Estimate {
    double cost = 0, wall_s = 0;  // decayed sums
    Tally total;
  };
  struct Starved {
    int batches = 0;                // in a row without a panel
    int interval = kFirstProbe;     // batches until the next probe
  };
  double equal_within_, decay_;
  mutable std::mutex mutex_;
  std::map<std::string, Estimate> by_worker_;
  std::map<std::string, Starved> starved_;
};

/// The positions of a batch in one unit per speed: the costliest first,
/// each to the unit that would finish it soonest, (load + cost) / speed
/// (ties to the lower unit). With equal speeds this is longest processing
/// time first. A unit may be left empty (a worker so slow that the others
/// finish its share sooner). `speeds` > 0.
std::vector<std::vector<std::size_t>> split_by_speed(const std::vector<long>& predicted, const std::vector<double>& speeds);

}  // namespace flexmdo::domain
