#include "flexmdo/loads/model.hpp"

#include "flexmdo/util/errors.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace flexmdo::loads {

namespace {
const std::map<std::string, BeamRole>& roles() {
  static const std::map<std::string, BeamRole> r = {
      {"fore_fuselage", BeamRole::ForeFuselage},
      {"aft_fuselage", BeamRole::AftFuselage},
      {"left_wing", BeamRole::LeftWing},
      {"right_wing", BeamRole::RightWing},
      {"left_horizontal_tail", BeamRole::LeftHorizontalTail},
      {"right_horizontal_tail", BeamRole::RightHorizontalTail},
      {"vertical_tail", BeamRole::VerticalTail}};
  return r;
}
}  // namespace

const char* to_string(BeamRole role) {
  for (const auto& [name, r] : roles()) {
    if (r == role) return name.c_str();
  }
  return "unknown";
}

const char* to_string(AeroMethod method) {
  return method == AeroMethod::VortexLattice ? "vortex_lattice" : "strip";
}

bool is_fuselage(BeamRole role) {
  return role == BeamRole::ForeFuselage || role == BeamRole::AftFuselage;
}

std::optional<BeamRole> beam_role_from_string(const std::string& text) {
  auto it = roles().find(text);
  if (it == roles().end()) return std::nullopt;
  return it->second;
}

double isa_density_kg_per_m3(double h) {
  require_in_range("ISA", "altitude_m", h, -500.0, 20000.0);
  const double r = 287.05287, g = 9.80665;
  double t, p;
  if (h <= 11000.0) {
    t = 288.15 - 0.0065 * h;
    p = 101325.0 * std::pow(t / 288.15, g / (0.0065 * r));
  } else {
    t = 216.65;
    p = 22632.06 * std::exp(-g * (h - 11000.0) / (r * t));
  }
  return p / (r * t);
}

double air_density(const FlightCondition& f) {
  return f.air_density_kg_per_m3 > 0 ? f.air_density_kg_per_m3 : isa_density_kg_per_m3(f.altitude_m);
}

void validate_monitoring_station(const std::vector<Beam>& beams, const MonitoringStation& m, const std::string& at) {
  const Beam* beam = nullptr;
  std::string known;
  for (const auto& b : beams) {
    known += (known.empty() ? "" : ", ") + b.name;
    if (b.name == m.beam) beam = &b;
  }
  if (beam == nullptr) throw InvalidInput(at + ": beam = '" + m.beam + "' is not a beam of the aircraft; beams: " + known);
  const double length = beam->sections.back().station_m;
  if (!(m.station_m >= 0 && m.station_m < length)) {
    throw InvalidInput(at + ": station_m = " + format_value(m.station_m) + " is outside [0, " + format_value(length) +
                       ") (beam '" + m.beam + "' from its root to before its tip)");
  }
}

std::vector<double> polyline_stations_m(const std::vector<Eigen::Vector3d>& points) {
  std::vector<double> out;
  double s = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (k > 0) s += (points[k] - points[k - 1]).norm();
    out.push_back(s);
  }
  return out;
}

