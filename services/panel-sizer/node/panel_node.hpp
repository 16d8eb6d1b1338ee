#pragma once
// The panel sizer's node: the sizing of panels from IDL requests.
//   reads:  flexmdo/panel-sizer/request (PanelBatchRequest)
//   writes: flexmdo/panel-sizer/reply (PanelBatchReply), flexmdo/status
#include "panel_io.hpp"
#include "flexmdo/panel/batch.hpp"

#include <vector>

namespace flexmdo::panel {

/// Sizes one panel with its concept (the stiffened geometry goes in the IDL design).
flexmdo::PanelDesign size_one(const PanelSpec& spec, PanelConcept concept, const SizingOptions& options);

/// The sizing of every panel of a batch request on `threads` threads
/// ([1, 256]), each taking the next panel in the request's order (the
/// section sizer's client sends a unit's costliest panels first). Throws
/// InvalidInput naming the panel and field for bad input (the first such
/// panel of the request); an infeasible panel is an answer.
std::vector<flexmdo::PanelDesign> size_batch(const flexmdo::PanelBatchRequest& request, int threads = 1);

}  // namespace flexmdo::panel
