#include "flexmdo/translate/section.hpp"

#include "flexmdo/util/errors.hpp"

namespace flexmdo::translate {

// The section core's names win over the IDL's of the same name (SectionResult, FrameModel).
using section::FrameModel;
using section::InternalLoads;
using section::LoadTableBuilder;
using section::SectionJob;
using section::SectionOptions;
using section::SectionResult;

flexmdo::FrameModel to_idl(section::FrameModel m) {
  switch (m) {
    case FrameModel::None: return flexmdo::FRAME_NONE;
    case FrameModel::Shanley: return flexmdo::FRAME_SHANLEY;
    case FrameModel::FixedMass: return flexmdo::FRAME_FIXED_MASS;
  }
  return flexmdo::FRAME_NONE;
}

section::FrameModel from_idl(flexmdo::FrameModel m, const std::string& where) {
  const int v = static_cast<int>(m);
  require_in_range("SectionRequest", where, v, 0, 2);  // "SectionRequest::frame_model = 3 ..."
  return v == 0 ? FrameModel::None : v == 1 ? FrameModel::Shanley : FrameModel::FixedMass;
}

flexmdo::SectionRequest to_idl(const section::SectionJob& job) {
  flexmdo::SectionRequest r;
  r.geometry(to_idl(job.outline, 0.0));
  for (const auto& c : job.loads.cases) {
    for (std::size_t i = 0; i < job.loads.station_m.size(); ++i) {
      r.load_cases().push_back(to_idl(c.at_station[i], c.name, job.loads.station_m[i]));
    }
  }
  const SectionOptions& o = job.options;
  r.concept(to_idl(o.concept));
  r.ply(to_idl(o.ply));
  r.core(to_idl(o.core));
  r.min_frame_pitch_m(o.min_frame_pitch_m);
  r.max_frame_pitch_m(o.max_frame_pitch_m);
  r.frame_model(to_idl(o.frame.model));
  r.frame_mass_kg(o.frame.fixed_mass_kg);
  r.shanley_coefficient(o.frame.shanley_coefficient);
  r.frame_depth_m(o.frame.depth_m);
  r.frame_web_thickness_m(o.frame.web_thickness_m);
  r.frame_modulus_Pa(o.frame.modulus_Pa);
  r.frame_density_kg_per_m3(o.frame.density_kg_per_m3);
  r.safety_factor(job.safety_factor);
  r.scan_points(o.scan_points);
  r.refine_evaluations(o.refine_evaluations);
  r.pitch_tolerance_m(o.pitch_tolerance_m);
  r.tie_tolerance(o.tie_tolerance);
  r.max_stiffness_iterations(o.max_stiffness_iterations);
  r.stiffness_tolerance(o.stiffness_tolerance);
  r.preferred_frame_pitch_m(o.preferred_frame_pitch_m);
  r.preferred_pitch_tolerance(o.preferred_pitch_tolerance);
  r.keep_preferred_layout(o.keep_preferred_layout);
  return r;
}

section::SectionJob from_idl(const flexmdo::SectionRequest& r) {
  SectionJob job;
  const std::string who = "SectionRequest";
  try {
    job.outline = from_idl(r.geometry());
    validate(job.outline);
    LoadTableBuilder b("in the request");
    for (const auto& c : r.load_cases()) b.add(c.station_m(), c.load_case_name(), from_idl(c));
    job.loads = b.finish();
    SectionOptions& o = job.options;
    o.concept = from_idl(r.concept(), "concept");
    o.ply = from_idl(r.ply());
    o.core = from_idl(r.core());
    o.min_frame_pitch_m = r.min_frame_pitch_m();
    o.max_frame_pitch_m = r.max_frame_pitch_m();
    o.frame.model = from_idl(r.frame_model());
    o.frame.fixed_mass_kg = r.frame_mass_kg();
    o.frame.shanley_coefficient = r.shanley_coefficient();
    o.frame.depth_m = r.frame_depth_m();
    o.frame.web_thickness_m = r.frame_web_thickness_m();
    o.frame.modulus_Pa = r.frame_modulus_Pa();
    o.frame.density_kg_per_m3 = r.frame_density_kg_per_m3();
    job.safety_factor = r.safety_factor();
    require_in_range("SectionRequest", "safety_factor", job.safety_factor, 1.0, 5.0);
    o.scan_points = r.scan_points();
    o.refine_evaluations = r.refine_evaluations();
    o.pitch_tolerance_m = r.pitch_tolerance_m();
    o.tie_tolerance = r.tie_tolerance();
    o.max_stiffness_iterations = r.max_stiffness_iterations();
    o.stiffness_tolerance = r.stiffness_tolerance();
    o.preferred_frame_pitch_m = r.preferred_frame_pitch_m();
    o.preferred_pitch_tolerance = r.preferred_pitch_tolerance();
    o.keep_preferred_layout = r.keep_preferred_layout();
    validate(o);
    validate(job.loads, job.outline.length_m);
  } catch (const InvalidInput& e) {
    throw InvalidInput(who + ": " + e.what());
  }
  return job;
}

flexmdo::SectionDesign to_idl(const section::SectionLoopResult& result) {
  flexmdo::SectionDesign d;
  d.concept(to_idl(result.concept));
  d.feasible(result.feasible);
  d.message(result.message);
  d.total_mass_kg(result.total_mass_kg);
  d.panels_sized(static_cast<unsigned long long>(result.panels_sized));
  d.panel_batches(static_cast<unsigned long long>(result.batches));
  d.wall_time_s(result.wall_time_s);
  for (const auto& s : result.sections) {
    flexmdo::SectionResult x;
    x.section_index(s.index);
    x.start_station_m(s.start_station_m);
    x.frame_pitch_m(s.frame_pitch_m);
    x.mass_per_length_kg_per_m(s.mass_per_length_kg_per_m);
    x.panel_mass_per_length_kg_per_m(s.panel_mass_per_length_kg_per_m);
    x.mass_kg(s.mass_kg);
    x.frame_mass_kg(s.frame_mass_kg);
    x.frame_required_ei_N_m2(s.frame.required_ei_N_m2);
    x.half_width_m(s.half_width_m);
    x.half_height_m(s.half_height_m);
    x.feasible(s.feasible);
    x.limiting(s.limiting);
    x.pitch_evaluations(s.pitch_evaluations);
    x.pitch_searched(s.pitch_searched);
    x.stiffness_iterations(s.stiffness_iterations);
    for (const auto& l : s.root_loads) x.root_loads().push_back(to_idl(l.loads, l.name, s.start_station_m));
    for (std::size_t i = 0; i < s.panels.size(); ++i) {
      const auto& p = s.panels[i];
      domain::PanelSpec spec;
      spec.id = p.sized.design.id;
      spec.width_m = p.width_m;
      spec.frame_pitch_m = s.frame_pitch_m;
      spec.load_cases = p.load_cases;
      x.panel_specs().push_back(to_idl(spec, result.concept));
      const auto& pd = p.sized.design;
      // height = t1 + t2 + web height (docs/panel.md)
      const double stiffener_thickness_m =
          p.sized.stiffened ? pd.height_m - pd.facing_thickness_m - p.sized.geometry.web_height_m : 0.0;
      x.panels().push_back(to_idl(p.sized, stiffener_thickness_m));
    }
    d.sections().push_back(x);
  }
  return d;
}

}  // namespace flexmdo::translate
