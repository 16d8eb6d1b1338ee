#pragma once
// Layer 2 of Baluch and van Tooren: the while loop along the aft fuselage.
// For each section Ns starting at station x, the frame pitch Ls is chosen in
// [Lmin, min(Lmax, Lf - x)] to minimise (mass of the 12 panels + mass of a
// frame) / Ls; each panel is sized (layer 3) for the load intensities that
// the section's root loads give it (flexmdo/domain/thin_walled.hpp), iterating on the
// panels' own axial stiffnesses. No DDS here: panels are sized through a
// PanelBatchSizer (panel::batch_sizer in this process, or the service's DDS client).
#include "flexmdo/domain/panel.hpp"
#include "flexmdo/domain/outline.hpp"

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace flexmdo::section {

// The outline and the thin-walled section are the shared domain's.
using domain::FuselageOutline;
using domain::half_axes_at;
using domain::InternalLoads;
using domain::PanelGeometry;
using domain::PanelLoads;
using domain::panels_at;

/// One design load case at every station of a load table.
struct LoadCaseTable {
  std::string name;
  std::vector<InternalLoads> at_station;  ///< one per LoadTable::station_m
};

/// Internal loads of the aft fuselage along its length, per design load case
/// (the 1 g trim and each envelope point with its correlated loads).
struct LoadTable {
  std::string source;                   ///< file or topic, for messages
  std::vector<double> station_m;        ///< increasing, from the aft fuselage root
  std::vector<LoadCaseTable> cases;
};

struct NamedRootLoads {
  std::string name;
  InternalLoads loads;
};

void validate(const LoadTable& table, double length_m);

/// Builds a load table from (station, case name, loads) rows as files and
/// requests list them: stations sorted, cases in first-seen order; a case
/// missing at a station is an InvalidInput naming both.
class LoadTableBuilder {
 public:
  explicit LoadTableBuilder(std::string source) { table_.source = std::move(source); }
  void add(double station_m, const std::string& case_name, const InternalLoads& loads);
  LoadTable finish();

 private:
  LoadTable table_;
  std::vector<std::string> order_;
  std::map<std::string, std::map<double, InternalLoads>> values_;
  std::set<double> stations_;
};
/// Every case at one station, interpolated linearly between table stations.
std::vector<NamedRootLoads> loads_at(const LoadTable& table, double station_m);

/// The design loads at a station: each of the six loads' largest magnitude
/// over the table's cases there (loads_at).
domain::LoadVector design_loads_at(const LoadTable& table, double station_m);

/// The cases of `table` and those of `more` in one table, on the union of
/// their stations; each case of `more` is named with `(more.source)` after
/// its own name. Each case's values at the stations it did not have are its
/// own table's linear interpolation (loads_at), so the merged table
/// interpolates every case exactly as its own table did.
LoadTable merge_load_tables(const LoadTable& table, const LoadTable& more);

/// How far the design loads along the aft fuselage moved from `before` to
/// `after`: at every station of either table, each of the six loads' largest
/// magnitude over the cases (each table interpolated there, loads_at); the
/// largest |change| over the stations and loads, each over max(its
/// magnitude in `after`, 5 % of the largest of its group, forces or
/// moments, anywhere in `after`; domain::relative_load_change): the
/// convergence test's root load change, along the whole length.
double load_table_change(const LoadTable& before, const LoadTable& after);

using domain::concept_name;
using domain::PanelConcept;

/// Frames. None: the paper's formulation (frame mass excluded). Shanley:
/// each frame has the bending stiffness (EI)_f = C_f M D^2 / Ls (M the
/// section's largest root bending moment, D its largest outer dimension)
/// with a cross-section of two caps on a web of depth h (docs/section.md):
/// EI = E (A_cap h^2 / 2 + t_w h^3 / 12), mass = rho (2 A_cap + t_w h) x perimeter.
/// FixedMass: every frame weighs mass_kg.
enum class FrameModel { None, Shanley, FixedMass };
const char* frame_model_name(FrameModel m);

struct FrameOptions {
  FrameModel model = FrameModel::Shanley;
  double fixed_mass_kg = 0;                 ///< FixedMass only, > 0
  double shanley_coefficient = 1.0 / 16000; ///< C_f
  double depth_m = 0.075;                   ///< h
  double web_thickness_m = 1.5e-3;          ///< t_w (minimum gauge)
  double modulus_Pa = 45e9;                 ///< of the frame laminate
  double density_kg_per_m3 = 1561;
};

struct FrameDesign {
  double mass_kg = 0;
  double required_ei_N_m2 = 0;   ///< Shanley only
  double cap_area_m2 = 0;        ///< Shanley only
};

/// The frame at a section root for a pitch (its mass, and for Shanley the
/// required stiffness and cap area).
FrameDesign frame_for(const FrameOptions& frame, double bending_moment_N_m, double depth_m_of_section,
                      double perimeter_m, double frame_pitch_m);

using domain::PanelBatchSizer;
using domain::SizedPanel;

struct SectionOptions {
  PanelConcept concept = PanelConcept::Sandwich;
  double min_frame_pitch_m = 0.1;        ///< Lmin
  double max_frame_pitch_m = 0;          ///< Lmax; 0: the length left (the paper's sandwich case)
  FrameOptions frame;
  domain::PlyMaterial ply;
  domain::CoreMaterial core;
  int scan_points = 6;                   ///< coarse scan of Ls, [3, 64]
  int refine_evaluations = 6;            ///< NLopt LN_BOBYQA evaluations after the scan, [0, 200]
  double pitch_tolerance_m = 2e-3;       ///< on Ls in the refinement
  double tie_tolerance = 1e-3;           ///< relative: masses per length this close count as equal
  int max_stiffness_iterations = 8;      ///< panel stiffness updates per section (each search or step), [1, 20]
  /// On the running loads: how far the designs' own lie outside the
  /// envelope they were sized for, over each panel's peak |N| (docs/section.md).
  double stiffness_tolerance = 0.03;
  /// A previous design's pitches, root first (empty: none): section i keeps
  /// pitch i when it is allowed and its mass per length is within
  /// preferred_pitch_tolerance of the best found, so a closed loop's layout
  /// settles instead of wandering along a flat optimum. Each in (0, 1000] m.
  std::vector<double> preferred_frame_pitch_m;
  double preferred_pitch_tolerance = 1e-3;  ///< relative, [0, 0.05]
  /// With preferred_frame_pitch_m: a section that starts where that layout
  /// put it takes its preferred pitch without a pitch search (the panels
  /// sized there, the stiffness iteration as always), while the pitch is
  /// allowed and carries the loads; otherwise it is searched, and every
  /// section after it. For a closed loop whose loads have barely moved
  /// (docs/section.md, "A layout kept without a search").
  bool keep_preferred_layout = false;
};

void validate(const SectionOptions& options);

struct PanelResult {
  SizedPanel sized;
  double width_m = 0;
  std::vector<domain::LoadCase> load_cases;  ///< the load intensities it was sized for (limit)
  double axial_stiffness_N_per_m = 0;       ///< of the design (1 / a11 of the equivalent)
};

struct SectionResult {
  int index = 0;                       ///< 1-based, from the aft fuselage root
  double start_station_m = 0, frame_pitch_m = 0;
  double panel_mass_per_length_kg_per_m = 0;  ///< mass of the 12 panels over the section / Ls (their tapering areas)
  double frame_mass_kg = 0;
  double mass_per_length_kg_per_m = 0; ///< (panels x Ls + frame) / Ls
  double mass_kg = 0;
  bool feasible = false;
  std::string limiting;                ///< the panel and constraint that limit (or make it infeasible)
  FrameDesign frame;
  double half_width_m = 0, half_height_m = 0;
  std::vector<NamedRootLoads> root_loads;  ///< distinct cases at the root (identical ones merged, names joined)
  std::vector<PanelResult> panels;
  int pitch_evaluations = 0;           ///< distinct Ls tried
  bool kept_preferred_pitch = false;   ///< the pitch is the preferred one (SectionOptions::preferred_frame_pitch_m)
  bool pitch_searched = true;          ///< false: the preferred pitch taken without a search (keep_preferred_layout)
  int stiffness_iterations = 0;        ///< stiffness sets the panels were sized with (the first included)
  /// How far the running loads the designs' own stiffnesses draw lie
  /// outside the envelope the panels were sized for: the largest distance
  /// in (Nx, Nxy) of a panel's own case from the convex hull of its sized
  /// cases and the unloaded state, over the panel's peak |N|; 0 inside.
  double stiffness_mismatch = 0;
  bool stiffness_converged = false;    ///< stiffness_mismatch <= stiffness_tolerance
};

struct SectionLoopResult {
  PanelConcept concept = PanelConcept::Sandwich;
  bool feasible = false;               ///< every section designed and feasible
  std::string message;                 ///< why not, when not
  std::vector<SectionResult> sections; ///< the last one is the infeasible one when !feasible
  double total_mass_kg = 0;
  double covered_length_m = 0;
  long panels_sized = 0;               ///< panel sizings requested
  long batches = 0;                    ///< PanelBatchSizer calls
  double wall_time_s = 0;
};

/// What one section loop needs: the outline, the loads, the options and
/// the safety factor on every panel load case (a SectionRequest's content).
struct SectionJob {
  FuselageOutline outline;
  LoadTable loads;
  SectionOptions options;
  double safety_factor = 1.5;
};

/// Marches along the aft fuselage from station 0 to outline.length_m.
/// Throws InvalidInput for bad options, outline or load table; a section the
/// panels cannot carry even at Lmin ends the loop with feasible = false and
/// the limiting panel and constraint in message.
/// `on_section`, when given, is called as each section is designed (progress).
SectionLoopResult size_sections(const FuselageOutline& outline, const LoadTable& loads, const SectionOptions& options,
                                const PanelBatchSizer& sizer,
                                const std::function<void(const SectionResult&)>& on_section = {});

/// The load cases of a panel from its running loads: Nx the end value of
/// larger magnitude (conservative along the panel), Nxy the largest
/// magnitude with the sign of the mean flow.
domain::LoadCase panel_load_case(const std::string& name, const PanelLoads& loads);

}  // namespace flexmdo::section
