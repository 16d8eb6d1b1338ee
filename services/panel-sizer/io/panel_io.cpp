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

namespace {

flexmdo::PlyMaterial ply_idl(const PlyMaterial& m) {
  flexmdo::PlyMaterial x;
  x.material_name(m.name);
  x.e11_Pa(m.e1_Pa);
  x.e22_Pa(m.e2_Pa);
  x.g12_Pa(m.g12_Pa);
  x.nu12(m.nu12);
  x.density_kg_per_m3(m.density_kg_per_m3);
  x.ply_thickness_m(m.ply_thickness_m);
  x.tensile_strength_1_Pa(m.xt_Pa);
  x.compressive_strength_1_Pa(m.xc_Pa);
  x.tensile_strength_2_Pa(m.yt_Pa);
  x.compressive_strength_2_Pa(m.yc_Pa);
  x.shear_strength_12_Pa(m.s12_Pa);
  return x;
}

}  // namespace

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
    batch.concepts.push_back(concept_name == "sandwich" ? Concept::Sandwich : Concept::Stiffened);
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

flexmdo::PanelSpec to_idl(const PanelSpec& p, Concept concept) {
  flexmdo::PanelSpec x;
  x.panel_id(p.id);
  x.concept(concept == Concept::Stiffened ? flexmdo::CONCEPT_FOAM_FILLED_STIFFENED : flexmdo::CONCEPT_FOAM_FILLED_SANDWICH);
  x.width_m(p.width_m);
  x.frame_pitch_m(p.frame_pitch_m);
  for (const auto& c : p.load_cases) {
    flexmdo::PanelLoadCase l;
    l.load_case_name(c.name);
    l.nx_N_per_m(c.nx_N_per_m);
    l.ny_N_per_m(c.ny_N_per_m);
    l.nxy_N_per_m(c.nxy_N_per_m);
    x.load_cases().push_back(l);
  }
  x.ply(ply_idl(p.ply));
  x.core().material_name(p.core.name);
  x.core().e_Pa(p.core.e_Pa);
  x.core().g_Pa(p.core.g_Pa);
  x.core().density_kg_per_m3(p.core.density_kg_per_m3);
  x.core().compressive_strength_Pa(p.core.compressive_strength_Pa);
  x.core().shear_strength_Pa(p.core.shear_strength_Pa);
  return x;
}

PanelSpec from_idl(const flexmdo::PanelSpec& x) {
  PanelSpec p;
  p.id = x.panel_id();
  p.width_m = x.width_m();
  p.frame_pitch_m = x.frame_pitch_m();
  for (const auto& c : x.load_cases()) p.load_cases.push_back({c.load_case_name(), c.nx_N_per_m(), c.ny_N_per_m(), c.nxy_N_per_m()});
  const auto& m = x.ply();
  p.ply = {m.material_name(), m.e11_Pa(), m.e22_Pa(), m.g12_Pa(), m.nu12(), m.density_kg_per_m3(),
           m.ply_thickness_m(), m.tensile_strength_1_Pa(), m.compressive_strength_1_Pa(),
           m.tensile_strength_2_Pa(), m.compressive_strength_2_Pa(), m.shear_strength_12_Pa()};
  const auto& c = x.core();
  p.core = {c.material_name(), c.e_Pa(), c.g_Pa(), c.density_kg_per_m3(), c.compressive_strength_Pa(), c.shear_strength_Pa()};
  return p;
}

EquivalentPanel from_idl(const flexmdo::EquivalentPanel& q) {
  EquivalentPanel e;
  e.skin_thickness_m = q.skin_thickness_m();
  e.core_thickness_m = q.core_thickness_m();
  e.skin_e1_Pa = q.skin_e1_Pa();
  e.skin_e2_Pa = q.skin_e2_Pa();
  e.skin_g12_Pa = q.skin_g12_Pa();
  e.skin_nu12 = q.skin_nu12();
  e.skin_density_kg_per_m3 = q.skin_density_kg_per_m3();
  e.core_e1_Pa = q.core_e1_Pa();
  e.core_e2_Pa = q.core_e2_Pa();
  e.core_g12_Pa = q.core_g12_Pa();
  e.core_nu12 = q.core_nu12();
  e.core_density_kg_per_m3 = q.core_density_kg_per_m3();
  e.core_transverse_shear_Pa = q.core_g13_Pa();
  e.mass_per_area_kg_per_m2 = q.mass_per_area_kg_per_m2();
  return e;
}

