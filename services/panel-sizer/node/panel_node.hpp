#pragma once
// The panel sizer's node: the sizing of panels from IDL requests.
//   reads:  flexmdo/panel-sizer/request (PanelBatchRequest)
//   writes: flexmdo/panel-sizer/reply (PanelBatchReply), flexmdo/status
#include "panel_io.hpp"
#include "flexmdo/panel/batch.hpp"

#include <functional>
#include <string>
#include <vector>

namespace flexmdo::panel {

/// A sized batch's designs as on the wire (the stiffened geometry in each
/// IDL design), each with its solve time. When a panel failed, its
/// exception is rethrown: an InvalidInput with `where(position)` and ": "
/// in front of its message.
std::vector<flexmdo::PanelDesign> designs_of(const std::vector<PanelSpec>& specs, const BatchResult& sized,
                                             const std::function<std::string(std::size_t)>& where);

/// The sizing of every panel of a batch request on `threads` threads
/// ([1, 256]), each taking the next panel in the request's order (the
/// section sizer's client sends a unit's costliest panels first). Throws
/// InvalidInput naming the panel and field for bad input (the first such
/// panel of the request); an infeasible panel is an answer.
std::vector<flexmdo::PanelDesign> size_batch(const flexmdo::PanelBatchRequest& request, int threads = 1);

}  // namespace flexmdo::panel
