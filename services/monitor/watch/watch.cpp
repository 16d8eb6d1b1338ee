#include "watch.hpp"

#include "flexmdo/domain/loads.hpp"

#include <cmath>
#include <cstdio>

namespace flexmdo::watch {

namespace {

std::string printf_text(const char* format, double v) {
  char s[64];
  std::snprintf(s, sizeof s, format, v);
  return s;
}

// Four significant digits in thousands: 208.6, 54.93, 1.234, 0.012.
std::string thousands(double v) {
  const double k = v / 1e3, a = std::abs(k);
  const char* format = a >= 1000 ? "%.0f" : a >= 100 ? "%.1f" : a >= 10 ? "%.2f" : "%.3f";
  std::string s = printf_text(format, k);
  return s == "-0.000" || s == "-0.0" || s == "-0.00" || s == "-0" ? s.substr(1) : s;
}

}  // namespace

std::string force_text(double v) { return thousands(v) + " kN"; }
std::string moment_text(double v) { return thousands(v) + " kN m"; }
std::string mass_text(double v) { return printf_text("%.2f kg", v); }
std::string frequency_text(double v) { return printf_text("%.3f Hz", v); }
std::string length_text(double v) { return printf_text("%.3f m", v); }
std::string seconds_text(double v) { return printf_text("%.1f s", v); }
std::string change_text(double v) { return printf_text("%.2e", v); }

std::string load_text(const std::string& key, double v) {
  const bool moment = key.size() > 4 && key.compare(key.size() - 4, 4, "_N_m") == 0;
  return moment ? moment_text(v) : force_text(v);
}

std::string gust_text(double gradient_m, double sign, double time_s) {
  char s[96];
  std::snprintf(s, sizeof s, "H %g m %s at %.2f s", gradient_m, sign >= 0 ? "up" : "down", time_s);
  return s;
}

const char* state_name(flexmdo::ServiceState s) {
  switch (s) {
    case flexmdo::SERVICE_STARTING: return "starting";
    case flexmdo::SERVICE_IDLE: return "idle";
    case flexmdo::SERVICE_BUSY: return "busy";
    case flexmdo::SERVICE_STOPPING: return "stopping";
    case flexmdo::SERVICE_STALLED: return "stalled";
  }
  return "?";
}

nlohmann::json to_json(const flexmdo::ServiceStatus& s) {
  return {{"instance_id", s.instance_id()}, {"service_kind", s.service_kind()}, {"implementation", s.implementation()},
          {"version", s.version()}, {"host", s.host()}, {"pid", s.pid()}, {"state", state_name(s.state())},
          {"queue_length", s.queue_length()}, {"requests_served", s.requests_served()},
          {"requests_failed", s.requests_failed()}, {"lease_s", s.lease_s()}, {"request_topic", s.request_topic()},
          {"time_stamp_unix_ns", s.time_stamp_unix_ns()}};
}

nlohmann::json to_json(const flexmdo::StudyProgress& p) {
  return {{"study_id", p.study_id()}, {"outer_iteration", p.outer_iteration()}, {"discipline", p.discipline()},
          {"phase", p.phase()}, {"sections_done", p.sections_done()}, {"sections_total", p.sections_total()},
          {"elapsed_s", p.elapsed_s()}, {"finished", p.finished()}, {"verdict", p.verdict()},
          {"time_stamp_unix_ns", p.time_stamp_unix_ns()}};
}

nlohmann::json to_json(const flexmdo::StudySummary& s) {
  nlohmann::json j = {{"study_id", s.study_id()}, {"case_name", s.case_name()}, {"finished", s.finished()},
                      {"verdict", s.verdict()}, {"elapsed_s", s.elapsed_s()},
                      {"time_stamp_unix_ns", s.time_stamp_unix_ns()}, {"concepts", nlohmann::json::array()}};
  for (const auto& c : s.concepts()) {
    nlohmann::json cj = {{"concept", c.concept()}, {"verdict", c.verdict()}, {"message", c.message()},
                         {"iterations", nlohmann::json::array()}};
    for (const auto& i : c.iterations()) {
      nlohmann::json ij = {{"outer_iteration", i.outer_iteration()},
                           {"structural_mass_kg", i.structural_mass_kg()},
                           {"structural_mass", mass_text(i.structural_mass_kg())},
                           {"root_bending_moment_y_N_m", i.root_bending_moment_y_N_m()},
                           {"root_bending_moment_y", moment_text(i.root_bending_moment_y_N_m())},
                           {"root_shear_z_N", i.root_shear_z_N()},
                           {"root_shear_z", force_text(i.root_shear_z_N())},
                           {"root_axial_N", i.root_axial_N()},
                           {"root_axial", force_text(i.root_axial_N())},
                           {"mass_change", i.mass_change()},
                           {"root_load_change", i.root_load_change()},
                           {"converged", i.converged()},
                           {"stable", i.stable()},
                           {"convergence", i.convergence()},
                           {"frequencies_hz", i.frequencies_hz()},
                           {"sections", nlohmann::json::array()}};
      for (const auto& x : i.sections()) {
        ij["sections"].push_back({{"section", x.section_index()}, {"start_station_m", x.start_station_m()},
                                  {"length_m", x.length_m()}, {"length", length_text(x.length_m())},
                                  {"mass_per_length_kg_per_m", x.mass_per_length_kg_per_m()},
                                  {"half_width_m", x.half_width_m()}, {"half_height_m", x.half_height_m()},
                                  {"feasible", x.feasible()}, {"limiting", x.limiting()}});
      }
      cj["iterations"].push_back(std::move(ij));
    }
    j["concepts"].push_back(std::move(cj));
  }
  return j;
}

std::string progress_text(const nlohmann::json& p) {
  std::string line = "study '" + p.value("study_id", "") + "'";
  const int iteration = p.value("outer_iteration", -1);
  if (iteration >= 0) line += " iteration " + std::to_string(iteration);
  line += ": " + p.value("discipline", "") + ", " + p.value("phase", "");
  const int done = p.value("sections_done", 0), total = p.value("sections_total", -1);
  if (done > 0 || total > 0) {
    line += " (" + std::to_string(done) + (total > 0 ? "/" + std::to_string(total) : "") + " sections)";
  }
  line += " at " + seconds_text(p.value("elapsed_s", 0.0));
  if (p.value("finished", false)) line += ": " + p.value("verdict", "");
  return line;
}

nlohmann::json root_loads(const nlohmann::json& set) {
  nlohmann::json out = nlohmann::json::array();
  if (!set.contains("components")) return out;
  for (const auto& c : set["components"]) {
    if (!c.contains("static") || c["static"].empty()) continue;
    const auto& root = c["static"][0];
    const double station = root.value("station_m", 0.0);
    nlohmann::json r = {{"beam", c.value("beam", "")}, {"role", c.value("role", "")}, {"station_m", station}};
    for (const char* key : domain::kLoadKey) {
      const double v = root.value(key, 0.0);
      r["static"][key] = {{"value", v}, {"text", load_text(key, v)}};
    }
    if (c.contains("envelope")) {
      for (const auto& e : c["envelope"]) {
        if (e.value("station_m", 0.0) != station) continue;
        const std::string key = e.value("quantity", ""), side = e.value("extreme", "");
        if (key.empty() || (side != "max" && side != "min")) continue;
        const double v = e["correlated"].value(key, 0.0);
        const double h = e.value("gust_gradient_m", 0.0), sign = e.value("gust_sign", 1.0), t = e.value("time_s", 0.0);
        r[side][key] = {{"value", v},       {"text", load_text(key, v)}, {"gust_gradient_m", h},
                        {"gust_sign", sign}, {"time_s", t},               {"gust", gust_text(h, sign, t)}};
      }
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::string load_set_text(const nlohmann::json& set) {
  char head[512];
  std::snprintf(head, sizeof head,
                "load set: study '%s' iteration %d, aircraft %s, %s (max real eigenvalue %.3f 1/s), aft fuselage "
                "matrices: %s\n",
                set.value("study_id", "").c_str(), set.value("outer_iteration", 0), set.value("aircraft", "").c_str(),
                set.value("stable", false) ? "stable" : "UNSTABLE", set.value("max_real_eigenvalue_per_s", 0.0),
                set.value("aft_fuselage_matrices_source", "").c_str());
  std::string out = head;
  const char* my = "bending_moment_y_N_m";
  for (const auto& r : root_loads(set)) {
    auto text = [&](const char* side, const char* key) {
      return r.contains(side) && r[side].contains(key) ? r[side][key]["text"].get<std::string>() : std::string("-");
    };
    auto gust = [&](const char* side, const char* key) {
      return r.contains(side) && r[side].contains(key) ? r[side][key]["gust"].get<std::string>() : std::string("-");
    };
    char line[768];
    std::snprintf(line, sizeof line, "  %-22s root: My 1 g %s, envelope [%s, %s] (min %s, max %s), Sz [%s, %s], T [%s, %s]\n",
                  r.value("beam", "").c_str(), r["static"][my]["text"].get<std::string>().c_str(),
                  text("min", my).c_str(), text("max", my).c_str(), gust("min", my).c_str(), gust("max", my).c_str(),
                  text("min", "shear_z_N").c_str(), text("max", "shear_z_N").c_str(),
                  text("min", "torsion_N_m").c_str(), text("max", "torsion_N_m").c_str());
    out += line;
  }
  return out;
}

}  // namespace flexmdo::watch
