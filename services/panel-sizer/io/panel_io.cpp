#include "panel_io.hpp"

#include "flexmdo/util/errors.hpp"
#include "flexmdo/util/yaml_reader.hpp"

#include <algorithm>

namespace flexmdo::panel {

PlyMaterial read_ply(MapReader& r) {
  PlyMaterial m;
  m.name = r.text("name");
  m.e1_Pa = r.number("e1_Pa");
  m.e2_Pa = r.number("e2_Pa");
  m.g12_Pa = r.number("g12_Pa");
  m.nu12 = r.number("nu12");
  m.density_kg_per_m3 = r.number("density_kg_per_m3");
  m.ply_thickness_m = r.number("ply_thickness_m");
  m.xt_Pa = r.number("xt_Pa");
  m.xc_Pa = r.number("xc_Pa");
  m.yt_Pa = r.number("yt_Pa");
  m.yc_Pa = r.number("yc_Pa");
  m.s12_Pa = r.number("s12_Pa");
  return m;
}

CoreMaterial read_core(MapReader& r) {
  CoreMaterial c;
  c.name = r.text("name");
  c.e_Pa = r.number("e_Pa");
  c.g_Pa = r.number("g_Pa");
  c.density_kg_per_m3 = r.number("density_kg_per_m3");
  c.compressive_strength_Pa = r.number("compressive_strength_Pa");
  c.shear_strength_Pa = r.number("shear_strength_Pa");
  return c;
}

PanelBatch read_panels_file(const std::string& path) {
  const YAML::Node root = load_yaml(read_text_file(path), path);
  MapReader top(root, "panels file", path);
  PanelBatch batch;
  PlyMaterial ply;
  CoreMaterial core;
  {
    MapReader m(top.child("materials"), "materials", path);
    MapReader p(m.child("ply"), "materials.ply", path);
    ply = read_ply(p);
    MapReader c(m.child("core"), "materials.core", path);
    core = read_core(c);
  }
  if (top.has("options")) {
    MapReader o(top.child("options"), "options", path);
    auto& s = batch.options;
    s.safety_factor = o.number("safety_factor", s.safety_factor);
    s.buckling_knockdown = o.number("buckling_knockdown", s.buckling_knockdown);
    s.max_plies_per_facing = static_cast<int>(o.number("max_plies_per_facing", s.max_plies_per_facing));
    s.min_core_thickness_m = o.number("min_core_thickness_m", s.min_core_thickness_m);
    s.max_core_thickness_m = o.number("max_core_thickness_m", s.max_core_thickness_m);
    s.equivalent_skin_thickness_m = o.number("equivalent_skin_thickness_m", s.equivalent_skin_thickness_m);
  }
  const YAML::Node list = top.child("panels");
  if (!list.IsSequence()) top.fail(list, "panels must be a list of panels");
  for (std::size_t i = 0; i < list.size(); ++i) {
    MapReader r(list[i], "panels[" + std::to_string(i) + "]", path);
    PanelSpec p;
    p.id = r.text("id");
    const std::string concept_name = r.text("concept", "sandwich");
    if (concept_name != "sandwich" && concept_name != "stiffened") {
      r.fail(r.child("concept"), r.path("concept") + " = '" + concept_name + "' is not a concept; allowed: sandwich, stiffened");
    }
    batch.concepts.push_back(concept_name == "sandwich" ? PanelConcept::Sandwich : PanelConcept::Stiffened);
    p.width_m = r.number("width_m");
    p.frame_pitch_m = r.number("frame_pitch_m");
    const YAML::Node cases = r.child("load_cases");
    if (!cases.IsSequence()) r.fail(cases, r.path("load_cases") + " must be a list");
    for (std::size_t k = 0; k < cases.size(); ++k) {
      MapReader c(cases[k], r.path("load_cases") + "[" + std::to_string(k) + "]", path);
      p.load_cases.push_back({c.text("name"), c.number("nx_N_per_m"), c.number("ny_N_per_m", 0), c.number("nxy_N_per_m", 0)});
    }
    p.ply = ply;
    p.core = core;
    batch.panels.push_back(std::move(p));
  }
  top.finish();
  try {
    validate(batch.options);
  } catch (const InvalidInput& e) {
    throw InvalidInput(locate_message(root["options"] ? root["options"] : root, path, e.what()));
  }
  for (std::size_t i = 0; i < batch.panels.size(); ++i) {
    try {
      validate(batch.panels[i]);
    } catch (const InvalidInput& e) {
      throw InvalidInput(locate_message(root, path, "panels[" + std::to_string(i) + "] " + e.what()));
    }
  }
  return batch;
}

flexmdo::PanelBatchRequest to_request(const PanelBatch& b) {
  flexmdo::PanelBatchRequest r;
  r.safety_factor(b.options.safety_factor);
  for (std::size_t i = 0; i < b.panels.size(); ++i) {
    r.panels().push_back(translate::to_idl(b.panels[i], i < b.concepts.size() ? b.concepts[i] : PanelConcept::Sandwich));
  }
  return r;
}

nlohmann::json to_json(const flexmdo::PanelDesign& d) {
  nlohmann::json j = {{"id", d.panel_id()},
                      {"concept", d.concept() == flexmdo::CONCEPT_FOAM_FILLED_STIFFENED ? "stiffened" : "sandwich"},
                      {"status", d.design_status() == flexmdo::DESIGN_FEASIBLE ? "feasible" : "infeasible"},
                      {"message", d.message()},
                      {"mass_per_length_kg_per_m", d.mass_per_length_kg_per_m()},
                      {"mass_per_area_kg_per_m2", d.mass_per_area_kg_per_m2()},
                      {"height_m", d.height_m()},
                      {"facing_or_skin_thickness_m", d.facing_thickness_m()},
                      {"facing_or_skin_layup_deg", d.facing_layup_deg()},
                      {"evaluations", d.iterations()}};
  if (d.concept() == flexmdo::CONCEPT_FOAM_FILLED_STIFFENED) {
    j["stiffener"] = {{"thickness_m", d.stiffener_thickness_m()}, {"spacing_m", d.stiffener_spacing_m()},
                      {"flange_width_m", d.stiffener_width_m()}, {"layup_deg", d.stiffener_layup_deg()}};
  }
  for (const auto& r : d.reserve_factors()) {
    j["reserve_factors"].push_back({{"constraint", r.constraint_name()}, {"value", r.reserve_factor()},
                                    {"load_case", r.driving_load_case()}, {"active", r.active()}});
  }
  const auto& e = d.equivalent();
  j["equivalent"] = {{"skin_thickness_m", e.skin_thickness_m()}, {"core_thickness_m", e.core_thickness_m()},
                     {"skin_e1_Pa", e.skin_e1_Pa()}, {"skin_e2_Pa", e.skin_e2_Pa()}, {"skin_g12_Pa", e.skin_g12_Pa()},
                     {"skin_nu12", e.skin_nu12()}, {"skin_density_kg_per_m3", e.skin_density_kg_per_m3()},
                     {"core_e1_Pa", e.core_e1_Pa()}, {"core_e2_Pa", e.core_e2_Pa()}, {"core_g12_Pa", e.core_g12_Pa()},
                     {"core_nu12", e.core_nu12()}, {"core_g13_Pa", e.core_g13_Pa()}, {"core_g23_Pa", e.core_g23_Pa()},
                     {"core_density_kg_per_m3", e.core_density_kg_per_m3()},
                     {"mass_per_area_kg_per_m2", e.mass_per_area_kg_per_m2()}};
  return j;
}

}  // namespace flexmdo::panel
