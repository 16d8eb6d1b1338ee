#include "panel_node.hpp"

#include "flexmdo/util/errors.hpp"

#include <chrono>

namespace flexmdo::panel {

flexmdo::PanelDesign size_one(const PanelSpec& spec, Concept concept, const SizingOptions& options) {
  if (concept == Concept::Sandwich) return to_idl(size_sandwich(spec, options));
  const StiffenedDesign s = size_stiffened(spec, options);
  return to_idl(s.design, s.geometry, s.geometry.stiffener_plies * spec.ply.ply_thickness_m);
}

std::vector<flexmdo::PanelDesign> size_batch(const flexmdo::PanelBatchRequest& req) {
  SizingOptions o;
  if (req.safety_factor() != 0) o.safety_factor = req.safety_factor();
  std::vector<flexmdo::PanelDesign> out;
  for (std::size_t i = 0; i < req.panels().size(); ++i) {
    const auto& x = req.panels()[i];
    if (x.concept() != flexmdo::CONCEPT_FOAM_FILLED_SANDWICH && x.concept() != flexmdo::CONCEPT_FOAM_FILLED_STIFFENED) {
      throw InvalidInput("PanelBatchRequest.panels[" + std::to_string(i) + "] '" + x.panel_id() + "': concept = " +
                         std::to_string(static_cast<int>(x.concept())) + " is outside [0, 1]");
    }
    const PanelSpec p = from_idl(x);
    try {
      const auto t0 = std::chrono::steady_clock::now();
      out.push_back(size_one(p, x.concept() == flexmdo::CONCEPT_FOAM_FILLED_STIFFENED ? Concept::Stiffened : Concept::Sandwich, o));
      out.back().solve_time_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    } catch (const InvalidInput& e) {
      throw InvalidInput("PanelBatchRequest.panels[" + std::to_string(i) + "]: " + e.what());
    }
  }
  return out;
}

}  // namespace flexmdo::panel
