#include "flexmdo/translate/idl.hpp"

#include "flexmdo/util/errors.hpp"

#include <algorithm>

namespace flexmdo::translate {

namespace {
template <class Enum>
int checked(Enum value, int last, const std::string& where) {
  const int v = static_cast<int>(value);
  if (v < 0 || v > last) {
    throw InvalidInput(where + " = " + std::to_string(v) + " is outside [0, " + std::to_string(last) + "]");
  }
  return v;
}
}  // namespace

// ------------------------------------------------------------ structural

flexmdo::DofKind to_idl(domain::DofKind kind) {
  switch (kind) {
    case domain::DofKind::TranslationX: return flexmdo::DOF_TRANSLATION_X;
    case domain::DofKind::TranslationY: return flexmdo::DOF_TRANSLATION_Y;
    case domain::DofKind::TranslationZ: return flexmdo::DOF_TRANSLATION_Z;
    case domain::DofKind::RotationX: return flexmdo::DOF_ROTATION_X;
    case domain::DofKind::RotationY: return flexmdo::DOF_ROTATION_Y;
    case domain::DofKind::RotationZ: break;
  }
  return flexmdo::DOF_ROTATION_Z;
}

domain::DofKind from_idl(flexmdo::DofKind kind, const std::string& where) {
  static const domain::DofKind map[] = {domain::DofKind::TranslationX, domain::DofKind::TranslationY,
                                        domain::DofKind::TranslationZ, domain::DofKind::RotationX,
                                        domain::DofKind::RotationY,    domain::DofKind::RotationZ};
  return map[checked(kind, 5, where)];
}

flexmdo::DofLabel to_idl(const domain::DofLabel& l) {
  flexmdo::DofLabel x;
  x.station_id(l.station_id);
  x.station_m(l.station_m);
  x.kind(to_idl(l.kind));
  return x;
}

domain::DofLabel from_idl(const flexmdo::DofLabel& x, const std::string& where) {
  domain::DofLabel l;
  l.station_id = x.station_id();
  l.station_m = x.station_m();
  l.kind = from_idl(x.kind(), where + ".kind");
  return l;
}

flexmdo::StructuralMatrices to_idl(const domain::StructuralMatrices& m) {
  flexmdo::StructuralMatrices x;
  x.component_name(m.component);
  x.dof_count(static_cast<uint32_t>(m.labels.size()));
  for (const auto& l : m.labels) x.dof_labels().push_back(to_idl(l));
  x.stiffness_si(std::vector<double>(m.stiffness.data(), m.stiffness.data() + m.stiffness.size()));
  x.mass_si(std::vector<double>(m.mass.data(), m.mass.data() + m.mass.size()));
  x.root_held(true);
  x.implementation(m.source);
  return x;
}

domain::StructuralMatrices from_idl(const flexmdo::StructuralMatrices& x, const std::string& where) {
  domain::StructuralMatrices m;
  m.component = x.component_name();
  for (std::size_t i = 0; i < x.dof_labels().size(); ++i) {
    m.labels.push_back(from_idl(x.dof_labels()[i], where + ".dof_labels[" + std::to_string(i) + "]"));
  }
  const auto n = static_cast<Eigen::Index>(x.dof_count());
  if (x.stiffness_si().size() != static_cast<std::size_t>(n * n) || x.mass_si().size() != static_cast<std::size_t>(n * n)) {
    throw InvalidInput(where + ": dof_count = " + std::to_string(n) + " needs " + std::to_string(n * n) +
                       " stiffness and mass entries; got " + std::to_string(x.stiffness_si().size()) + " and " +
                       std::to_string(x.mass_si().size()));
  }
  m.stiffness = Eigen::Map<const Eigen::MatrixXd>(x.stiffness_si().data(), n, n);  // column-major on the wire
  m.mass = Eigen::Map<const Eigen::MatrixXd>(x.mass_si().data(), n, n);
  m.source = x.implementation();
  return m;
}

// ----------------------------------------------------------------- panel

flexmdo::PanelConcept to_idl(domain::PanelConcept c) {
  return c == domain::PanelConcept::Stiffened ? flexmdo::CONCEPT_FOAM_FILLED_STIFFENED
                                              : flexmdo::CONCEPT_FOAM_FILLED_SANDWICH;
}

domain::PanelConcept from_idl(flexmdo::PanelConcept c, const std::string& where) {
  return checked(c, 1, where) == 1 ? domain::PanelConcept::Stiffened : domain::PanelConcept::Sandwich;
}

flexmdo::PanelLoadCase to_idl(const domain::LoadCase& c) {
  flexmdo::PanelLoadCase x;
  x.load_case_name(c.name);
  x.nx_N_per_m(c.nx_N_per_m);
  x.ny_N_per_m(c.ny_N_per_m);
  x.nxy_N_per_m(c.nxy_N_per_m);
  return x;
}

domain::LoadCase from_idl(const flexmdo::PanelLoadCase& x) {
  domain::LoadCase c;
  c.name = x.load_case_name();
  c.nx_N_per_m = x.nx_N_per_m();
  c.ny_N_per_m = x.ny_N_per_m();
  c.nxy_N_per_m = x.nxy_N_per_m();
  return c;
}

flexmdo::PlyMaterial to_idl(const domain::PlyMaterial& m) {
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

domain::PlyMaterial from_idl(const flexmdo::PlyMaterial& x) {
  domain::PlyMaterial m;
  m.name = x.material_name();
  m.e1_Pa = x.e11_Pa();
  m.e2_Pa = x.e22_Pa();
  m.g12_Pa = x.g12_Pa();
  m.nu12 = x.nu12();
  m.density_kg_per_m3 = x.density_kg_per_m3();
  m.ply_thickness_m = x.ply_thickness_m();
  m.xt_Pa = x.tensile_strength_1_Pa();
  m.xc_Pa = x.compressive_strength_1_Pa();
  m.yt_Pa = x.tensile_strength_2_Pa();
  m.yc_Pa = x.compressive_strength_2_Pa();
  m.s12_Pa = x.shear_strength_12_Pa();
  return m;
}

flexmdo::CoreMaterial to_idl(const domain::CoreMaterial& c) {
  flexmdo::CoreMaterial x;
  x.material_name(c.name);
  x.e_Pa(c.e_Pa);
  x.g_Pa(c.g_Pa);
  x.density_kg_per_m3(c.density_kg_per_m3);
  x.compressive_strength_Pa(c.compressive_strength_Pa);
  x.shear_strength_Pa(c.shear_strength_Pa);
  return x;
}

domain::CoreMaterial from_idl(const flexmdo::CoreMaterial& x) {
  domain::CoreMaterial c;
  c.name = x.material_name();
  c.e_Pa = x.e_Pa();
  c.g_Pa = x.g_Pa();
  c.density_kg_per_m3 = x.density_kg_per_m3();
  c.compressive_strength_Pa = x.compressive_strength_Pa();
  c.shear_strength_Pa = x.shear_strength_Pa();
  return c;
}

flexmdo::PanelSpec to_idl(const domain::PanelSpec& p, domain::PanelConcept concept) {
  flexmdo::PanelSpec x;
  x.panel_id(p.id);
  x.concept(to_idl(concept));
  x.width_m(p.width_m);
  x.frame_pitch_m(p.frame_pitch_m);
  for (const auto& c : p.load_cases) x.load_cases().push_back(to_idl(c));
  x.ply(to_idl(p.ply));
  x.core(to_idl(p.core));
  return x;
}

domain::PanelSpec from_idl(const flexmdo::PanelSpec& x) {
  domain::PanelSpec p;
  p.id = x.panel_id();
  p.width_m = x.width_m();
  p.frame_pitch_m = x.frame_pitch_m();
  for (const auto& c : x.load_cases()) p.load_cases.push_back(from_idl(c));
  p.ply = from_idl(x.ply());
  p.core = from_idl(x.core());
  return p;
}

flexmdo::ReserveFactor to_idl(const domain::ReserveFactor& r) {
  flexmdo::ReserveFactor x;
  x.constraint_name(r.constraint);
  x.reserve_factor(r.value);
  x.driving_load_case(r.load_case);
  x.active(r.value < 1.001);
  return x;
}

domain::ReserveFactor from_idl(const flexmdo::ReserveFactor& x) {
  return {x.constraint_name(), x.reserve_factor(), x.driving_load_case()};
}

flexmdo::EquivalentPanel to_idl(const domain::EquivalentPanel& e, const std::string& panel_id) {
  flexmdo::EquivalentPanel q;
  q.panel_id(panel_id);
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
  return q;
}

domain::EquivalentPanel from_idl(const flexmdo::EquivalentPanel& q) {
  domain::EquivalentPanel e;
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

flexmdo::PanelDesign to_idl(const domain::SizedPanel& s, double stiffener_thickness_m) {
  const domain::PanelDesign& d = s.design;
  flexmdo::PanelDesign x;
  x.panel_id(d.id);
  x.concept(to_idl(s.stiffened ? domain::PanelConcept::Stiffened : domain::PanelConcept::Sandwich));
  x.design_status(d.status == domain::SizingStatus::Feasible ? flexmdo::DESIGN_FEASIBLE : flexmdo::DESIGN_INFEASIBLE);
  x.message(d.message);
  x.mass_per_length_kg_per_m(d.mass_per_length_kg_per_m);
  x.mass_per_area_kg_per_m2(d.mass_per_area_kg_per_m2);
  x.height_m(d.height_m);
  x.facing_thickness_m(d.facing_thickness_m);
  x.facing_layup_deg(d.facing_layup_deg);
  for (const auto& r : d.reserve_factors) x.reserve_factors().push_back(to_idl(r));
  x.equivalent(to_idl(d.equivalent, d.id));
  x.iterations(d.evaluations);
  if (s.stiffened) {
    x.stiffener_thickness_m(stiffener_thickness_m);
    x.stiffener_spacing_m(s.geometry.spacing_m);
    x.stiffener_width_m(s.geometry.flange_width_m);
    x.stiffener_layup_deg(std::vector<double>(s.geometry.stiffener_plies, 0.0));  // 0/90 fabric plies
  }
  return x;
}

domain::SizedPanel from_idl(const flexmdo::PanelDesign& x, const std::string& where) {
  domain::SizedPanel s;
  domain::PanelDesign& d = s.design;
  d.id = x.panel_id();
  d.status = x.design_status() == flexmdo::DESIGN_FEASIBLE ? domain::SizingStatus::Feasible
                                                            : domain::SizingStatus::Infeasible;
  d.message = x.message();
  d.facing_layup_deg = x.facing_layup_deg();
  d.facing_thickness_m = x.facing_thickness_m();
  d.height_m = x.height_m();
  d.mass_per_area_kg_per_m2 = x.mass_per_area_kg_per_m2();
  d.mass_per_length_kg_per_m = x.mass_per_length_kg_per_m();
  for (const auto& r : x.reserve_factors()) d.reserve_factors.push_back(from_idl(r));
  const auto worst = std::min_element(d.reserve_factors.begin(), d.reserve_factors.end(),
                                      [](const auto& a, const auto& b) { return a.value < b.value; });
  d.limiting = worst == d.reserve_factors.end() ? "" : worst->constraint;
  d.evaluations = x.iterations();
  d.equivalent = from_idl(x.equivalent());
  s.stiffened = from_idl(x.concept(), where + ".concept") == domain::PanelConcept::Stiffened;
  if (s.stiffened) {
    s.geometry.skin_layup_deg = x.facing_layup_deg();
    s.geometry.stiffener_plies = static_cast<int>(x.stiffener_layup_deg().size());
    s.geometry.spacing_m = x.stiffener_spacing_m();
    s.geometry.flange_width_m = x.stiffener_width_m();
    s.geometry.web_height_m = x.height_m() - x.facing_thickness_m() - x.stiffener_thickness_m();
  } else {
    d.core_thickness_m = x.height_m() - 2 * x.facing_thickness_m();
  }
  return s;
}

// --------------------------------------------------------------- section

flexmdo::FuselageGeometry to_idl(const domain::FuselageOutline& o, double start_station_m) {
  flexmdo::FuselageGeometry g;
  g.start_station_m(start_station_m);
  g.length_m(o.length_m);
  g.panel_count(o.panel_count);
  g.profile_station_m(o.profile_station_m);
  g.half_width_m(o.half_width_m);
  g.half_height_m(o.half_height_m);
  return g;
}

domain::FuselageOutline from_idl(const flexmdo::FuselageGeometry& g) {
  domain::FuselageOutline o;
  o.length_m = g.length_m();
  o.panel_count = g.panel_count();
  o.profile_station_m = g.profile_station_m();
  o.half_width_m = g.half_width_m();
  o.half_height_m = g.half_height_m();
  return o;
}

flexmdo::RootLoadCase to_idl(const domain::InternalLoads& l, const std::string& case_name, double station_m) {
  flexmdo::RootLoadCase x;
  x.load_case_name(case_name);
  x.station_m(station_m);
  x.axial_x_N(l.fx_N);
  x.shear_y_N(l.fy_N);
  x.shear_z_N(l.fz_N);
  x.torsion_x_N_m(l.mx_N_m);
  x.bending_moment_y_N_m(l.my_N_m);
  x.bending_moment_z_N_m(l.mz_N_m);
  return x;
}

domain::InternalLoads from_idl(const flexmdo::RootLoadCase& x) {
  return {x.axial_x_N(), x.shear_y_N(), x.shear_z_N(), x.torsion_x_N_m(), x.bending_moment_y_N_m(),
          x.bending_moment_z_N_m()};
}

// ----------------------------------------------------------------- loads

flexmdo::StationLoads to_idl(const domain::InternalLoads& l, double station_m) {
  flexmdo::StationLoads s;
  s.station_m(station_m);
  s.shear_x_N(l.fx_N);
  s.shear_y_N(l.fy_N);
  s.shear_z_N(l.fz_N);
  s.torsion_N_m(l.mx_N_m);
  s.bending_moment_y_N_m(l.my_N_m);
  s.bending_moment_z_N_m(l.mz_N_m);
  return s;
}

domain::InternalLoads from_idl(const flexmdo::StationLoads& s) {
  return {s.shear_x_N(), s.shear_y_N(), s.shear_z_N(), s.torsion_N_m(), s.bending_moment_y_N_m(),
          s.bending_moment_z_N_m()};
}

flexmdo::LoadQuantity to_idl(domain::LoadComponent c) {
  switch (c) {
    case domain::Fx: return flexmdo::LOAD_SHEAR_X;
    case domain::Fy: return flexmdo::LOAD_SHEAR_Y;
    case domain::Fz: return flexmdo::LOAD_SHEAR_Z;
    case domain::Mx: return flexmdo::LOAD_TORSION;
    case domain::My: return flexmdo::LOAD_BENDING_Y;
    case domain::Mz: break;
  }
  return flexmdo::LOAD_BENDING_Z;
}

domain::LoadComponent from_idl(flexmdo::LoadQuantity q, const std::string& where) {
  static const domain::LoadComponent map[] = {domain::Fx, domain::Fy, domain::Fz, domain::My, domain::Mz, domain::Mx};
  return map[checked(q, 5, where)];
}

}  // namespace flexmdo::translate
