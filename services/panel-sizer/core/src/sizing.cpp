#include "flexmdo/panel/sizing.hpp"

#include "flexmdo/panel/buckling.hpp"
#include "flexmdo/util/errors.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace flexmdo::panel {

void validate(const CoreMaterial& c) {
  const std::string where = "core material '" + c.name + "'";
  require_positive(where, "e_Pa", c.e_Pa);
  require_positive(where, "g_Pa", c.g_Pa);
  require_positive(where, "density_kg_per_m3", c.density_kg_per_m3);
  require_positive(where, "compressive_strength_Pa", c.compressive_strength_Pa);
  require_positive(where, "shear_strength_Pa", c.shear_strength_Pa);
}

void validate(const SizingOptions& o) {
  require_in_range("SizingOptions", "safety_factor", o.safety_factor, 1.0, 10.0);
  require_in_range("SizingOptions", "buckling_knockdown", o.buckling_knockdown, 1e-3, 1.0);
  require_in_range("SizingOptions", "max_plies_per_facing", o.max_plies_per_facing, 1, 40);
  require_positive("SizingOptions", "min_core_thickness_m", o.min_core_thickness_m);
  if (!(o.max_core_thickness_m > o.min_core_thickness_m)) {
    throw InvalidInput("SizingOptions::max_core_thickness_m = " + format_value(o.max_core_thickness_m) +
                       " must be greater than min_core_thickness_m = " + format_value(o.min_core_thickness_m));
  }
  require_positive("SizingOptions", "tolerance_m", o.tolerance_m);
  require_positive("SizingOptions", "equivalent_skin_thickness_m", o.equivalent_skin_thickness_m);
}

namespace {

void validate_spec(const PanelSpec& s) {
  const std::string where = "panel '" + s.id + "'";
  require_positive(where, "width_m", s.width_m);
  require_positive(where, "frame_pitch_m", s.frame_pitch_m);
  if (s.load_cases.empty()) throw InvalidInput(where + ": load_cases is empty; give at least one load case");
  for (std::size_t k = 0; k < s.load_cases.size(); ++k) {
    const auto& c = s.load_cases[k];
    const std::string at = where + " load_cases[" + std::to_string(k) + "] '" + c.name + "'";
    require_finite(at, "nx_N_per_m", c.nx_N_per_m);
    require_finite(at, "ny_N_per_m", c.ny_N_per_m);
    require_finite(at, "nxy_N_per_m", c.nxy_N_per_m);
  }
  try {
    validate(s.ply);
    validate(s.core);
  } catch (const InvalidInput& e) {
    throw InvalidInput(where + ": " + e.what());
  }
}

// Balanced symmetric facing of k fabric plies with n45 +-45 plies outside.
std::vector<double> facing_layup(int k, int n45) {
  std::vector<double> half;
  const int outer45 = n45 / 2 + (n45 % 2);
  (void)outer45;
  std::vector<double> l(k, 0.0);
  // Put the 45s on the outside, symmetric about the facing's mid-plane.
  for (int i = 0; i < n45; ++i) {
    const int pos = (i % 2 == 0) ? i / 2 : k - 1 - i / 2;
    l[pos] = 45.0;
  }
  return l;
}

struct Sandwich {
  Laminate facing;
  double tf = 0, tc = 0;
  Abd facing_abd, panel;
  double mass = 0;
};

Sandwich build(const PanelSpec& s, const std::vector<double>& layup, double tc) {
  Sandwich w;
  w.facing = make_laminate(s.ply, layup);
  w.tf = w.facing.thickness_m();
  w.tc = tc;
  w.facing_abd = abd(w.facing);
  const double d = tc + w.tf;  // distance between facing mid-planes
  w.panel.a = 2 * w.facing_abd.a;
  w.panel.b.setZero();
  w.panel.d = 2 * w.facing_abd.d + w.facing_abd.a * (d * d / 2);
  w.mass = 2 * w.facing.mass_per_area_kg_per_m2() + tc * s.core.density_kg_per_m3;
  return w;
}

}  // namespace

