#include "flexmdo/translate/condensation.hpp"

#include "flexmdo/util/errors.hpp"

namespace flexmdo::translate {

using condensation::SectionProperties;
using condensation::ShellModelSpec;
using condensation::ShellSection;

namespace {

/// A, D of the equivalent sandwich; transverse shear G_c d^2 / t_c (d the
/// distance between the skins' mid-planes, the sandwich's shear stiffness).
ShellSection section_of(const flexmdo::EquivalentPanel& q, const std::string& where) {
  const std::pair<const char*, double> fields[] = {
      {"skin_thickness_m", q.skin_thickness_m()}, {"core_thickness_m", q.core_thickness_m()},
      {"skin_e1_Pa", q.skin_e1_Pa()}, {"skin_e2_Pa", q.skin_e2_Pa()}, {"skin_g12_Pa", q.skin_g12_Pa()},
      {"core_e1_Pa", q.core_e1_Pa()}, {"core_e2_Pa", q.core_e2_Pa()}, {"core_g12_Pa", q.core_g12_Pa()},
      {"core_g13_Pa", q.core_g13_Pa()}, {"mass_per_area_kg_per_m2", q.mass_per_area_kg_per_m2()}};
  for (const auto& [name, value] : fields) require_positive(where, name, value);
  require_in_range(where, "skin_nu12", q.skin_nu12(), -0.99, 0.99);
  require_in_range(where, "core_nu12", q.core_nu12(), -0.99, 0.99);
  const domain::EquivalentPanel e = from_idl(q);
  ShellSection s;
  s.a = domain::membrane_stiffness(e);
  s.d = domain::bending_stiffness(e);
  const double d = q.core_thickness_m() + q.skin_thickness_m();
  s.transverse_shear_N_per_m = q.core_g13_Pa() * d * d / q.core_thickness_m();
  s.mass_per_area_kg_per_m2 = q.mass_per_area_kg_per_m2();
  return s;
}

}  // namespace

condensation::ShellModelSpec from_idl(const flexmdo::CondensationRequest& r) {
  const std::string who = "CondensationRequest";
  ShellModelSpec s;
  try {
    const auto& g = r.geometry();
    s.outline = from_idl(g);
    s.master_station_m = r.master_station_m();
    s.elements_per_panel = r.elements_across_panel();
    s.max_element_length_m = r.max_element_length_m();
    for (std::size_t i = 0; i < r.sections().size(); ++i) {
      const auto& q = r.sections()[i];
      SectionProperties p;
      p.start_m = q.start_station_m();
      p.end_m = q.start_station_m() + q.frame_pitch_m();
      p.frame_mass_kg = q.frame_mass_kg();
      for (std::size_t k = 0; k < q.panels().size(); ++k) {
        p.panels.push_back(section_of(q.panels()[k], "section " + std::to_string(i + 1) + " panel " + std::to_string(k + 1) +
                                                         " '" + q.panels()[k].panel_id() + "'"));
      }
      s.sections.push_back(std::move(p));
    }
    validate(s);
  } catch (const InvalidInput& e) {
    throw InvalidInput(who + ": " + e.what());
  }
  return s;
}

}  // namespace flexmdo::translate
