#pragma once
// Sizing of one fuselage panel for minimum mass per length, and its
// equivalent sandwich panel: the foam-filled sandwich and the foam-filled
// blade-stiffened concepts (docs/panel.md).
#include "flexmdo/domain/panel.hpp"
#include "flexmdo/panel/laminate.hpp"

#include <string>
#include <vector>

namespace flexmdo::panel {

// What a panel sizer takes and gives is the shared domain's vocabulary.
using domain::CoreMaterial;
using domain::EquivalentPanel;
using domain::LoadCase;
using domain::PanelDesign;
using domain::PanelSpec;
using domain::ReserveFactor;
using domain::SizingStatus;
using domain::StiffenedGeometry;
using domain::validate;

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

/// The load cases that can limit a panel: those at the corners of the
/// convex hull of every case's (Nx, Nxy) and the unloaded state. Every
/// reserve factor of both concepts is quasi-concave in the running loads
/// (each allowable region is convex and contains the unloaded panel), so its
/// least value over all cases is its least over these: a case inside the
/// hull never limits (docs/panel.md). That holds when the ply's Tsai-Hill
/// criterion is convex, xt = xc and yt, yc <= 2 xt, and when every case has
/// Ny = 0; otherwise every case is returned. Order kept.
std::vector<LoadCase> governing_cases(const PanelSpec& spec);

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
struct StiffenedOptions {
  int max_skin_plies = 6;
  int max_stiffener_plies = 8;
  double min_web_height_m = 5e-3, max_web_height_m = 60e-3;
  double min_spacing_m = 60e-3;             ///< and at most the panel width
  double min_flange_width_m = 10e-3;        ///< and at most half the spacing
  /// Leave out the combinations of skin and stiffener plies whose mass
  /// lower bound rules them out (stiffened_mass_lower_bound). The designs
  /// are the same either way; false is for checking that.
  bool bound_pruning = true;
  /// The optimiser of (h, w1, w2) for one combination (docs/panel.md, "The
  /// inner optimiser"): a trust-region linear programming method on the
  /// logarithms of the dimensions, each reserve factor a constraint of its
  /// own (lighter designs, fewer evaluations); or NLopt's COBYLA on the
  /// least reserve factor, the method before 2026-12-25, kept as the reference.
  enum class Inner { TrustRegion, Cobyla };
  Inner inner = Inner::TrustRegion;
};

std::vector<ReserveFactor> stiffened_reserve_factors(const PanelSpec& spec, const StiffenedGeometry& g,
                                                     const SizingOptions& options);
/// The least of stiffened_reserve_factors (a reserve that is not a number
/// counts as 0), bit for bit, as the search's constraint computes it: the
/// panel's shear buckling search and the skin's Tsai-Hill index only where
/// a closed-form bound does not already clear the other reserves.
double stiffened_least_reserve(const PanelSpec& spec, const StiffenedGeometry& g, const SizingOptions& options);
double stiffened_mass_per_area(const PanelSpec& spec, const StiffenedGeometry& g);

/// A lower bound of the mass per area of every feasible geometry (h, w1,
/// w2 within the bounds of `stiffened`) of one combination of skin layup
/// and stiffener ply count; +inf when no geometry can be feasible. From
/// necessary conditions of strength, skin, web, column and panel shear
/// buckling (docs/panel.md, "Bounds").
double stiffened_mass_lower_bound(const PanelSpec& spec, const std::vector<double>& skin_layup_deg, int stiffener_plies,
                                  const SizingOptions& options = {}, const StiffenedOptions& stiffened = {});

struct StiffenedDesign {
  PanelDesign design;           ///< common report (mass, reserve factors, equivalent)
  StiffenedGeometry geometry;
};

/// Sizes the stiffened concept: enumerates skin layups and stiffener ply
/// counts, and for each optimizes (h, w1, w2) (StiffenedOptions::inner).
StiffenedDesign size_stiffened(const PanelSpec& spec, const SizingOptions& options = {},
                               const StiffenedOptions& stiffened = {});

/// The equivalent panel of a sandwich design (A, D, mass reproduced).
EquivalentPanel equivalent_of(const Abd& stiffness, double mass_per_area_kg_per_m2, double skin_mass_fraction,
                              double height_m, double skin_thickness_m, double core_shear_Pa);

/// A and D of an equivalent panel (to check the reproduction).
Abd abd_of(const EquivalentPanel& e);

}  // namespace flexmdo::panel