namespace {

std::string point_text(const Eigen::Vector3d& p) {
  return "[" + format_value(p.x()) + ", " + format_value(p.y()) + ", " + format_value(p.z()) + "]";
}

// A polyline reference axis: a lifting surface's, starting at attach_m, no
// sweep or dihedral besides, segments of positive length, every inner point
// at a section (so no element straddles a kink) and the sections on it.
void validate_reference_axis(const Beam& beam, const std::string& where) {
  const auto& p = beam.reference_axis_m;
  const std::string field = where + ": reference_axis_m";
  if (is_fuselage(beam.role)) {
    throw InvalidInput(field + " is given for a fuselage beam; a fuselage's axis is along body x (attach_m), "
                       "a polyline axis is for lifting surfaces");
  }
  if (p.size() < 2) {
    throw InvalidInput(field + " has " + std::to_string(p.size()) + " point(s); a polyline needs at least 2 (root and tip)");
  }
  for (std::size_t k = 0; k < p.size(); ++k) {
    for (int c = 0; c < 3; ++c) require_finite(where, "reference_axis_m[" + std::to_string(k) + "]", p[k][c]);
  }
  if ((p.front() - beam.attach_m).norm() > 1e-9 * (1 + beam.attach_m.norm())) {
    throw InvalidInput(field + "[0] = " + point_text(p.front()) + " m is not attach_m = " + point_text(beam.attach_m) +
                       " m; the polyline starts at the root");
  }
  if (beam.sweep_rad != 0 || beam.dihedral_rad != 0) {
    throw InvalidInput(where + ": sweep_rad = " + format_value(beam.sweep_rad) + " and dihedral_rad = " +
                       format_value(beam.dihedral_rad) + " with a reference_axis_m; the polyline sets both, give 0");
  }
  const auto stations = polyline_stations_m(p);
  for (std::size_t k = 1; k < p.size(); ++k) {
    if (!(stations[k] - stations[k - 1] > 1e-6)) {
      throw InvalidInput(field + "[" + std::to_string(k) + "] = " + point_text(p[k]) + " m is " +
                         format_value(stations[k] - stations[k - 1]) + " m from the point before; segments must be "
                         "longer than 1e-6 m");
    }
    if (k + 1 < p.size()) {
      const Eigen::Vector3d a = (p[k] - p[k - 1]).normalized(), b = (p[k + 1] - p[k]).normalized();
      if (a.dot(b) < std::cos(75.0 * M_PI / 180)) {
        throw InvalidInput(field + "[" + std::to_string(k) + "]: the axis turns by " +
                           format_value(std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180 / M_PI) +
                           " deg there; allowed: at most 75 deg between segments");
      }
    }
  }
  const double tol = 1e-6 * (1 + stations.back());
  const double tip = beam.sections.back().station_m;
  if (std::abs(tip - stations.back()) > tol) {
    throw InvalidInput(where + ": the last section is at station_m = " + format_value(tip) +
                       " m but reference_axis_m is " + format_value(stations.back()) +
                       " m long; the tip section is at the polyline's end");
  }
  for (std::size_t k = 1; k + 1 < p.size(); ++k) {
    double nearest = beam.sections.front().station_m;
    for (const Section& s : beam.sections) {
      if (std::abs(s.station_m - stations[k]) < std::abs(nearest - stations[k])) nearest = s.station_m;
    }
    if (std::abs(nearest - stations[k]) > tol) {
      throw InvalidInput(field + "[" + std::to_string(k) + "] = " + point_text(p[k]) + " m is a kink at station " +
                         format_value(stations[k]) + " m, but no section is there (nearest: " + format_value(nearest) +
                         " m); put a section at every inner point so no element straddles a kink");
    }
  }
}

}  // namespace

std::vector<double> aft_fuselage_stations_m(const Aircraft& aircraft) {
  for (const auto& beam : aircraft.beams) {
    if (beam.role != BeamRole::AftFuselage) continue;
    std::vector<double> out;
    for (const auto& s : beam.sections) out.push_back(s.station_m);
    return out;
  }
  throw InvalidInput("aircraft.beams: the aircraft has no beam with role aft_fuselage");
}