PanelDesign from_idl(const flexmdo::PanelDesign& x, StiffenedGeometry* geometry) {
  PanelDesign d;
  d.id = x.panel_id();
  d.status = x.design_status() == flexmdo::DESIGN_FEASIBLE ? SizingStatus::Feasible : SizingStatus::Infeasible;
  d.message = x.message();
  d.facing_layup_deg = x.facing_layup_deg();
  d.facing_thickness_m = x.facing_thickness_m();
  d.height_m = x.height_m();
  d.mass_per_area_kg_per_m2 = x.mass_per_area_kg_per_m2();
  d.mass_per_length_kg_per_m = x.mass_per_length_kg_per_m();
  for (const auto& r : x.reserve_factors()) d.reserve_factors.push_back({r.constraint_name(), r.reserve_factor(), r.driving_load_case()});
  const auto worst = std::min_element(d.reserve_factors.begin(), d.reserve_factors.end(),
                                      [](const auto& a, const auto& b) { return a.value < b.value; });
  d.limiting = worst == d.reserve_factors.end() ? "" : worst->constraint;
  d.evaluations = x.iterations();
  d.equivalent = from_idl(x.equivalent());
  if (geometry != nullptr && x.concept() == flexmdo::CONCEPT_FOAM_FILLED_STIFFENED) {
    geometry->skin_layup_deg = x.facing_layup_deg();
    geometry->stiffener_plies = static_cast<int>(x.stiffener_layup_deg().size());
    geometry->spacing_m = x.stiffener_spacing_m();
    geometry->flange_width_m = x.stiffener_width_m();
    geometry->web_height_m = x.height_m() - x.facing_thickness_m() - x.stiffener_thickness_m();
  }
  return d;
}

flexmdo::PanelBatchRequest to_request(const PanelBatch& b) {
  flexmdo::PanelBatchRequest r;
  r.safety_factor(b.options.safety_factor);
  for (std::size_t i = 0; i < b.panels.size(); ++i) {
    r.panels().push_back(to_idl(b.panels[i], i < b.concepts.size() ? b.concepts[i] : Concept::Sandwich));
  }
  return r;
}

flexmdo::PanelDesign to_idl(const PanelDesign& d) {
  flexmdo::PanelDesign x;
  x.panel_id(d.id);
  x.concept(flexmdo::CONCEPT_FOAM_FILLED_SANDWICH);
  x.design_status(d.status == SizingStatus::Feasible ? flexmdo::DESIGN_FEASIBLE : flexmdo::DESIGN_INFEASIBLE);
  x.message(d.message);
  x.mass_per_length_kg_per_m(d.mass_per_length_kg_per_m);
  x.mass_per_area_kg_per_m2(d.mass_per_area_kg_per_m2);
  x.height_m(d.height_m);
  x.facing_thickness_m(d.facing_thickness_m);
  x.facing_layup_deg(d.facing_layup_deg);
  for (const auto& r : d.reserve_factors) {
    flexmdo::ReserveFactor y;
    y.constraint_name(r.constraint);
    y.reserve_factor(r.value);
    y.driving_load_case(r.load_case);
    y.active(r.value < 1.001);
    x.reserve_factors().push_back(y);
  }
  const auto& e = d.equivalent;
  auto& q = x.equivalent();
  q.panel_id(d.id);
  q.skin_thickness_m(e.skin_thickness_m);
  q.core_thickness_m(e.core_thickness_m);
  q.skin_e1_Pa(e.skin_e1_Pa);
  q.skin_e2_Pa(e.skin_e2_Pa);
  q.skin_g12_Pa(e.skin_g12_Pa);
  q.skin_nu12(e.skin_nu12);
  q.skin_density_kg_per_m3(e.skin_density_kg_per_m3);
  q.core_e1_Pa(e.core_e1_Pa);
  q.core_e2_Pa(e.core_e2_Pa);
  q.core_g12_Pa(e.core_g12_Pa);
  q.core_g13_Pa(e.core_transverse_shear_Pa);
  q.core_g23_Pa(e.core_transverse_shear_Pa);
  q.core_nu12(e.core_nu12);
  q.core_density_kg_per_m3(e.core_density_kg_per_m3);
  q.mass_per_area_kg_per_m2(e.mass_per_area_kg_per_m2);
  x.iterations(d.evaluations);
  return x;
}

flexmdo::PanelDesign to_idl(const PanelDesign& design, const StiffenedGeometry& g, double stiffener_thickness_m) {
  flexmdo::PanelDesign d = to_idl(design);
  d.concept(flexmdo::CONCEPT_FOAM_FILLED_STIFFENED);
  d.stiffener_thickness_m(stiffener_thickness_m);
  d.stiffener_spacing_m(g.spacing_m);
  d.stiffener_width_m(g.flange_width_m);
  d.stiffener_layup_deg(std::vector<double>(g.stiffener_plies, 0.0));  // 0/90 fabric plies
  return d;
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
