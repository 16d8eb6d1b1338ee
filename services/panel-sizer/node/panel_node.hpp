#pragma once
// The panel sizer's node: panels files, IDL translation, results as JSON.
//   reads:  flexmdo/panel-sizer/request (PanelBatchRequest)
//   writes: flexmdo/panel-sizer/reply (PanelBatchReply), flexmdo/status
#include "flexmdo/panel/sizing.hpp"

#include "panelPubSubTypes.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace flexmdo::panel {

struct PanelBatch {
  std::vector<PanelSpec> panels;
  SizingOptions options;
};

/// A panels file (YAML, strict; docs/panel.md): materials, options, panels.
PanelBatch read_panels_file(const std::string& path);

/// The sizing of every panel of a batch request. Throws InvalidInput naming
/// the panel and field for bad input; an infeasible panel is an answer.
std::vector<flexmdo::PanelDesign> size_batch(const flexmdo::PanelBatchRequest& request);

flexmdo::PanelBatchRequest to_request(const PanelBatch& batch);
flexmdo::PanelDesign to_idl(const PanelDesign& design);
nlohmann::json to_json(const PanelDesign& design);

}  // namespace flexmdo::panel
