#include "flexmdo/panel/batch.hpp"

#include "flexmdo/util/errors.hpp"
#include "flexmdo/util/thread_pool.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <numeric>

namespace flexmdo::panel {

domain::SizedPanel size_panel(const PanelSpec& spec, PanelConcept concept, const SizingOptions& options) {
  domain::SizedPanel out;
  if (concept == PanelConcept::Sandwich) {
    out.design = size_sandwich(spec, options);
  } else {
    StiffenedDesign s = size_stiffened(spec, options);
    out.design = std::move(s.design);
    out.stiffened = true;
    out.geometry = std::move(s.geometry);
  }
  return out;
}

BatchResult size_panels(const std::vector<PanelSpec>& specs, const std::vector<PanelConcept>& concepts,
                        const BatchOptions& options) {
  validate(options.sizing);
  require_in_range("panel batch", "threads", options.threads, 1, 256);
  const std::size_t n = specs.size();
  if (concepts.size() != n) {
    throw InvalidInput("panel batch: " + std::to_string(concepts.size()) + " concepts for " + std::to_string(n) +
                       " panels");
  }
  std::vector<std::size_t> order = options.order;
  if (order.empty()) {
    order.resize(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
  } else {
    std::vector<bool> seen(n, false);
    bool permutation = order.size() == n;
    for (std::size_t i : order) {
      if (!permutation || i >= n || seen[i]) {
        permutation = false;
        break;
      }
      seen[i] = true;
    }
    if (!permutation) throw InvalidInput("panel batch: the order is not a permutation of the batch's " + std::to_string(n) + " positions");
  }
  BatchResult r;
  r.sized.resize(n);
  r.solve_time_s.assign(n, 0.0);
  std::vector<std::exception_ptr> failures(n);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k = next++; k < n; k = next++) {
      const std::size_t i = order[k];
      const auto t0 = std::chrono::steady_clock::now();
      try {
        r.sized[i] = size_panel(specs[i], concepts[i], options.sizing);
      } catch (...) {
        failures[i] = std::current_exception();  // each thread writes only its own positions
      }
      r.solve_time_s[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  };
  // On threads kept from batch to batch (flexmdo/util/thread_pool.hpp).
  parallel_run(std::max(1, std::min<int>(options.threads, static_cast<int>(n))), work);
  for (std::size_t i = 0; i < n; ++i) {
    if (failures[i]) {
      r.failure = failures[i];
      r.failed = i;
      break;
    }
  }
  return r;
}

PanelBatchSizer batch_sizer(PanelConcept concept, double safety_factor, int threads) {
  BatchOptions options;
  options.sizing.safety_factor = safety_factor;
  options.threads = threads;
  validate(options.sizing);
  require_in_range("panel batch sizer", "threads", threads, 1, 256);
  // The costliest panels first (domain::PanelCosts), so that no thread is
  // left with a long one at the batch's end (longest processing time first).
  auto costs = std::make_shared<domain::PanelCosts>();
  return [concept, options, costs](const std::vector<PanelSpec>& specs) {
    BatchOptions o = options;
    if (o.threads > 1 && specs.size() > 1) o.order = domain::PanelCosts::costliest_first(costs->predict(specs));
    BatchResult r = size_panels(specs, std::vector<PanelConcept>(specs.size(), concept), o);
    if (r.failure) std::rethrow_exception(r.failure);
    if (o.threads > 1) costs->remember(specs, r.sized);
    return std::move(r.sized);
  };
}

}  // namespace flexmdo::panel