std::vector<ReserveFactor> sandwich_reserve_factors(const PanelSpec& s, const std::vector<double>& layup, double tc,
                                                    const SizingOptions& o) {
  const Sandwich w = build(s, layup, tc);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<ReserveFactor> worst = {{"tsai_hill", inf, ""},
                                      {"face_wrinkling", inf, ""},
                                      {"crimping_compression", inf, ""},
                                      {"crimping_shear", inf, ""},
                                      {"panel_buckling", inf, ""}};
  auto keep = [&](int k, double v, const std::string& c) {
    if (v < worst[k].value) worst[k] = {worst[k].constraint, v, c};
  };
  const double ex = 1.0 / (w.facing_abd.a.inverse()(0, 0) * w.tf);  // facing modulus along x
  const double wrinkling = o.buckling_knockdown * wrinkling_stress_Pa(ex, s.core.e_Pa, s.core.g_Pa);
  const double crimp = o.buckling_knockdown * shear_crimping_N_per_m(s.core.g_Pa, tc, w.tf);
  const PlateD dp{w.panel.d(0, 0), w.panel.d(0, 1), w.panel.d(1, 1), w.panel.d(2, 2)};
  const double nb = compression_buckling(dp, s.frame_pitch_m, s.width_m).n_cr_N_per_m;
  const double nc = o.buckling_knockdown * sandwich_buckling_N_per_m(nb, shear_crimping_N_per_m(s.core.g_Pa, tc, w.tf));
  const double sb = shear_buckling(dp, std::min(s.frame_pitch_m, s.width_m));
  const double ns = o.buckling_knockdown * sandwich_buckling_N_per_m(sb, shear_crimping_N_per_m(s.core.g_Pa, tc, w.tf));
  for (const auto& c : s.load_cases) {
    const double sf = o.safety_factor;
    Eigen::Matrix<double, 6, 1> face_loads;
    face_loads << sf * c.nx_N_per_m / 2, sf * c.ny_N_per_m / 2, sf * c.nxy_N_per_m / 2, 0, 0, 0;
    double fi = 0;
    for (const auto& p : ply_stresses(w.facing, face_loads)) {
      fi = std::max({fi, tsai_hill_index(s.ply, p.bottom_Pa), tsai_hill_index(s.ply, p.top_Pa)});
    }
    keep(0, fi > 0 ? 1 / std::sqrt(fi) : inf, c.name);
    const double compression = std::max(0.0, -c.nx_N_per_m) * sf;
    const double shear = std::abs(c.nxy_N_per_m) * sf;
    keep(1, compression > 0 ? wrinkling / (compression / (2 * w.tf)) : inf, c.name);
    keep(2, compression > 0 ? crimp / compression : inf, c.name);
    keep(3, shear > 0 ? crimp / shear : inf, c.name);
    keep(4, combined_reserve_factor(compression, nc, shear, ns), c.name);
  }
  return worst;
}

namespace {

double min_rf(const std::vector<ReserveFactor>& rf) {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& r : rf) m = std::min(m, r.value);
  return m;
}

struct CobylaData {
  const PanelSpec* spec;
  const std::vector<double>* layup;
  const SizingOptions* options;
  int evaluations = 0;
};

double objective(unsigned, const double* x, double* grad, void* data) {
  auto* d = static_cast<CobylaData*>(data);
  if (grad != nullptr) grad[0] = d->spec->core.density_kg_per_m3;
  return x[0] * d->spec->core.density_kg_per_m3;  // the facings' mass is fixed for a layup
}

double constraint(unsigned, const double* x, double*, void* data) {
  auto* d = static_cast<CobylaData*>(data);
  d->evaluations++;
  try {
    return 1.0 - min_rf(sandwich_reserve_factors(*d->spec, *d->layup, x[0], *d->options));
  } catch (...) {
    return 1.0;  // never throw through NLopt's C callback: report infeasible
  }
}

}  // namespace