void validate(const Aircraft& a) {
  if (a.beams.empty()) throw InvalidInput("aircraft '" + a.name + "': beams is empty; give at least one beam");
  std::map<BeamRole, std::string> seen;
  for (std::size_t b = 0; b < a.beams.size(); ++b) {
    const Beam& beam = a.beams[b];
    const std::string where = "beams[" + std::to_string(b) + "] '" + beam.name + "'";
    if (seen.count(beam.role) != 0) {
      throw InvalidInput(where + ": role " + to_string(beam.role) + " is already taken by beam '" +
                         seen[beam.role] + "'; each of the 7 roles appears once");
    }
    seen[beam.role] = beam.name;
    for (int k = 0; k < 3; ++k) require_finite(where, "attach_m", beam.attach_m[k]);
    require_in_range(where, "sweep_rad", beam.sweep_rad, -1.2, 1.2);
    require_in_range(where, "dihedral_rad", beam.dihedral_rad, -0.8, 0.8);
    if (beam.role == BeamRole::VerticalTail && beam.dihedral_rad != 0) {
      throw InvalidInput(where + ": dihedral_rad = " + format_value(beam.dihedral_rad) +
                         " on the vertical tail, which a straight axis keeps in the plane of symmetry (sweep only); "
                         "give 0 (dihedral_deg: 0), or lay a canted fin's axis out with reference_axis_m");
    }
    require_in_range(where, "incidence_rad", beam.incidence_rad, -0.3, 0.3);
    require_in_range(where, "downwash_gradient", beam.downwash_gradient, 0.0, 0.99);
    if (beam.sections.size() < 2) {
      throw InvalidInput(where + ": has " + std::to_string(beam.sections.size()) +
                         " section(s); a beam needs at least 2 (root and tip)");
    }
    const bool fus = is_fuselage(beam.role);
    for (std::size_t s = 0; s < beam.sections.size(); ++s) {
      const Section& sec = beam.sections[s];
      const std::string at = where + " sections[" + std::to_string(s) + "]";
      if (s == 0) {
        require_in_range(at, "station_m", sec.station_m, 0.0, 0.0);
      } else if (!(sec.station_m > beam.sections[s - 1].station_m)) {
        throw InvalidInput(at + ": station_m = " + format_value(sec.station_m) +
                           " must be greater than the previous station " +
                           format_value(beam.sections[s - 1].station_m));
      }
      require_finite(at, "station_m", sec.station_m);
      if (a.stick) continue;  // stations only: the deck has the mass and stiffness
      require_positive(at, "mass_kg", sec.mass_kg);
      require_in_range(at, "mass_kg", sec.mass_kg, 0.0, 1e7);
      require_finite(at, "cg_offset_y_m", sec.cg_offset_y_m);
      require_finite(at, "cg_offset_z_m", sec.cg_offset_z_m);
      require_positive(at, "inertia_xx_kg_m2", sec.inertia_xx_kg_m2);
      require_in_range(at, "inertia_xx_kg_m2", sec.inertia_xx_kg_m2, 0.0, 1e9);
      require_in_range(at, "inertia_yy_kg_m2", sec.inertia_yy_kg_m2, 0.0, 1e9);
      require_in_range(at, "inertia_zz_kg_m2", sec.inertia_zz_kg_m2, 0.0, 1e9);
      const double offset2 = sec.cg_offset_y_m * sec.cg_offset_y_m + sec.cg_offset_z_m * sec.cg_offset_z_m;
      if (sec.inertia_xx_kg_m2 < sec.mass_kg * offset2) {
        throw InvalidInput(at + ": inertia_xx_kg_m2 = " + format_value(sec.inertia_xx_kg_m2) +
                           " is below mass * offset^2 = " + format_value(sec.mass_kg * offset2) +
                           "; it is about the reference axis, so it includes the c.g. offset");
      }
      require_positive(at, "gj_N_m2", sec.gj_N_m2);
      require_in_range(at, "gj_N_m2", sec.gj_N_m2, 0.0, 1e15);
      if (fus) {
        require_positive(at, "ei_y_N_m2", sec.ei_y_N_m2);
        require_positive(at, "ei_z_N_m2", sec.ei_z_N_m2);
        require_in_range(at, "ei_y_N_m2", sec.ei_y_N_m2, 0.0, 1e15);
        require_in_range(at, "ei_z_N_m2", sec.ei_z_N_m2, 0.0, 1e15);
      } else {
        require_positive(at, "ei_normal_N_m2", sec.ei_normal_N_m2);
        require_in_range(at, "ei_normal_N_m2", sec.ei_normal_N_m2, 0.0, 1e15);
      }
    }
    if (fus && !beam.strips.empty()) {
      throw InvalidInput(where + ": a fuselage beam carries no aerodynamic strips (has " +
                         std::to_string(beam.strips.size()) + ")");
    }
    if (a.stick) {
      if (beam.grids.size() != beam.sections.size() || beam.reference_axis_m.size() != beam.grids.size()) {
        throw InvalidInput(where + ": a beam of a Nastran structure has one section and one reference_axis_m point per "
                           "GRID of its chain (has " + std::to_string(beam.grids.size()) + " GRIDs, " +
                           std::to_string(beam.sections.size()) + " sections, " +
                           std::to_string(beam.reference_axis_m.size()) + " points)");
      }
      if (!beam.caero.empty() && a.aerodynamics.method != AeroMethod::VortexLattice) {
        throw InvalidInput(where + ": caero is given but aerodynamics.method is strip; CAERO1 boxes are the vortex "
                           "lattice's planform (method: vortex_lattice)");
      }
      if (!beam.caero.empty() && beam.strips.empty()) {
        throw InvalidInput(where + ": caero needs the beam's strips too (they give each box its incidence, cl0 and control)");
      }
    } else if (!beam.grids.empty() || !beam.caero.empty()) {
      throw InvalidInput(where + ": grids are given but the aircraft has no Nastran structure (nastran_bulk_data)");
    }
    if (!beam.reference_axis_m.empty() && !(a.stick && is_fuselage(beam.role))) validate_reference_axis(beam, where);
    const double length = beam.sections.back().station_m;
    for (std::size_t s = 0; s < beam.strips.size(); ++s) {
      const Strip& st = beam.strips[s];
      const std::string at = where + " strips[" + std::to_string(s) + "]";
      require_in_range(at, "span_station_m", st.span_station_m, 0.0, length);
      require_in_range(at, "span_width_m", st.span_width_m, 1e-3, 100.0);
      require_in_range(at, "chord_m", st.chord_m, 1e-3, 100.0);
      require_in_range(at, "lift_slope_per_rad", st.lift_slope_per_rad, 1e-6, 20.0);
      require_in_range(at, "cl0", st.cl0, -3.0, 3.0);
      require_in_range(at, "cm0", st.cm0, -1.0, 1.0);
      require_in_range(at, "cd0", st.cd0, 0.0, 1.0);
      require_in_range(at, "ref_axis_chord_fraction", st.ref_axis_chord_fraction, 0.0, 1.0);
      require_in_range(at, "control_effectiveness", st.control_effectiveness, -2.0, 2.0);
    }
  }
  const auto& f = a.flight;
  require_in_range("flight", "true_airspeed_m_per_s", f.true_airspeed_m_per_s, 1.0, 400.0);
  require_in_range("flight", "altitude_m", f.altitude_m, -500.0, 20000.0);
  require_in_range("flight", "air_density_kg_per_m3", f.air_density_kg_per_m3, 0.0, 2.0);
  require_finite("flight", "thrust_line_z_m", f.thrust_line_z_m);
  const auto& g = a.gust;
  if (g.gradients_m.empty() && !(g.duration_s > 0)) {
    throw InvalidInput("gust: gradients_m is empty and duration_s = 0; give gradients or a duration");
  }
  for (std::size_t k = 0; k < g.gradients_m.size(); ++k) {
    require_in_range("gust", "gradients_m[" + std::to_string(k) + "]", g.gradients_m[k], 1.0, 500.0);
  }
  require_in_range("gust", "design_velocity_eas_m_per_s", g.design_velocity_eas_m_per_s, 0.0, 50.0);
  require_in_range("gust", "duration_s", g.duration_s, 0.0, 60.0);
  if (g.design_velocity_eas_m_per_s == 0) {
    require_positive("gust (CS-25 U_ref needs Fg)", "max_takeoff_mass_kg", g.max_takeoff_mass_kg);
    require_in_range("gust", "max_landing_mass_kg", g.max_landing_mass_kg, 1e-9, g.max_takeoff_mass_kg);
    require_in_range("gust", "max_zero_fuel_mass_kg", g.max_zero_fuel_mass_kg, 1e-9, g.max_takeoff_mass_kg);
    require_in_range("gust", "max_operating_altitude_m", g.max_operating_altitude_m, 0.0, 20000.0);
  }
  const auto& o = a.options;
  require_in_range("options", "time_span_s", o.time_span_s, 1e-3, 600.0);
  require_in_range("options", "output_rate_hz", o.output_rate_hz, 1e-3, 1e5);
  require_in_range("options", "structural_damping_ratio", o.structural_damping_ratio, 0.0, 0.99);
  require_in_range("options", "cvode_relative_tolerance", o.cvode_relative_tolerance, 1e-14, 1e-2);
  require_positive("options", "cvode_absolute_tolerance", o.cvode_absolute_tolerance);
  require_positive("options", "lqr_state_weight", o.lqr_state_weight);
  require_positive("options", "lqr_control_weight", o.lqr_control_weight);
  if (o.elastic_mode_count < 0) {
    throw InvalidInput("options: elastic_mode_count = " + std::to_string(o.elastic_mode_count) +
                       " must be >= 0 (0: every mode up to mode_cutoff_frequency_hz)");
  }
  require_in_range("options", "mode_cutoff_frequency_hz", o.mode_cutoff_frequency_hz, 1e-3, 1e12);
  require_in_range("options", "stability_tolerance_per_s", o.stability_tolerance_per_s, 0.0, 1e-2);
  const auto& aero = a.aerodynamics;
  if (aero.chordwise_panels < 1 || aero.chordwise_panels > 50) {
    throw InvalidInput("aerodynamics: chordwise_panels = " + std::to_string(aero.chordwise_panels) +
                       " must be a whole number in [1, 50]");
  }
  if (aero.unsteady && aero.method == AeroMethod::VortexLattice) {
    throw InvalidInput("aerodynamics: unsteady = true needs method = strip (the lattice is quasi-steady)");
  }
  if (aero.spanwise_panels_per_strip < 1 || aero.spanwise_panels_per_strip > 20) {
    throw InvalidInput("aerodynamics: spanwise_panels_per_strip = " + std::to_string(aero.spanwise_panels_per_strip) +
                       " must be a whole number in [1, 20]");
  }
  std::map<std::string, int> names;
  for (std::size_t k = 0; k < a.monitoring_stations.size(); ++k) {
    const auto& m = a.monitoring_stations[k];
    const std::string at = "monitoring_stations[" + std::to_string(k) + "] '" + m.name + "'";
    if (m.name.empty() || m.name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-") !=
                              std::string::npos) {
      throw InvalidInput(at + ": name must be non-empty letters, digits, '_' or '-'");
    }
    if (names.count(m.name) != 0) {
      throw InvalidInput(at + ": name is already used by monitoring_stations[" + std::to_string(names[m.name]) + "]");
    }
    names[m.name] = static_cast<int>(k);
    validate_monitoring_station(a.beams, m, at);
  }
}

}  // namespace flexmdo::loads
