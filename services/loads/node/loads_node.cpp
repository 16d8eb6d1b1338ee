#include "loads_node.hpp"

#include "flexmdo/translate/idl.hpp"

#include "flexmdo/util/csv.hpp"
#include "flexmdo/dds/validate.hpp"
#include "flexmdo/util/errors.hpp"
#include "flexmdo/util/matrix_market.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>

namespace flexmdo::loads {

namespace {

constexpr const auto& kQuantity = domain::kLoadKey;

flexmdo::BeamRole to_idl(BeamRole r) { return static_cast<flexmdo::BeamRole>(static_cast<int>(r)); }
BeamRole from_idl(flexmdo::BeamRole r) { return static_cast<BeamRole>(static_cast<int>(r)); }

flexmdo::StationLoads station_loads(double station, const LoadVector& l) {
  return translate::to_idl(domain::InternalLoads::from(l), station);
}

flexmdo::EnvelopePoint envelope_point(double station, const EnvelopePoint& p, const std::vector<GustCase>& gusts) {
  flexmdo::EnvelopePoint e;
  e.station_m(station);
  e.quantity(translate::to_idl(static_cast<domain::LoadComponent>(p.quantity)));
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

Aircraft from_request(const flexmdo::LoadsRequest& r) {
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
  if (!r.aft_fuselage_override().empty()) {
    const auto& m = r.aft_fuselage_override()[0];
    dds::validate_structural_matrices(m, "LoadsRequest.aft_fuselage_override[0]");
    MatrixOverride ov = translate::from_idl(m, "LoadsRequest.aft_fuselage_override[0]");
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

flexmdo::LoadsRequest to_request(const Aircraft& a) {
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
  if (a.aft_fuselage_override) r.aft_fuselage_override().push_back(translate::to_idl(*a.aft_fuselage_override));
  return r;
}

flexmdo::LoadSet to_load_set(const Aircraft& a, const AnalysisResult& r, const std::string& study, int iteration) {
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

void fill_reply(const Aircraft& a, const AnalysisResult& r, const std::string& study, int iteration,
                flexmdo::LoadsReply& reply) {
  reply.load_set(to_load_set(a, r, study, iteration));
  reply.aft_root_histories().clear();
  const auto aft = std::find_if(a.beams.begin(), a.beams.end(),
                                [](const Beam& b) { return b.role == BeamRole::AftFuselage; });
  if (aft == a.beams.end() || r.time_s.empty()) return;
  const auto b = static_cast<std::size_t>(aft - a.beams.begin());
  std::size_t root = 0;  // the aft root's station index in model order
  for (std::size_t k = 0; k < b; ++k) root += a.beams[k].sections.size();
  std::vector<int> gusts;
  for (const auto& p : r.envelope[root].points) {
    if (p.gust >= 0 && std::find(gusts.begin(), gusts.end(), p.gust) == gusts.end()) gusts.push_back(p.gust);
  }
  std::sort(gusts.begin(), gusts.end());
  const std::size_t n = r.time_s.size();
  const std::size_t stride = (n + 999) / 1000;
  for (int g : gusts) {
    flexmdo::RootHistory h;
    h.gust_gradient_m(r.gusts[g].gradient_m);
    h.gust_sign(r.gusts[g].sign);
    const Eigen::MatrixXd& m = r.root_histories[g][b];
    for (std::size_t t = 0; t < n; t += stride) {
      h.time_s().push_back(r.time_s[t]);
      h.increments().push_back(station_loads(0.0, m.row(static_cast<Eigen::Index>(t)).transpose()));
    }
    reply.aft_root_histories().push_back(std::move(h));
  }
}

nlohmann::json to_json(const flexmdo::LoadSet& set) {
  auto loads = [](const flexmdo::StationLoads& l) {
    nlohmann::json j = {{"station_m", l.station_m()}};
    const domain::InternalLoads v = translate::from_idl(l);
    for (int c = 0; c < domain::kLoadComponents; ++c) j[kQuantity[c]] = v[static_cast<domain::LoadComponent>(c)];
    return j;
  };
  nlohmann::json j = {{"study_id", set.study_id()},
                      {"outer_iteration", set.outer_iteration()},
                      {"aircraft", set.aircraft_name()},
                      {"trim", {{"angle_of_attack_rad", set.trim().angle_of_attack_rad()},
                                {"elevator_rad", set.trim().elevator_rad()},
                                {"thrust_N", set.trim().thrust_N()},
                                {"residual_norm", set.trim().residual_norm()}}},
                      {"frequencies_hz", set.frequencies_hz()},
                      {"stable", set.stable()},
                      {"max_real_eigenvalue_per_s", set.max_real_eigenvalue_per_s()},
                      {"aft_fuselage_matrices_source", set.aft_fuselage_matrices_source()},
                      {"aerodynamic_method", set.aerodynamic_method()}};
  for (const auto& c : set.components()) {
    nlohmann::json comp = {{"beam", c.beam_name()}, {"role", to_string(from_idl(c.role()))}};
    for (const auto& s : c.static_loads()) comp["static"].push_back(loads(s));
    for (const auto& e : c.envelope()) {
      comp["envelope"].push_back({{"station_m", e.station_m()}, {"quantity", kQuantity[translate::from_idl(e.quantity(), "envelope quantity")]},
                                  {"extreme", e.is_maximum() ? "max" : "min"}, {"correlated", loads(e.correlated())},
                                  {"gust_gradient_m", e.gust_gradient_m()}, {"gust_sign", e.gust_sign()},
                                  {"time_s", e.time_s()}});
    }
    j["components"].push_back(comp);
  }
  return j;
}

namespace {

nlohmann::json envelope_json(const EnvelopePoint& p, const std::vector<GustCase>& gusts) {
  nlohmann::json e = {{"value", p.value},          {"gust_gradient_m", gusts[p.gust].gradient_m},
                      {"gust_sign", gusts[p.gust].sign}, {"time_s", p.time_s},
                      {"after_gust", p.after_gust}, {"load_factor", p.load_factor},
                      {"elevator_deg", p.elevator_rad * 180 / M_PI}};
  for (int q = 0; q < 6; ++q) e["correlated"][kQuantity[q]] = p.correlated(q);
  return e;
}

void put_envelope(nlohmann::json& s, const StationEnvelope& env, const std::vector<GustCase>& gusts) {
  for (const auto& p : env.points) {
    if (p.gust >= 0) s[p.maximum ? "max" : "min"][kQuantity[p.quantity]] = envelope_json(p, gusts);
  }
}

std::string axes_name(const Eigen::Matrix3d& axes) {
  if (axes.isIdentity(1e-12)) return "body (x aft, y starboard, z up)";
  return "beam (x span, y chord aft, z normal)";
}

}  // namespace

nlohmann::json to_json(const Aircraft& a, const AnalysisResult& r) {
  nlohmann::json j;
  j["aircraft"] = a.name;
  j["trim"] = {{"angle_of_attack_deg", r.trim.angle_of_attack_rad * 180 / M_PI},
               {"elevator_deg", r.trim.elevator_rad * 180 / M_PI},
               {"thrust_N", r.trim.thrust_N},
               {"lift_N", r.trim.lift_N},
               {"weight_N", r.trim.weight_N},
               {"residual_norm", r.trim.residual_norm},
               {"root_equilibrium_error", r.max_trim_equilibrium_error}};
  const auto& ss = r.state_space;
  int above = 0;
  double highest = 0;
  for (const auto& m : r.free_modes) {
    if (m.frequency_hz <= 0.05) continue;
    const bool kept = ss.retained_modes > 0 && m.frequency_hz <= ss.highest_retained_hz * (1 + 1e-12);
    if (!kept) ++above;
    highest = std::max(highest, m.frequency_hz);
    j["modes"].push_back({{"frequency_hz", m.frequency_hz}, {"description", m.description}, {"retained", kept}});
  }
  j["mode_selection"] = {{"rule", ss.mode_selection},
                         {"retained", ss.retained_modes},
                         {"highest_retained_hz", ss.highest_retained_hz},
                         {"mode_cutoff_frequency_hz", a.options.mode_cutoff_frequency_hz},
                         {"elastic_mode_count", a.options.elastic_mode_count},
                         {"left_out", above},
                         {"highest_model_hz", highest}};
  const LinearModel::AeroSummary aero = r.aero;
  j["aerodynamics"] = {{"method", ss.aerodynamics}, {"elements", aero.elements}};
  if (ss.aerodynamics == "strip") {
    j["aerodynamics"]["tail_downwash"] = "from the wing's whole lift (rigid, elastic, gust), convected to the tail";
    j["aerodynamics"]["tail_downwash_delay_s"] = aero.tail_downwash_delay_s;
  } else {
    j["aerodynamics"]["chordwise_panels"] = a.aerodynamics.chordwise_panels;
    j["aerodynamics"]["spanwise_panels_per_strip"] = a.aerodynamics.spanwise_panels_per_strip;
    j["aerodynamics"]["carry_through"] = a.aerodynamics.carry_through;
    j["aerodynamics"]["downwash_gradient"] = "not used: the tail's panels see the wing's vortices";
  }
  j["aerodynamics"]["unsteady"] = a.aerodynamics.unsteady;
  j["aerodynamics"]["lift_slope_per_rad"] = aero.lift_slope_per_rad;
  j["aerodynamics"]["reference_area_m2"] = aero.reference_area_m2;
  j["first_wing_bending_hz"] = r.first_wing_bending_hz;
  j["first_fuselage_bending_hz"] = r.first_fuselage_bending_hz;
  j["stability"] = {{"stable", r.stability.stable},
                    {"max_real_part_per_s", r.stability.max_real_part_per_s},
                    {"message", r.stability.message},
                    {"tolerance_per_s", r.stability.tolerance_per_s},
                    {"neutral_eigenvalues", r.stability.neutral_count},
                    {"lqr", r.state_space.lqr},
                    {"riccati_residual", r.state_space.care.residual}};
  for (std::size_t g = 0; g < r.gusts.size(); ++g) {
    const auto& c = r.cvode[g];
    const auto& m = r.motions[g];
    j["gusts"].push_back({{"gradient_m", r.gusts[g].gradient_m},
                          {"sign", r.gusts[g].sign},
                          {"amplitude_tas_m_per_s", r.gusts[g].amplitude_tas_m_per_s},
                          {"load_factor_max", m.load_factor_max},
                          {"load_factor_max_time_s", m.load_factor_max_time_s},
                          {"load_factor_min", m.load_factor_min},
                          {"load_factor_min_time_s", m.load_factor_min_time_s},
                          {"elevator_max_deg", m.elevator_max_rad * 180 / M_PI},
                          {"elevator_min_deg", m.elevator_min_rad * 180 / M_PI},
                          {"cvode", {{"steps", c.steps}, {"rhs_evaluations", c.rhs_evaluations},
                                     {"jacobian_evaluations", c.jacobian_evaluations},
                                     {"error_test_failures", c.error_test_failures},
                                     {"nonlinear_iterations", c.nonlinear_iterations}}}});
  }
  std::size_t st = 0;
  for (const auto& beam : a.beams) {
    nlohmann::json c;
    c["beam"] = beam.name;
    c["role"] = to_string(beam.role);
    c["axes"] = is_fuselage(beam.role) ? "body (x aft, y starboard, z up)" : "beam (x span, y chord aft, z normal)";
    for (std::size_t i = 0; i < beam.sections.size(); ++i, ++st) {
      nlohmann::json s;
      s["station_m"] = beam.sections[i].station_m;
      for (int q = 0; q < 6; ++q) s["static"][kQuantity[q]] = r.trim.loads[st](q);
      put_envelope(s, r.envelope[st], r.gusts);
      if (r.fixed_controls && i == 0) {
        nlohmann::json f;
        put_envelope(f, r.fixed_controls->stations[st], r.gusts);
        s["fixed_controls"] = f;
      }
      c["stations"].push_back(s);
    }
    j["components"].push_back(c);
  }
  if (r.fixed_controls) {
    for (std::size_t g = 0; g < r.gusts.size(); ++g) {
      const auto& m = r.fixed_controls->motions[g];
      j["fixed_controls"]["gusts"].push_back({{"gradient_m", r.gusts[g].gradient_m}, {"sign", r.gusts[g].sign},
                                              {"load_factor_max", m.load_factor_max},
                                              {"load_factor_min", m.load_factor_min}});
    }
  }
  for (const auto& m : r.monitoring) {
    nlohmann::json s = {{"name", m.station.name}, {"beam", m.station.beam}, {"station_m", m.station.station_m},
                        {"axes", axes_name(m.axes)}};
    for (int q = 0; q < 6; ++q) s["static"][kQuantity[q]] = m.static_loads(q);
    put_envelope(s, m.envelope, r.gusts);
    j["monitoring_stations"].push_back(s);
  }
  for (std::size_t b = 0; b < r.force_summation_difference.size(); ++b) {
    j["force_summation_difference"][a.beams[b].name] = r.force_summation_difference[b];
  }
  j["aft_fuselage_matrices_source"] = r.aft_fuselage_source;
  j["wall_time_s"] = r.wall_time_s;
  return j;
}

namespace {

void write_motions(const std::string& path, const std::vector<GustCase>& gusts, const std::vector<double>& time_s,
                   const std::vector<GustMotion>& motions) {
  std::ofstream m(path);
  m << "gust_gradient_m,gust_sign,time_s";
  for (const char* name : kMotionNames) m << "," << name;
  m << "\n" << std::setprecision(8);
  for (std::size_t g = 0; g < gusts.size(); ++g) {
    for (std::size_t t = 0; t < time_s.size(); ++t) {
      m << gusts[g].gradient_m << "," << gusts[g].sign << "," << time_s[t];
      for (int c = 0; c < kMotionCount; ++c) m << "," << motions[g].history(static_cast<Eigen::Index>(t), c);
      m << "\n";
    }
  }
}

}  // namespace

void write_outputs(const std::string& dir, const Aircraft& a, const AnalysisResult& r, bool export_ss) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/loads.json") << to_json(a, r).dump(1) << "\n";
  std::ofstream st(dir + "/static_loads.csv");
  std::ofstream env(dir + "/envelope.csv");
  st << "beam,station_m";
  env << "beam,station_m,quantity,extreme,value,gust_gradient_m,gust_sign,time_s,after_gust,load_factor,elevator_rad";
  for (const char* q : kQuantity) {
    st << "," << q;
    env << ",correlated_" << q;
  }
  st << "\n" << std::setprecision(10);
  env << "\n" << std::setprecision(10);
  std::size_t k = 0;
  for (const auto& beam : a.beams) {
    for (std::size_t i = 0; i < beam.sections.size(); ++i, ++k) {
      st << csv_field(beam.name) << "," << beam.sections[i].station_m;
      for (int q = 0; q < 6; ++q) st << "," << r.trim.loads[k](q);
      st << "\n";
      for (const auto& p : r.envelope[k].points) {
        if (p.gust < 0) continue;
        env << csv_field(beam.name) << "," << beam.sections[i].station_m << "," << kQuantity[p.quantity] << ","
            << (p.maximum ? "max" : "min") << "," << p.value << "," << r.gusts[p.gust].gradient_m << ","
            << r.gusts[p.gust].sign << "," << p.time_s << "," << (p.after_gust ? 1 : 0) << "," << p.load_factor << ","
            << p.elevator_rad;
        for (int q = 0; q < 6; ++q) env << "," << p.correlated(q);
        env << "\n";
      }
    }
  }
  std::ofstream h(dir + "/root_histories.csv");
  h << "gust_gradient_m,gust_sign,time_s";
  for (const auto& beam : a.beams)
    for (const char* q : kQuantity) h << "," << csv_field(beam.name + "_root_d" + q);
  h << "\n" << std::setprecision(8);
  for (std::size_t g = 0; g < r.root_histories.size(); ++g) {
    for (std::size_t t = 0; t < r.time_s.size(); ++t) {
      h << r.gusts[g].gradient_m << "," << r.gusts[g].sign << "," << r.time_s[t];
      for (const auto& m : r.root_histories[g])
        for (int q = 0; q < 6; ++q) h << "," << m(t, q);
      h << "\n";
    }
  }
  write_motions(dir + "/motions.csv", r.gusts, r.time_s, r.motions);
  if (r.fixed_controls) write_motions(dir + "/motions_fixed_controls.csv", r.gusts, r.time_s, r.fixed_controls->motions);
  if (!r.monitoring.empty()) {
    std::ofstream m(dir + "/monitoring_histories.csv");
    m << "gust_gradient_m,gust_sign,time_s";
    for (const auto& s : r.monitoring)
      for (const char* q : kQuantity) m << "," << s.station.name << "_d" << q;
    m << "\n" << std::setprecision(8);
    for (std::size_t g = 0; g < r.gusts.size(); ++g) {
      for (std::size_t t = 0; t < r.time_s.size(); ++t) {
        m << r.gusts[g].gradient_m << "," << r.gusts[g].sign << "," << r.time_s[t];
        for (const auto& s : r.monitoring)
          for (int q = 0; q < 6; ++q) m << "," << s.histories[g](t, q);
        m << "\n";
      }
    }
  }
  if (export_ss) {
    const auto& ss = r.state_space;
    write_matrix_market(dir + "/A.mtx", ss.a, "open-loop state matrix, x' = A x + B_control u + B_gust w; aerodynamics: " +
                                                  ss.aerodynamics);
    write_matrix_market(dir + "/A_closed.mtx", ss.a_closed, "closed loop A - B_control G");
    write_matrix_market(dir + "/B_control.mtx", ss.b_control, "controls: elevator, aileron, rudder [rad], thrust [N]");
    write_matrix_market(dir + "/B_gust.mtx", ss.b_gust, "one column per strip, per m/s of gust (delays in strip_delays.csv)");
    write_matrix_market(dir + "/C_loads.mtx", ss.load_output, "internal-load increments, 6 rows per station");
    write_matrix_market(dir + "/G.mtx", ss.gain, "closed-loop gain, u = -G x");
    write_matrix_market(dir + "/C_load_factor.mtx", Eigen::MatrixXd(ss.nz_acceleration),
                        "n_z - 1 = C_load_factor * (the velocity part of x'); aerodynamics: " + ss.aerodynamics);
    std::ofstream labels(dir + "/state_labels.txt");
    for (const auto& l : ss.state_labels) labels << l << "\n";
    std::ofstream delays(dir + "/strip_delays.csv");
    delays << "strip,delay_s\n";
    for (std::size_t s = 0; s < ss.strip_delays_s.size(); ++s) delays << s << "," << ss.strip_delays_s[s] << "\n";
  }
}

void handle_request(const flexmdo::LoadsRequest& request, flexmdo::LoadsReply& reply, int threads) {
  const Aircraft aircraft = from_request(request);
  const AnalysisResult r = analyze(aircraft, threads);
  fill_reply(aircraft, r, request.header().study_id(), request.header().outer_iteration(), reply);
}

}  // namespace flexmdo::loads