PanelDesign size_sandwich(const PanelSpec& spec, const SizingOptions& o) {
  validate_spec(spec);
  validate(o);
  PanelDesign best;
  best.id = spec.id;
  best.mass_per_area_kg_per_m2 = std::numeric_limits<double>::infinity();
  double best_infeasible_rf = -1;
  std::vector<ReserveFactor> best_infeasible;
  for (int k = 1; k <= o.max_plies_per_facing; ++k) {
    // Facings of k plies weigh the same whatever their angles: once a
    // lighter design is known, no thicker facing can win.
    const double facing_mass = 2 * k * spec.ply.ply_thickness_m * spec.ply.density_kg_per_m3;
    if (facing_mass + o.min_core_thickness_m * spec.core.density_kg_per_m3 >= best.mass_per_area_kg_per_m2) break;
    for (int n45 = 0; n45 <= k; ++n45) {
      const std::vector<double> layup = facing_layup(k, n45);
      best.layups_tried++;
      // Every constraint improves with the core thickness but strength and
      // wrinkling, which do not depend on it: check the thickest core first.
      const auto at_max = sandwich_reserve_factors(spec, layup, o.max_core_thickness_m, o);
      best.evaluations++;
      if (min_rf(at_max) < 1) {
        if (min_rf(at_max) > best_infeasible_rf) {
          best_infeasible_rf = min_rf(at_max);
          best_infeasible = at_max;
        }
        continue;
      }
      CobylaData data{&spec, &layup, &o};
      nlopt::opt opt(nlopt::LN_COBYLA, 1);
      opt.set_lower_bounds(o.min_core_thickness_m);
      opt.set_upper_bounds(o.max_core_thickness_m);
      opt.set_min_objective(objective, &data);
      opt.add_inequality_constraint(constraint, &data, 1e-9);
      opt.set_xtol_abs(o.tolerance_m);
      opt.set_maxeval(500);
      std::vector<double> x = {o.max_core_thickness_m};
      double f = 0;
      try {
        opt.optimize(x, f);
      } catch (const std::exception&) {
        x = {o.max_core_thickness_m};
      }
      best.evaluations += data.evaluations;
      // COBYLA ends within tolerance of the boundary, possibly a hair
      // infeasible: step back onto the feasible side.
      double tc = x[0];
      for (int guard = 0; guard < 60 && min_rf(sandwich_reserve_factors(spec, layup, tc, o)) < 1; ++guard) {
        tc = std::min(o.max_core_thickness_m, tc + o.tolerance_m * (1 << std::min(guard, 20)));
      }
      const Sandwich w = build(spec, layup, tc);
      if (w.mass < best.mass_per_area_kg_per_m2) {
        best.status = SizingStatus::Feasible;
        best.facing_layup_deg = layup;
        best.facing_thickness_m = w.tf;
        best.core_thickness_m = tc;
        best.height_m = tc + 2 * w.tf;
        best.mass_per_area_kg_per_m2 = w.mass;
        best.reserve_factors = sandwich_reserve_factors(spec, layup, tc, o);
      }
    }
  }
  if (best.status == SizingStatus::Infeasible) {
    best.reserve_factors = best_infeasible;
    best.mass_per_area_kg_per_m2 = 0;
    const auto worst = std::min_element(best_infeasible.begin(), best_infeasible.end(),
                                        [](const auto& a, const auto& b) { return a.value < b.value; });
    best.limiting = worst->constraint;
    best.message = "panel '" + spec.id + "' cannot be carried within the bounds (" +
                   std::to_string(o.max_plies_per_facing) + " plies per facing, core up to " +
                   format_value(o.max_core_thickness_m) + " m): best reserve factor " +
                   format_value(worst->value) + " in " + worst->constraint + ", load case '" + worst->load_case + "'";
    return best;
  }
  best.mass_per_length_kg_per_m = best.mass_per_area_kg_per_m2 * spec.width_m;
  const auto worst = std::min_element(best.reserve_factors.begin(), best.reserve_factors.end(),
                                      [](const auto& a, const auto& b) { return a.value < b.value; });
  best.limiting = worst->constraint;
  best.message = "feasible; limited by " + worst->constraint + " (RF " + format_value(worst->value) + ", load case '" +
                 worst->load_case + "')";
  const Sandwich w = build(spec, best.facing_layup_deg, best.core_thickness_m);
  const double skin_fraction = 2 * w.facing.mass_per_area_kg_per_m2() / w.mass;
  best.equivalent = equivalent_of(w.panel, w.mass, skin_fraction, best.height_m, o.equivalent_skin_thickness_m,
                                  spec.core.g_Pa);
  return best;
}

