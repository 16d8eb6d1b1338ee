#include "flexmdo/translate/loads.hpp"

#include "flexmdo/loads/structure.hpp"
#include "flexmdo/dds/validate.hpp"
#include "flexmdo/loads/bulk_data.hpp"
#include "flexmdo/util/errors.hpp"

namespace flexmdo::translate {

// The loads core's names win over the IDL's of the same name (Beam, Strip, EnvelopePoint).
using loads::AeroMethod;
using loads::Aircraft;
using loads::AnalysisResult;
using loads::Beam;
using loads::StickStructure;
using loads::read_bulk_data_text;
using loads::BeamRole;
using loads::ControlLaw;
using loads::Integrator;
using loads::EnvelopePoint;
using loads::GustCase;
using loads::LinearModel;
using loads::MatrixOverride;
using loads::MonitoringStation;
using loads::Section;
using loads::Strip;

namespace {


flexmdo::StationLoads station_loads(double station, const domain::LoadVector& l) {
  return to_idl(domain::InternalLoads::from(l), station);
}

flexmdo::EnvelopePoint envelope_point(double station, const loads::EnvelopePoint& p,
                                     const std::vector<loads::GustCase>& gusts) {
  flexmdo::EnvelopePoint e;
  e.station_m(station);
  e.quantity(to_idl(static_cast<domain::LoadComponent>(p.quantity)));
  e.is_maximum(p.maximum);
  e.correlated(station_loads(station, p.correlated));
  e.gust_gradient_m(gusts[p.gust].gradient_m);
  e.gust_sign(gusts[p.gust].sign);
  e.time_s(p.time_s);
  e.after_gust(p.after_gust);
  e.load_factor(p.load_factor);
  e.elevator_rad(p.elevator_rad);
  return e;
}

}  // namespace

flexmdo::BeamRole to_idl(loads::BeamRole role) { return static_cast<flexmdo::BeamRole>(static_cast<int>(role)); }

loads::BeamRole from_idl(flexmdo::BeamRole role, const std::string& where) {
  const int v = static_cast<int>(role), last = static_cast<int>(flexmdo::BEAM_VERTICAL_TAIL);
  if (v < 0 || v > last) {
    throw InvalidInput(where + " = " + std::to_string(v) + " is outside [0, " + std::to_string(last) + "]");
  }
  return static_cast<loads::BeamRole>(v);
}

loads::Aircraft from_idl(const flexmdo::LoadsRequest& r) {
  Aircraft a;
  a.name = r.aircraft_name();
  const int roles = static_cast<int>(flexmdo::BEAM_VERTICAL_TAIL);
  for (std::size_t b = 0; b < r.beams().size(); ++b) {
    const auto& in = r.beams()[b];
    if (static_cast<int>(in.role()) < 0 || static_cast<int>(in.role()) > roles) {
      throw InvalidInput("LoadsRequest: beams[" + std::to_string(b) + "].role = " +
                         std::to_string(static_cast<int>(in.role())) + " is outside [0, " + std::to_string(roles) + "]");
    }
    Beam beam;
    beam.name = in.beam_name();
    beam.role = from_idl(in.role());
    beam.attach_m = Eigen::Vector3d(in.attach_x_m(), in.attach_y_m(), in.attach_z_m());
    beam.sweep_rad = in.sweep_rad();
    beam.dihedral_rad = in.dihedral_rad();
    beam.incidence_rad = in.incidence_rad();
    beam.downwash_gradient = in.downwash_gradient();
    beam.rigid = in.rigid();
    for (const auto& p : in.reference_axis_m()) beam.reference_axis_m.emplace_back(p.x_m(), p.y_m(), p.z_m());
    for (int id : in.grids()) beam.grids.push_back(id);
    for (int id : in.caero()) beam.caero.push_back(id);
    for (const auto& s : in.sections()) {
      beam.sections.push_back({s.station_m(), s.mass_kg(), s.cg_offset_y_m(), s.cg_offset_z_m(),
                               s.inertia_xx_kg_m2(), s.inertia_yy_kg_m2(), s.inertia_zz_kg_m2(), s.ei_y_N_m2(),
                               s.ei_z_N_m2(), s.ei_normal_N_m2(), s.gj_N_m2()});
    }
    for (const auto& s : in.strips()) {
      beam.strips.push_back({s.span_station_m(), s.span_width_m(), s.chord_m(), s.lift_slope_per_rad(), s.cl0(),
                             s.cm0(), s.cd0(), s.ref_axis_chord_fraction(), s.control_effectiveness()});
    }
    a.beams.push_back(std::move(beam));
  }
  a.flight = {r.flight().true_airspeed_m_per_s(), r.flight().altitude_m(), r.flight().air_density_kg_per_m3(),
              r.flight().thrust_line_z_m()};
  const auto& g = r.gust();
  a.gust.gradients_m = g.gradients_m();
  a.gust.up_and_down = g.up_and_down();
  a.gust.design_velocity_eas_m_per_s = g.design_velocity_eas_m_per_s();
  a.gust.max_landing_mass_kg = g.max_landing_mass_kg();
  a.gust.max_takeoff_mass_kg = g.max_takeoff_mass_kg();
  a.gust.max_zero_fuel_mass_kg = g.max_zero_fuel_mass_kg();
  a.gust.max_operating_altitude_m = g.max_operating_altitude_m();
  a.gust.duration_s = g.duration_s();
  const auto& o = r.options();
  a.options.time_span_s = o.time_span_s();
  a.options.output_rate_hz = o.output_rate_hz();
  a.options.structural_damping_ratio = o.structural_damping_ratio();
  a.options.cvode_relative_tolerance = o.cvode_relative_tolerance();
  a.options.cvode_absolute_tolerance = o.cvode_absolute_tolerance();
  a.options.integrator = o.discrete_integrator() ? Integrator::Discrete : Integrator::Cvode;
  a.options.lqr_state_weight = o.lqr_state_weight();
  a.options.lqr_control_weight = o.lqr_control_weight();
  a.options.control_law = o.lqr_enabled() ? ControlLaw::Lqr : ControlLaw::None;
  a.options.include_elastic = o.include_elastic();
  a.options.penetration_delay = o.penetration_delay();
  if (o.elastic_mode_count() < 0) {
    throw InvalidInput("LoadsRequest: options.elastic_mode_count = " + std::to_string(o.elastic_mode_count()) +
                       " must be >= 0 (0: every mode up to options.mode_cutoff_frequency_hz)");
  }
  a.options.elastic_mode_count = o.elastic_mode_count();
  a.options.force_summation_check = o.force_summation_check();
  a.options.mode_cutoff_frequency_hz = o.mode_cutoff_frequency_hz();
  a.options.stability_tolerance_per_s = o.stability_tolerance_per_s();
  a.options.fixed_control_loads = o.fixed_control_loads();
  for (const auto& m : r.monitoring_stations()) {
    a.monitoring_stations.push_back({m.name(), m.beam_name(), m.station_m(), m.body_axes()});
  }
  const auto& aero = r.aerodynamics();
  if (aero.method() != flexmdo::AERO_STRIP && aero.method() != flexmdo::AERO_VORTEX_LATTICE) {
    throw InvalidInput("LoadsRequest: aerodynamics.method = " + std::to_string(static_cast<int>(aero.method())) +
                       " is neither AERO_STRIP (0) nor AERO_VORTEX_LATTICE (1)");
  }
  a.aerodynamics.method = aero.method() == flexmdo::AERO_VORTEX_LATTICE ? AeroMethod::VortexLattice : AeroMethod::Strip;
  a.aerodynamics.chordwise_panels = aero.chordwise_panels();
  a.aerodynamics.spanwise_panels_per_strip = aero.spanwise_panels_per_strip();
  a.aerodynamics.carry_through = aero.carry_through();
  a.aerodynamics.unsteady = aero.unsteady();
  if (!r.nastran_bulk_data().empty()) {
    StickStructure st;
    st.model = read_bulk_data_text(r.nastran_bulk_data(), "LoadsRequest.nastran_bulk_data");
    st.reference_grid = r.reference_grid();
    a.stick = std::move(st);
  }
  if (!r.aft_fuselage_override().empty()) {
    const auto& m = r.aft_fuselage_override()[0];
    dds::validate_structural_matrices(m, "LoadsRequest.aft_fuselage_override[0]");
    MatrixOverride ov = from_idl(m, "LoadsRequest.aft_fuselage_override[0]");
    if (ov.source.empty()) ov.source = "override";
    a.aft_fuselage_override = std::move(ov);
  }
  try {
    validate(a);
    if (a.aft_fuselage_override) LinearModel check(a);  // labels against the beam's stations
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    throw InvalidInput(what.rfind("LoadsRequest", 0) == 0 ? what : "LoadsRequest: " + what);
  }
  return a;
}

flexmdo::LoadsRequest to_idl(const loads::Aircraft& a) {
  flexmdo::LoadsRequest r;
  r.aircraft_name(a.name);
  for (const auto& beam : a.beams) {
    flexmdo::Beam b;
    b.beam_name(beam.name);
    b.role(to_idl(beam.role));
    b.attach_x_m(beam.attach_m.x());
    b.attach_y_m(beam.attach_m.y());
    b.attach_z_m(beam.attach_m.z());
    b.sweep_rad(beam.sweep_rad);
    b.dihedral_rad(beam.dihedral_rad);
    b.incidence_rad(beam.incidence_rad);
    b.downwash_gradient(beam.downwash_gradient);
    b.rigid(beam.rigid);
    for (const auto& p : beam.reference_axis_m) {
      flexmdo::BodyPoint x;
      x.x_m(p.x());
      x.y_m(p.y());
      x.z_m(p.z());
      b.reference_axis_m().push_back(x);
    }
    for (int id : beam.grids) b.grids().push_back(id);
    for (int id : beam.caero) b.caero().push_back(id);
    for (const auto& s : beam.sections) {
      flexmdo::BeamSection x;
      x.station_m(s.station_m);
      x.mass_kg(s.mass_kg);
      x.cg_offset_y_m(s.cg_offset_y_m);
      x.cg_offset_z_m(s.cg_offset_z_m);
      x.inertia_xx_kg_m2(s.inertia_xx_kg_m2);
      x.inertia_yy_kg_m2(s.inertia_yy_kg_m2);
      x.inertia_zz_kg_m2(s.inertia_zz_kg_m2);
      x.ei_y_N_m2(s.ei_y_N_m2);
      x.ei_z_N_m2(s.ei_z_N_m2);
      x.ei_normal_N_m2(s.ei_normal_N_m2);
      x.gj_N_m2(s.gj_N_m2);
      b.sections().push_back(x);
    }
    for (const auto& s : beam.strips) {
      flexmdo::AeroStrip x;
      x.span_station_m(s.span_station_m);
      x.span_width_m(s.span_width_m);
      x.chord_m(s.chord_m);
      x.lift_slope_per_rad(s.lift_slope_per_rad);
      x.cl0(s.cl0);
      x.cm0(s.cm0);
      x.cd0(s.cd0);
      x.ref_axis_chord_fraction(s.ref_axis_chord_fraction);
      x.control_effectiveness(s.control_effectiveness);
      b.strips().push_back(x);
    }
    r.beams().push_back(b);
  }
  r.flight().true_airspeed_m_per_s(a.flight.true_airspeed_m_per_s);
  r.flight().altitude_m(a.flight.altitude_m);
  r.flight().air_density_kg_per_m3(a.flight.air_density_kg_per_m3);
  r.flight().thrust_line_z_m(a.flight.thrust_line_z_m);
  r.gust().gradients_m(a.gust.gradients_m);
  r.gust().up_and_down(a.gust.up_and_down);
  r.gust().design_velocity_eas_m_per_s(a.gust.design_velocity_eas_m_per_s);
  r.gust().max_landing_mass_kg(a.gust.max_landing_mass_kg);
  r.gust().max_takeoff_mass_kg(a.gust.max_takeoff_mass_kg);
  r.gust().max_zero_fuel_mass_kg(a.gust.max_zero_fuel_mass_kg);
  r.gust().max_operating_altitude_m(a.gust.max_operating_altitude_m);
  r.gust().duration_s(a.gust.duration_s);
  auto& o = r.options();
  o.time_span_s(a.options.time_span_s);
  o.output_rate_hz(a.options.output_rate_hz);
  o.structural_damping_ratio(a.options.structural_damping_ratio);
  o.cvode_relative_tolerance(a.options.cvode_relative_tolerance);
  o.cvode_absolute_tolerance(a.options.cvode_absolute_tolerance);
  o.discrete_integrator(a.options.integrator == Integrator::Discrete);
  o.lqr_state_weight(a.options.lqr_state_weight);
  o.lqr_control_weight(a.options.lqr_control_weight);
  o.lqr_enabled(a.options.control_law == ControlLaw::Lqr);
  o.include_elastic(a.options.include_elastic);
  o.penetration_delay(a.options.penetration_delay);
  o.elastic_mode_count(a.options.elastic_mode_count);
  o.force_summation_check(a.options.force_summation_check);
  o.mode_cutoff_frequency_hz(a.options.mode_cutoff_frequency_hz);
  o.stability_tolerance_per_s(a.options.stability_tolerance_per_s);
  o.fixed_control_loads(a.options.fixed_control_loads);
  r.aerodynamics().method(a.aerodynamics.method == AeroMethod::VortexLattice ? flexmdo::AERO_VORTEX_LATTICE
                                                                             : flexmdo::AERO_STRIP);
  r.aerodynamics().chordwise_panels(a.aerodynamics.chordwise_panels);
  r.aerodynamics().spanwise_panels_per_strip(a.aerodynamics.spanwise_panels_per_strip);
  r.aerodynamics().carry_through(a.aerodynamics.carry_through);
  r.aerodynamics().unsteady(a.aerodynamics.unsteady);
  for (const auto& m : a.monitoring_stations) {
    flexmdo::MonitoringStationSpec x;
    x.name(m.name);
    x.beam_name(m.beam);
    x.station_m(m.station_m);
    x.body_axes(m.body_axes);
    r.monitoring_stations().push_back(x);
  }
  if (a.aft_fuselage_override) r.aft_fuselage_override().push_back(to_idl(*a.aft_fuselage_override));
  if (a.stick) {
    // The deck as read, written back whole (INCLUDEs resolved).
    r.nastran_bulk_data(loads::write_bulk_data(a.stick->model));
    r.reference_grid(a.stick->reference_grid);
  }
  return r;
}

flexmdo::LoadSet to_idl(const loads::Aircraft& a, const loads::AnalysisResult& r, const std::string& study,
                        int iteration) {
  flexmdo::LoadSet s;
  s.study_id(study);
  s.outer_iteration(iteration);
  s.aircraft_name(a.name);
  s.trim().angle_of_attack_rad(r.trim.angle_of_attack_rad);
  s.trim().elevator_rad(r.trim.elevator_rad);
  s.trim().thrust_N(r.trim.thrust_N);
  s.trim().residual_norm(r.trim.residual_norm);
  for (const auto& m : r.free_modes) if (m.frequency_hz > 0.05) s.frequencies_hz().push_back(m.frequency_hz);
  s.stable(r.stability.stable);
  s.max_real_eigenvalue_per_s(r.stability.max_real_part_per_s);
  s.aft_fuselage_matrices_source(r.aft_fuselage_source);
  s.aerodynamic_method(r.state_space.aerodynamics);
  // Stations in model order: beams one after the other.
  std::size_t st = 0;
  for (std::size_t b = 0; b < a.beams.size(); ++b) {
    flexmdo::ComponentLoads c;
    c.beam_name(a.beams[b].name);
    c.role(to_idl(a.beams[b].role));
    for (std::size_t i = 0; i < a.beams[b].sections.size(); ++i, ++st) {
      const double station = a.beams[b].sections[i].station_m;
      c.static_loads().push_back(station_loads(station, r.trim.loads[st]));
      for (const auto& p : r.envelope[st].points) {
        if (p.gust >= 0) c.envelope().push_back(envelope_point(station, p, r.gusts));
      }
    }
    s.components().push_back(c);
  }
  for (std::size_t g = 0; g < r.gusts.size(); ++g) {
    flexmdo::GustSummary x;
    x.gust_gradient_m(r.gusts[g].gradient_m);
    x.gust_sign(r.gusts[g].sign);
    x.amplitude_tas_m_per_s(r.gusts[g].amplitude_tas_m_per_s);
    x.load_factor_max(r.motions[g].load_factor_max);
    x.load_factor_min(r.motions[g].load_factor_min);
    x.elevator_max_rad(r.motions[g].elevator_max_rad);
    x.elevator_min_rad(r.motions[g].elevator_min_rad);
    s.gusts().push_back(x);
  }
  for (const auto& m : r.monitoring) {
    flexmdo::MonitoringLoads x;
    x.name(m.station.name);
    x.beam_name(m.station.beam);
    x.station_m(m.station.station_m);
    x.body_axes(m.station.body_axes);
    x.static_loads(station_loads(m.station.station_m, m.static_loads));
    for (const auto& p : m.envelope.points) {
      if (p.gust >= 0) x.envelope().push_back(envelope_point(m.station.station_m, p, r.gusts));
    }
    s.monitoring().push_back(x);
  }
  return s;
}

}  // namespace flexmdo::translate
