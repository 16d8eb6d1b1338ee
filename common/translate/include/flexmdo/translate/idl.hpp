#pragma once
// The one place where the shared domain types meet their IDL types: exactly
// one to_idl and one from_idl per IDL type (docs/architecture.md). Every
// node translates through these; none writes a field-by-field copy of its
// own. Each pair is tested with a distinct value in every field, so a swap
// of two fields fails (common/translate/tests).
//
// from_idl of a wire enum outside its range throws InvalidInput naming
// `where`, the value and the allowed range; values are otherwise taken as
// they are (the disciplines validate what they receive).
#include "flexmdo/domain/loads.hpp"
#include "flexmdo/domain/outline.hpp"
#include "flexmdo/domain/panel.hpp"
#include "flexmdo/domain/structural.hpp"

#include "loadsPubSubTypes.h"
#include "panelPubSubTypes.h"
#include "sectionPubSubTypes.h"
#include "structuralPubSubTypes.h"

#include <string>

namespace flexmdo::translate {

// ---- structural.idl
flexmdo::DofKind to_idl(domain::DofKind kind);
domain::DofKind from_idl(flexmdo::DofKind kind, const std::string& where = "DofKind");
flexmdo::DofLabel to_idl(const domain::DofLabel& label);
domain::DofLabel from_idl(const flexmdo::DofLabel& label, const std::string& where = "DofLabel");
/// Column-major entries; root_held is always true (the only kind flexmdo makes).
flexmdo::StructuralMatrices to_idl(const domain::StructuralMatrices& matrices);
/// Sizes as the wire gives them: validate the sample first (dds::validate_structural_matrices).
domain::StructuralMatrices from_idl(const flexmdo::StructuralMatrices& matrices,
                                    const std::string& where = "StructuralMatrices");

// ---- panel.idl
flexmdo::PanelConcept to_idl(domain::PanelConcept concept);
domain::PanelConcept from_idl(flexmdo::PanelConcept concept, const std::string& where = "PanelConcept");
flexmdo::PanelLoadCase to_idl(const domain::LoadCase& load_case);
domain::LoadCase from_idl(const flexmdo::PanelLoadCase& load_case);
flexmdo::PlyMaterial to_idl(const domain::PlyMaterial& ply);
domain::PlyMaterial from_idl(const flexmdo::PlyMaterial& ply);
flexmdo::CoreMaterial to_idl(const domain::CoreMaterial& core);
domain::CoreMaterial from_idl(const flexmdo::CoreMaterial& core);
/// The wire's spec carries the concept; the domain's does not (it is the batch's).
flexmdo::PanelSpec to_idl(const domain::PanelSpec& spec, domain::PanelConcept concept);
domain::PanelSpec from_idl(const flexmdo::PanelSpec& spec);
/// `active` on the wire: the reserve factor is within 0.1 % of 1.
flexmdo::ReserveFactor to_idl(const domain::ReserveFactor& reserve_factor);
domain::ReserveFactor from_idl(const flexmdo::ReserveFactor& reserve_factor);
/// The wire has core_g13 and core_g23; both are the core's transverse shear.
flexmdo::EquivalentPanel to_idl(const domain::EquivalentPanel& equivalent, const std::string& panel_id);
domain::EquivalentPanel from_idl(const flexmdo::EquivalentPanel& equivalent);
/// A sized panel of either concept. The wire carries a stiffened panel's
/// stiffener laminate thickness t2 (stiffened only: plies x ply thickness)
/// and rebuilds the web height from height - skin - t2; the sandwich's core
/// thickness is height - 2 facings. Not on the wire: layups_tried.
flexmdo::PanelDesign to_idl(const domain::SizedPanel& panel, double stiffener_thickness_m);
domain::SizedPanel from_idl(const flexmdo::PanelDesign& design, const std::string& where = "PanelDesign");

// ---- section.idl
/// The outline at a fuselage station (start_station_m, where the aft fuselage starts).
flexmdo::FuselageGeometry to_idl(const domain::FuselageOutline& outline, double start_station_m);
domain::FuselageOutline from_idl(const flexmdo::FuselageGeometry& geometry);
/// One load case at one station; the wire names the six loads axial_x_N,
/// shear_y_N, shear_z_N, torsion_x_N_m, bending_moment_y_N_m, bending_moment_z_N_m.
flexmdo::RootLoadCase to_idl(const domain::InternalLoads& loads, const std::string& case_name, double station_m);
domain::InternalLoads from_idl(const flexmdo::RootLoadCase& load_case);

// ---- loads.idl
flexmdo::StationLoads to_idl(const domain::InternalLoads& loads, double station_m);
domain::InternalLoads from_idl(const flexmdo::StationLoads& loads);
/// The IDL's LoadQuantity (Fx Fy Fz My Mz Mx) of a canonical component, and back.
flexmdo::LoadQuantity to_idl(domain::LoadComponent component);
domain::LoadComponent from_idl(flexmdo::LoadQuantity quantity, const std::string& where = "LoadQuantity");

}  // namespace flexmdo::translate
