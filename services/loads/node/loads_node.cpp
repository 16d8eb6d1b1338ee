#include "loads_node.hpp"

#include "flexmdo/translate/loads.hpp"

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

}  // namespace

void fill_reply(const Aircraft& a, const AnalysisResult& r, const std::string& study, int iteration,
                flexmdo::LoadsReply& reply) {
  reply.load_set(translate::to_idl(a, r, study, iteration));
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
      h.increments().push_back(translate::to_idl(domain::InternalLoads::from(m.row(static_cast<Eigen::Index>(t)).transpose()), 0.0));
      if (static_cast<std::size_t>(g) < r.motions.size()) {
        h.load_factor().push_back(r.motions[g].history(static_cast<Eigen::Index>(t), kLoadFactor));
      }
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
    nlohmann::json comp = {{"beam", c.beam_name()}, {"role", to_string(translate::from_idl(c.role(), "LoadSet.components.role"))}};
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
                                     {"nonlinear_iterations", c.nonlinear_iterations},
                                     {"mirror_of_the_opposite_sign", c.mirrored}}}});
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
  const Aircraft aircraft = translate::from_idl(request);
  const AnalysisResult r = analyze(aircraft, threads);
  fill_reply(aircraft, r, request.header().study_id(), request.header().outer_iteration(), reply);
}

}  // namespace flexmdo::loads
