#pragma once
// The panel discipline's files, with no DDS entity and no other service in
// them: panels files and materials (YAML), a batch as a request, designs as
// JSON (the IDL translators are flexmdo::translate's). The panel node uses them, and so do the section
// sizer and the condensation (which link this library, not the panel node).
#include "flexmdo/panel/sizing.hpp"
#include "flexmdo/translate/idl.hpp"
#include "flexmdo/util/yaml_reader.hpp"

#include "panelPubSubTypes.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace flexmdo::panel {

using domain::PanelConcept;

struct PanelBatch {
  std::vector<PanelSpec> panels;
  std::vector<PanelConcept> concepts;  ///< one per panel
  SizingOptions options;
};

/// The materials of a panels or case file (materials.ply, materials.core).
PlyMaterial read_ply(MapReader& reader);
CoreMaterial read_core(MapReader& reader);

/// A panels file (YAML, strict; docs/panel.md): materials, options, panels.
PanelBatch read_panels_file(const std::string& path);

flexmdo::PanelBatchRequest to_request(const PanelBatch& batch);
/// A design (as on the wire) as JSON, for panels.json.
nlohmann::json to_json(const flexmdo::PanelDesign& design);

}  // namespace flexmdo::panel
