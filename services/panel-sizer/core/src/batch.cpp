#include "flexmdo/panel/batch.hpp"

#include "flexmdo/util/errors.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>
#include <numeric>
#include <mutex>
#include <thread>

namespace flexmdo::panel {

PanelBatchSizer batch_sizer(domain::PanelConcept concept, double safety_factor, int threads) {
  SizingOptions options;
  options.safety_factor = safety_factor;
  validate(options);
  require_in_range("panel batch sizer", "threads", threads, 1, 256);
  // The costliest panels first (domain::PanelCosts), so that no thread is
  // left with a long one at the batch's end (longest processing time first).
  auto costs = std::make_shared<domain::PanelCosts>();
  return [concept, options, threads, costs](const std::vector<PanelSpec>& specs) {
    std::vector<domain::SizedPanel> out(specs.size());
    std::vector<std::size_t> order(specs.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    if (threads > 1 && specs.size() > 1) order = domain::PanelCosts::costliest_first(costs->predict(specs));
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto work = [&] {
      for (std::size_t k = next++; k < specs.size(); k = next++) {
        const std::size_t i = order[k];
        try {
          if (concept == domain::PanelConcept::Sandwich) {
            out[i].design = size_sandwich(specs[i], options);
          } else {
            auto s = size_stiffened(specs[i], options);
            out[i].design = std::move(s.design);
            out[i].stiffened = true;
            out[i].geometry = s.geometry;
          }
        } catch (...) {
          std::lock_guard<std::mutex> lock(failure_mutex);
          if (!failure) failure = std::current_exception();
        }
      }
    };
    const int n = std::min<int>(threads, static_cast<int>(specs.size()));
    std::vector<std::thread> pool;
    for (int t = 1; t < n; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
    if (threads > 1) costs->remember(specs, out);
    return out;
  };
}

}  // namespace flexmdo::panel
