#pragma once
// A batch of panels sized in this process on a few threads, each taking the
// next panel from one queue: what the panel-sizer service's serve does per
// request (on --threads threads, in the request's order, which the section
// sizer's DDS client makes costliest first), and what a section sizer uses
// when it runs without DDS (batch_sizer: costliest first by what each panel
// id took when this sizer last sized it).
#include "flexmdo/panel/sizing.hpp"

#include <exception>

namespace flexmdo::panel {

using domain::PanelBatchSizer;
using domain::PanelConcept;

/// One panel of either concept (size_sandwich or size_stiffened).
domain::SizedPanel size_panel(const PanelSpec& spec, PanelConcept concept, const SizingOptions& options);

struct BatchOptions {
  SizingOptions sizing;
  int threads = 1;                 ///< panels sized at once, [1, 256]
  /// The positions of the specs in the order the threads take them (a
  /// permutation); empty: the batch's order.
  std::vector<std::size_t> order;
};

struct BatchResult {
  std::vector<domain::SizedPanel> sized;  ///< one per spec, at its spec's position
  std::vector<double> solve_time_s;       ///< per spec, the wall time of its sizing
  /// What the panel of the lowest position that failed threw (null: none
  /// failed), and that position. The other panels are sized all the same.
  std::exception_ptr failure;
  std::size_t failed = 0;
};

/// Sizes specs[i] as concepts[i] (concepts.size() == specs.size()). Throws
/// InvalidInput for bad options only: a panel's own failure is in the result.
BatchResult size_panels(const std::vector<PanelSpec>& specs, const std::vector<PanelConcept>& concepts,
                        const BatchOptions& options);

/// Sizes with this core on `threads` threads ([1, 256]), with the default
/// SizingOptions except the safety factor, the costliest panels first. The
/// failure of a batch's first failing panel is rethrown from the call.
PanelBatchSizer batch_sizer(PanelConcept concept, double safety_factor, int threads);

}  // namespace flexmdo::panel
