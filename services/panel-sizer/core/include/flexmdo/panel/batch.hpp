#pragma once
// A batch of panels sized in this process on a few threads, each taking the
// next panel from one queue, the costliest first (by what each panel id took
// when this sizer last sized it): what the panel-sizer service's serve does
// per request, and what a section sizer uses when it runs without DDS.
#include "flexmdo/panel/sizing.hpp"

namespace flexmdo::panel {

using domain::PanelBatchSizer;

/// Sizes with this core on `threads` threads ([1, 256]), with the default
/// SizingOptions except the safety factor. Each design's failure (an
/// exception) is rethrown from the call after every thread has stopped.
PanelBatchSizer batch_sizer(domain::PanelConcept concept, double safety_factor, int threads);

}  // namespace flexmdo::panel
