#pragma once
// The panel sizer's node: the sizing of panels from IDL requests.
//   reads:  flexmdo/panel-sizer/request (PanelBatchRequest)
//   writes: flexmdo/panel-sizer/reply (PanelBatchReply), flexmdo/status
#include "panel_io.hpp"

#include <vector>

namespace flexmdo::panel {

/// Sizes one panel with its concept (the stiffened geometry goes in the IDL design).
flexmdo::PanelDesign size_one(const PanelSpec& spec, PanelConcept concept, const SizingOptions& options);

/// The sizing of every panel of a batch request. Throws InvalidInput naming
/// the panel and field for bad input; an infeasible panel is an answer.
std::vector<flexmdo::PanelDesign> size_batch(const flexmdo::PanelBatchRequest& request);

}  // namespace flexmdo::panel
