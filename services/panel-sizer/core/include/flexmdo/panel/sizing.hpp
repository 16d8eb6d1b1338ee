#pragma once
// Sizing of one fuselage panel for minimum mass per length, and its
// equivalent sandwich panel. This version sizes the foam-filled sandwich
// concept; the blade-stiffened concept is not built yet (docs/panel.md).
#include "flexmdo/panel/laminate.hpp"

#include <string>
#include <vector>

namespace flexmdo::panel {

struct CoreMaterial {
  std::string name;
  double e_Pa = 0, g_Pa = 0, density_kg_per_m3 = 0;
  double compressive_strength_Pa = 0, shear_strength_Pa = 0;
};

void validate(const CoreMaterial& c);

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

struct SizingOptions {
  double safety_factor = 1.5;          ///< ultimate / limit, >= 1
  double buckling_knockdown = 0.8;     ///< on every buckling and wrinkling allowable, (0, 1]
  int max_plies_per_facing = 8;        ///< fabric plies (0/90 or +-45) in each facing, [1, 40]
  double min_core_thickness_m = 2e-3;
  double max_core_thickness_m = 80e-3;
  double tolerance_m = 1e-7;           ///< on the core thickness
  double equivalent_skin_thickness_m = 1e-3;  ///< skin thickness of the equivalent panel (thinner where a
                                              ///< positive core needs it, see equivalent_of)
};

void validate(const SizingOptions& o);
/// Widths, pitch, load cases finite and given, materials valid; InvalidInput naming the panel and field.
void validate(const PanelSpec& s);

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

/// Reserve factors of a given sandwich (facing layup, core thickness) in every load case.
std::vector<ReserveFactor> sandwich_reserve_factors(const PanelSpec& spec, const std::vector<double>& layup_deg,
                                                    double core_thickness_m, const SizingOptions& options);

/// Sizes a foam-filled sandwich panel: enumerates balanced symmetric fabric
/// facings (k plies, n of them +-45 outside), and for each finds with NLopt
/// (COBYLA, derivative-free) the core thickness of least mass that keeps
/// every reserve factor >= 1; the lightest feasible layup wins. A panel no
/// design within the bounds carries is returned Infeasible with its limiting
/// constraint and best reserve factor. Throws InvalidInput for bad input.
PanelDesign size_sandwich(const PanelSpec& spec, const SizingOptions& options = {});

/// Foam-filled blade-stiffened panel (docs/panel.md): a skin (fabric plies
/// n1, thickness t1) with T-shaped blade stiffeners at spacing w1, each a
/// web of height h and a flange of width w2 bonded to the skin, both of the
/// stiffener laminate n2 (0/90 fabric plies, thickness t2); foam fills each
/// bay between the webs up to the web height. Skin, flanges and webs carry
/// the axial load at a common strain, the skin all the shear; the foam
/// carries none: it supports the webs laterally (web wrinkling on a foam
/// foundation) and adds mass.
struct StiffenedGeometry {
  std::vector<double> skin_layup_deg;
  int stiffener_plies = 1;
  double web_height_m = 0;      ///< h
  double spacing_m = 0;         ///< w1
  double flange_width_m = 0;    ///< w2
};

struct StiffenedOptions {
  int max_skin_plies = 6;
  int max_stiffener_plies = 8;
  double min_web_height_m = 5e-3, max_web_height_m = 60e-3;
  double min_spacing_m = 60e-3;             ///< and at most the panel width
  double min_flange_width_m = 10e-3;        ///< and at most half the spacing
};

std::vector<ReserveFactor> stiffened_reserve_factors(const PanelSpec& spec, const StiffenedGeometry& g,
                                                     const SizingOptions& options);
double stiffened_mass_per_area(const PanelSpec& spec, const StiffenedGeometry& g);

struct StiffenedDesign {
  PanelDesign design;           ///< common report (mass, reserve factors, equivalent)
  StiffenedGeometry geometry;
};

/// Sizes the stiffened concept: enumerates skin layups and stiffener ply
/// counts, and for each optimizes (h, w1, w2) with NLopt COBYLA.
StiffenedDesign size_stiffened(const PanelSpec& spec, const SizingOptions& options = {},
                               const StiffenedOptions& stiffened = {});

/// The equivalent panel of a sandwich design (A, D, mass reproduced).
EquivalentPanel equivalent_of(const Abd& stiffness, double mass_per_area_kg_per_m2, double skin_mass_fraction,
                              double height_m, double skin_thickness_m, double core_shear_Pa);

/// A and D of an equivalent panel (to check the reproduction).
Abd abd_of(const EquivalentPanel& e);

}  // namespace flexmdo::panel
