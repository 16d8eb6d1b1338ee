#include "flexmdo/panel/batch.hpp"

#include "flexmdo/util/errors.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <mutex>
#include <thread>

namespace flexmdo::panel {

PanelBatchSizer batch_sizer(domain::PanelConcept concept, double safety_factor, int threads) {
  SizingOptions options;
  options.safety_factor = safety_factor;
  validate(options);
  require_in_range("panel batch sizer", "threads", threads, 1, 256);
  // What each panel id took when last sized (its evaluations) predicts what
  // it takes now: the costliest panels are handed out first, so that no
  // thread is left with a long one at the batch's end (longest processing
  // time first). Only which thread sizes a panel changes, never a design.
  struct Costs {
    std::mutex mutex;
    std::map<std::string, long> evaluations;
  };
  auto costs = std::make_shared<Costs>();
  return [concept, options, threads, costs](const std::vector<PanelSpec>& specs) {
    std::vector<domain::SizedPanel> out(specs.size());
    std::vector<std::size_t> order(specs.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    if (threads > 1 && specs.size() > 1) {
      std::vector<long> predicted(specs.size(), -1);
      long known = 1;
      {
        std::lock_guard<std::mutex> lock(costs->mutex);
        for (std::size_t i = 0; i < specs.size(); ++i) {
          const auto it = costs->evaluations.find(specs[i].id);
          if (it == costs->evaluations.end()) continue;
          predicted[i] = std::max(1L, it->second);
          known = std::max(known, predicted[i]);
        }
      }
      for (long& p : predicted) p = p < 0 ? known : p;  // not sized before: the costliest known
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return predicted[a] > predicted[b]; });
    }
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
    if (threads > 1) {
      std::lock_guard<std::mutex> lock(costs->mutex);
      for (std::size_t i = 0; i < specs.size(); ++i) costs->evaluations[specs[i].id] = out[i].design.evaluations;
    }
    return out;
  };
}

}  // namespace flexmdo::panel