namespace {
// Engineering constants of an orthotropic Q (entries 11, 12, 22, 66).
void constants(const Eigen::Matrix3d& q, double& e1, double& e2, double& g12, double& nu12) {
  const double den = q(0, 0) * q(1, 1) - q(0, 1) * q(0, 1);
  e1 = den / q(1, 1);
  e2 = den / q(0, 0);
  nu12 = q(0, 1) / q(1, 1);
  g12 = q(2, 2);
}
Eigen::Matrix3d q_of(double e1, double e2, double g12, double nu12) {
  const double nu21 = nu12 * e2 / e1, den = 1 - nu12 * nu21;
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  q(0, 0) = e1 / den;
  q(1, 1) = e2 / den;
  q(0, 1) = q(1, 0) = nu12 * e2 / den;
  q(2, 2) = g12;
  return q;
}
}  // namespace

EquivalentPanel equivalent_of(const Abd& s, double mass, double skin_fraction, double height, double ts,
                              double core_shear) {
  EquivalentPanel e;
  if (!(height > 2 * ts)) {
    throw InvalidInput("equivalent panel: height_m = " + format_value(height) +
                       " must exceed twice the equivalent skin thickness " + format_value(2 * ts));
  }
  const double tc = height - 2 * ts;
  // A = 2 ts Qs + tc Qc;  D = alpha Qs + beta Qc.
  const double alpha = 2.0 / 3.0 * (std::pow(tc / 2 + ts, 3) - std::pow(tc / 2, 3));
  const double beta = tc * tc * tc / 12.0;
  const double det = 2 * ts * beta - tc * alpha;
  Eigen::Matrix3d qs = (beta * s.a - tc * s.d) / det;
  Eigen::Matrix3d qc = (2 * ts * s.d - alpha * s.a) / det;
  e.skin_thickness_m = ts;
  e.core_thickness_m = tc;
  constants(qs, e.skin_e1_Pa, e.skin_e2_Pa, e.skin_g12_Pa, e.skin_nu12);
  constants(qc, e.core_e1_Pa, e.core_e2_Pa, e.core_g12_Pa, e.core_nu12);
  e.skin_density_kg_per_m3 = skin_fraction * mass / (2 * ts);
  e.core_density_kg_per_m3 = (1 - skin_fraction) * mass / tc;
  e.core_transverse_shear_Pa = core_shear;
  e.mass_per_area_kg_per_m2 = mass;
  return e;
}

Abd abd_of(const EquivalentPanel& e) {
  const Eigen::Matrix3d qs = q_of(e.skin_e1_Pa, e.skin_e2_Pa, e.skin_g12_Pa, e.skin_nu12);
  const Eigen::Matrix3d qc = q_of(e.core_e1_Pa, e.core_e2_Pa, e.core_g12_Pa, e.core_nu12);
  const double ts = e.skin_thickness_m, tc = e.core_thickness_m;
  Abd out;
  out.a = 2 * ts * qs + tc * qc;
  out.b.setZero();
  out.d = 2.0 / 3.0 * (std::pow(tc / 2 + ts, 3) - std::pow(tc / 2, 3)) * qs + tc * tc * tc / 12.0 * qc;
  return out;
}

}  // namespace flexmdo::panel
