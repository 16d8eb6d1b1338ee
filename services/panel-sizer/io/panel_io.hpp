#pragma once
// The panel discipline's translators and files, with no DDS entity and no
// other service in them: panels files and materials (YAML), IDL <-> core
// types, designs as JSON. The panel node uses them, and so do the section
// sizer and the condensation (which link this library, not the panel node).
#include "flexmdo/panel/sizing.hpp"
#include "flexmdo/util/yaml_reader.hpp"

#include "panelPubSubTypes.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace flexmdo::panel {

enum class Concept { Sandwich, Stiffened };

struct PanelBatch {
  std::vector<PanelSpec> panels;
  std::vector<Concept> concepts;  ///< one per panel
  SizingOptions options;
};

/// The materials of a panels or case file (materials.ply, materials.core).
PlyMaterial read_ply(MapReader& reader);
CoreMaterial read_core(MapReader& reader);

/// A panels file (YAML, strict; docs/panel.md): materials, options, panels.
PanelBatch read_panels_file(const std::string& path);

flexmdo::PanelBatchRequest to_request(const PanelBatch& batch);
flexmdo::PanelSpec to_idl(const PanelSpec& spec, Concept concept);
PanelSpec from_idl(const flexmdo::PanelSpec& spec);
/// An equivalent panel from the wire (core_g13 is the core's transverse shear).
EquivalentPanel from_idl(const flexmdo::EquivalentPanel& equivalent);
/// A design from the wire; for the stiffened concept also its geometry.
PanelDesign from_idl(const flexmdo::PanelDesign& design, StiffenedGeometry* geometry = nullptr);
flexmdo::PanelDesign to_idl(const PanelDesign& design);
/// A stiffened design with its geometry (stiffener laminate thickness t2).
flexmdo::PanelDesign to_idl(const PanelDesign& design, const StiffenedGeometry& geometry, double stiffener_thickness_m);
/// A design (as on the wire) as JSON, for panels.json.
nlohmann::json to_json(const flexmdo::PanelDesign& design);

}  // namespace flexmdo::panel
