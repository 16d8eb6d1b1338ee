#include "panel_node.hpp"

#include "flexmdo/util/errors.hpp"

namespace flexmdo::panel {

std::vector<flexmdo::PanelDesign> designs_of(const std::vector<PanelSpec>& specs, const BatchResult& r,
                                             const std::function<std::string(std::size_t)>& where) {
  if (r.failure) {
    try {
      std::rethrow_exception(r.failure);
    } catch (const InvalidInput& e) {
      throw InvalidInput(where(r.failed) + ": " + e.what());
    }
  }
  std::vector<flexmdo::PanelDesign> out;
  out.reserve(specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const auto& sized = r.sized[i];
    out.push_back(translate::to_idl(sized, sized.geometry.stiffener_plies * specs[i].ply.ply_thickness_m));
    out.back().solve_time_s(r.solve_time_s[i]);
  }
  return out;
}

std::vector<flexmdo::PanelDesign> size_batch(const flexmdo::PanelBatchRequest& req, int threads) {
  BatchOptions o;
  if (req.safety_factor() != 0) o.sizing.safety_factor = req.safety_factor();
  o.threads = threads;
  std::vector<PanelSpec> specs;
  std::vector<PanelConcept> concepts;
  for (std::size_t i = 0; i < req.panels().size(); ++i) {
    const auto& x = req.panels()[i];
    const std::string where = "PanelBatchRequest.panels[" + std::to_string(i) + "] '" + x.panel_id() + "'";
    concepts.push_back(translate::from_idl(x.concept(), where + ": concept"));
    specs.push_back(translate::from_idl(x));
  }
  return designs_of(specs, size_panels(specs, concepts, o),
                    [](std::size_t i) { return "PanelBatchRequest.panels[" + std::to_string(i) + "]"; });
}

}  // namespace flexmdo::panel
