#include "panel_node.hpp"

#include "flexmdo/util/errors.hpp"

#include <chrono>

namespace flexmdo::panel {

flexmdo::PanelDesign size_one(const PanelSpec& spec, PanelConcept concept, const SizingOptions& options) {
  domain::SizedPanel sized;
  if (concept == PanelConcept::Sandwich) {
    sized.design = size_sandwich(spec, options);
  } else {
    StiffenedDesign s = size_stiffened(spec, options);
    sized.design = std::move(s.design);
    sized.stiffened = true;
    sized.geometry = s.geometry;
  }
  return translate::to_idl(sized, sized.geometry.stiffener_plies * spec.ply.ply_thickness_m);
}

std::vector<flexmdo::PanelDesign> size_batch(const flexmdo::PanelBatchRequest& req) {
  SizingOptions o;
  if (req.safety_factor() != 0) o.safety_factor = req.safety_factor();
  std::vector<flexmdo::PanelDesign> out;
  for (std::size_t i = 0; i < req.panels().size(); ++i) {
    const auto& x = req.panels()[i];
    const std::string where = "PanelBatchRequest.panels[" + std::to_string(i) + "] '" + x.panel_id() + "'";
    const PanelConcept concept = translate::from_idl(x.concept(), where + ": concept");
    const PanelSpec p = translate::from_idl(x);
    try {
      const auto t0 = std::chrono::steady_clock::now();
      out.push_back(size_one(p, concept, o));
      out.back().solve_time_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    } catch (const InvalidInput& e) {
      throw InvalidInput("PanelBatchRequest.panels[" + std::to_string(i) + "]: " + e.what());
    }
  }
  return out;
}

}  // namespace flexmdo::panel
