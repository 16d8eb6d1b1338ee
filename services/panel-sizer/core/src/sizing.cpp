#include "flexmdo/panel/sizing.hpp"

#include "flexmdo/panel/buckling.hpp"
#include "flexmdo/panel/trust_region.hpp"
#include "flexmdo/util/errors.hpp"
#include "flexmdo/util/hull.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <array>
#include <exception>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

namespace flexmdo::panel {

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

double min_rf(const std::vector<ReserveFactor>& rf);
std::vector<Eigen::Matrix3d> stress_maps(const Laminate& l, const Abd& s);
double max_tsai_hill(const PlyMaterial& m, const std::vector<Eigen::Matrix3d>& maps, const Eigen::Vector3d& loads);

}  // namespace

std::vector<LoadCase> governing_cases(const PanelSpec& spec) {
  const auto& cases = spec.load_cases;
  const PlyMaterial& m = spec.ply;
  const bool convex = m.xt_Pa == m.xc_Pa && m.yt_Pa <= 2 * m.xt_Pa && m.yc_Pa <= 2 * m.xt_Pa;
  const bool plane = std::all_of(cases.begin(), cases.end(), [](const LoadCase& c) { return c.ny_N_per_m == 0; });
  const bool finite = std::all_of(cases.begin(), cases.end(), [](const LoadCase& c) {
    return std::isfinite(c.nx_N_per_m) && std::isfinite(c.nxy_N_per_m);
  });
  if (!convex || !plane || !finite || cases.size() < 3) return cases;
  // The hull of the cases and the origin (the last point). A point is
  // dropped only when it lies inside by more than roundoff, so that a case
  // on an edge, or nearly, is kept.
  std::vector<Eigen::Vector2d> points;
  for (const auto& c : cases) points.emplace_back(c.nx_N_per_m, c.nxy_N_per_m);
  points.emplace_back(0.0, 0.0);
  std::vector<bool> keep(cases.size(), false);
  for (std::size_t i : convex_hull(points, 1e-12)) {
    if (i < cases.size()) keep[i] = true;
  }
  // A repeat of a kept case is one case; convex_hull kept the first.
  std::vector<LoadCase> out;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (keep[i]) out.push_back(cases[i]);
  }
  return out;
}

namespace {

// Balanced symmetric facing of k fabric plies with n45 +-45 plies outside.
std::vector<double> facing_layup(int k, int n45) {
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
    if (std::isnan(v)) v = 0;  // a reserve that is not a number is no reserve: never feasible
    if (v < worst[k].value) worst[k] = {worst[k].constraint, v, c};
  };
  const double ex = 1.0 / (w.facing_abd.a.inverse()(0, 0) * w.tf);  // facing modulus along x
  const double wrinkling = o.buckling_knockdown * wrinkling_stress_Pa(ex, s.core.e_Pa, s.core.g_Pa);
  const double crimp = o.buckling_knockdown * shear_crimping_N_per_m(s.core.g_Pa, tc, w.tf);
  const PlateD dp{w.panel.d(0, 0), w.panel.d(0, 1), w.panel.d(1, 1), w.panel.d(2, 2)};
  const double nb = compression_buckling(dp, s.frame_pitch_m, s.width_m).n_cr_N_per_m;
  const double nc = o.buckling_knockdown * sandwich_buckling_N_per_m(nb, shear_crimping_N_per_m(s.core.g_Pa, tc, w.tf));
  const double sb = shear_buckling(dp, std::min(s.frame_pitch_m, s.width_m));
  const std::vector<Eigen::Matrix3d> facing_maps = stress_maps(w.facing, w.facing_abd);
  const double ns = o.buckling_knockdown * sandwich_buckling_N_per_m(sb, shear_crimping_N_per_m(s.core.g_Pa, tc, w.tf));
  for (const auto& c : s.load_cases) {
    const double sf = o.safety_factor;
    const double fi = max_tsai_hill(s.ply, facing_maps,
                                    {sf * c.nx_N_per_m / 2, sf * c.ny_N_per_m / 2, sf * c.nxy_N_per_m / 2});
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

// Fills status, mass per length, limiting constraint and message of a design
// whose reserve factors are set (or, when infeasible, the best attempt's).
// Returns false for an infeasible design.
bool finish(PanelDesign& d, const PanelSpec& spec, const std::vector<ReserveFactor>& infeasible,
            const std::string& bounds) {
  if (d.status == SizingStatus::Infeasible) d.reserve_factors = infeasible;
  const auto worst = std::min_element(d.reserve_factors.begin(), d.reserve_factors.end(),
                                      [](const auto& a, const auto& b) { return a.value < b.value; });
  d.limiting = worst == d.reserve_factors.end() ? "" : worst->constraint;
  const std::string where = worst == d.reserve_factors.end()
                                ? std::string()
                                : worst->constraint + " (RF " + format_value(worst->value) + ", load case '" +
                                      worst->load_case + "')";
  if (d.status == SizingStatus::Infeasible) {
    d.mass_per_area_kg_per_m2 = 0;
    d.message = "panel '" + spec.id + "' cannot be carried within the bounds (" + bounds + "); best: " + where;
    return false;
  }
  d.mass_per_length_kg_per_m = d.mass_per_area_kg_per_m2 * spec.width_m;
  d.message = "feasible; limited by " + where;
  return true;
}

struct CobylaData {
  const PanelSpec* spec;
  const std::vector<double>* layup;
  const SizingOptions* options;
  int evaluations = 0;
  std::exception_ptr error;  ///< what a constraint threw: rethrown after the optimiser stops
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
  } catch (const InvalidInput&) {
    return 1.0;  // a trial point outside where the formulas hold (e.g. a negative width): infeasible
  } catch (...) {
    // Anything else is a failure, not "infeasible": kept, the optimiser
    // stopped, rethrown by the caller.
    d->error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

}  // namespace

PanelDesign size_sandwich(const PanelSpec& spec, const SizingOptions& o) {
  validate(spec);
  validate(o);
  PanelDesign best;
  best.id = spec.id;
  best.mass_per_area_kg_per_m2 = std::numeric_limits<double>::infinity();
  double best_infeasible_rf = -1;
  std::vector<ReserveFactor> best_infeasible;
  // The search's checks take the cases that can limit; the report, all.
  PanelSpec governing = spec;
  governing.load_cases = governing_cases(spec);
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
      const double at_max = min_rf(sandwich_reserve_factors(governing, layup, o.max_core_thickness_m, o));
      best.evaluations++;
      if (at_max < 1) {
        if (at_max > best_infeasible_rf) {
          best_infeasible_rf = at_max;
          best_infeasible = sandwich_reserve_factors(spec, layup, o.max_core_thickness_m, o);
        }
        continue;
      }
      CobylaData data{&governing, &layup, &o, 0, nullptr};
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
      if (data.error) std::rethrow_exception(data.error);
      best.evaluations += data.evaluations;
      // COBYLA ends within tolerance of the boundary, possibly a hair
      // infeasible: step back onto the feasible side.
      double tc = x[0];
      for (int guard = 0; guard < 60 && min_rf(sandwich_reserve_factors(governing, layup, tc, o)) < 1; ++guard) {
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
  if (!finish(best, spec, best_infeasible,
              std::to_string(o.max_plies_per_facing) + " plies per facing, core up to " +
                  format_value(o.max_core_thickness_m) + " m")) {
    return best;
  }
  const Sandwich w = build(spec, best.facing_layup_deg, best.core_thickness_m);
  const double skin_fraction = 2 * w.facing.mass_per_area_kg_per_m2() / w.mass;
  best.equivalent = equivalent_of(w.panel, w.mass, skin_fraction, best.height_m, o.equivalent_skin_thickness_m,
                                  spec.core.g_Pa);
  return best;
}

namespace {

// Everything that depends only on the discrete choice (skin layup,
// stiffener plies): computed once per choice, not per evaluation; the
// search computes the skin's part and the stiffener's once per panel.
struct StiffenedChoice {
  // Shared, not copied, by every combination of a part (and the panels of a thread, skin_cache).
  std::shared_ptr<const Laminate> skin, stiffener;
  Abd skin_abd;
  double t1 = 0, t2 = 0, e_skin_x = 0, e_stiffener = 0;
  PlateD skin_d;
  double skin_shear_constant = 0;           // N_xy,cr b^2 of the skin (long plate)
  std::shared_ptr<const std::vector<Eigen::Matrix3d>> skin_maps;   // per ply face: material stresses from (Nx, Ny, Nxy)
  // The stiffener carries a uniaxial load, e_stiffener t2 per unit strain:
  // Tsai-Hill's index is quadratic in it, strain^2 times its value at unit
  // strain of the same sign.
  double stiffener_index_tension = 0, stiffener_index_compression = 0;
  // Constants of the choice the per-geometry checks would otherwise
  // recompute (the same numbers): the skin's (D22/D11)^(1/4) for its
  // compression buckling; the web's knocked-down wrinkling allowable, and
  // the web slenderness h / t2 above which crippling cannot exceed it.
  double skin_fourth_root = 0;
  double web_wrinkling_Pa = 0, web_crippling_slenderness_limit = 0;
  // Elementwise, the largest |entry| of the skin's stress maps: with it a
  // bound of the skin's Tsai-Hill index (skin_tsai_hill_reserve_bound).
  Eigen::Matrix3d skin_map_bound = Eigen::Matrix3d::Zero();
  double skin_mass_kg_per_m2 = 0;  ///< the skin laminate's mass per area
};

// Ply-face stresses in material axes per unit membrane load: T Qbar (F0 + z F1).
std::vector<Eigen::Matrix3d> stress_maps(const Laminate& l, const Abd& s) {
  const Eigen::Matrix<double, 6, 6> inv = s.full().inverse();
  const Eigen::Matrix3d f0 = inv.block<3, 3>(0, 0), f1 = inv.block<3, 3>(3, 0);
  std::vector<Eigen::Matrix3d> maps;
  double z = -0.5 * l.thickness_m();
  for (std::size_t k = 0; k < l.angles_rad.size(); ++k) {
    const double z1 = z + l.thicknesses_m[k];
    const Eigen::Matrix3d qbar = rotated_stiffness(*l.materials[k], l.angles_rad[k]);
    const Eigen::Matrix3d t = stress_to_material(l.angles_rad[k]);
    maps.push_back(t * qbar * (f0 + z * f1));
    maps.push_back(t * qbar * (f0 + z1 * f1));
    z = z1;
  }
  return maps;
}

// The maps less their exact repeats (plies of one angle in a laminate
// without bending-extension coupling): the largest index over them is the same.
std::vector<Eigen::Matrix3d> distinct(const std::vector<Eigen::Matrix3d>& maps) {
  std::vector<Eigen::Matrix3d> out;
  for (const auto& m : maps) {
    if (std::none_of(out.begin(), out.end(), [&](const Eigen::Matrix3d& o) { return (o.array() == m.array()).all(); })) {
      out.push_back(m);
    }
  }
  return out;
}

double max_tsai_hill(const PlyMaterial& m, const std::vector<Eigen::Matrix3d>& maps, const Eigen::Vector3d& loads) {
  double fi = 0;
  for (const auto& map : maps) fi = std::max(fi, tsai_hill_index(m, map * loads));
  return fi;
}

StiffenedChoice skin_part(const PlyMaterial& ply, const std::vector<double>& skin_layup) {
  StiffenedChoice x;
  const auto skin = std::make_shared<const Laminate>(make_laminate(ply, skin_layup));
  x.skin = skin;
  x.skin_abd = abd(*skin);
  x.t1 = skin->thickness_m();
  x.e_skin_x = 1.0 / (x.skin_abd.a.inverse()(0, 0) * x.t1);
  x.skin_d = {x.skin_abd.d(0, 0), x.skin_abd.d(0, 1), x.skin_abd.d(1, 1), x.skin_abd.d(2, 2)};
  x.skin_shear_constant = shear_buckling(x.skin_d, 1.0);
  x.skin_maps = std::make_shared<const std::vector<Eigen::Matrix3d>>(distinct(stress_maps(*skin, x.skin_abd)));
  x.skin_fourth_root = d22_over_d11_fourth_root(x.skin_d);
  for (const auto& map : *x.skin_maps) x.skin_map_bound = x.skin_map_bound.cwiseMax(map.cwiseAbs());
  x.skin_mass_kg_per_m2 = skin->mass_per_area_kg_per_m2();
  return x;
}

// skin_part of a ply material and skin layup, computed once per thread:
// every panel of a section loop takes the same few skins of one material.
// The entry owns a copy of the material its laminate points to. Emptied,
// when it has grown large, only between searches (trim_skin_cache), so
// that no search holds a laminate of an entry gone.
struct SkinCacheEntry {
  std::unique_ptr<PlyMaterial> material;
  StiffenedChoice skin;
};
using SkinKey = std::pair<std::array<double, 11>, std::vector<double>>;
std::map<SkinKey, SkinCacheEntry>& skin_cache() {
  thread_local std::map<SkinKey, SkinCacheEntry> cache;
  return cache;
}

void trim_skin_cache() {
  if (skin_cache().size() > 2048) skin_cache().clear();
}

const StiffenedChoice& cached_skin_part(const PanelSpec& s, const std::vector<double>& skin_layup) {
  const PlyMaterial& m = s.ply;
  SkinKey key{{m.e1_Pa, m.e2_Pa, m.nu12, m.g12_Pa, m.density_kg_per_m3, m.ply_thickness_m, m.xt_Pa, m.xc_Pa, m.yt_Pa,
               m.yc_Pa, m.s12_Pa},
              skin_layup};
  auto& cache = skin_cache();
  const auto found = cache.find(key);
  if (found != cache.end()) return found->second.skin;
  SkinCacheEntry entry;
  entry.material = std::make_unique<PlyMaterial>(m);  // what the laminate's plies point to, not the spec's
  entry.skin = skin_part(*entry.material, skin_layup);
  return cache.emplace(std::move(key), std::move(entry)).first->second.skin;
}

StiffenedChoice stiffener_part(const PanelSpec& s, int stiffener_plies) {
  StiffenedChoice x;
  const auto stiffener = std::make_shared<const Laminate>(make_laminate(s.ply, std::vector<double>(stiffener_plies, 0.0)));
  x.stiffener = stiffener;
  x.t2 = stiffener->thickness_m();
  const Abd st = abd(*stiffener);
  x.e_stiffener = 1.0 / (st.a.inverse()(0, 0) * x.t2);
  const auto maps = distinct(stress_maps(*stiffener, st));
  x.stiffener_index_tension = max_tsai_hill(s.ply, maps, {x.e_stiffener * x.t2, 0, 0});
  x.stiffener_index_compression = max_tsai_hill(s.ply, maps, {-x.e_stiffener * x.t2, 0, 0});
  return x;
}

// The choice of a skin (from skin_part) with a stiffener (from stiffener_part).
StiffenedChoice combine(const StiffenedChoice& skin, const StiffenedChoice& stiffener, const PanelSpec& s,
                        const SizingOptions& o) {
  StiffenedChoice x = skin;
  x.stiffener = stiffener.stiffener;
  x.t2 = stiffener.t2;
  x.e_stiffener = stiffener.e_stiffener;
  x.stiffener_index_tension = stiffener.stiffener_index_tension;
  x.stiffener_index_compression = stiffener.stiffener_index_compression;
  x.web_wrinkling_Pa = o.buckling_knockdown * wrinkling_stress_Pa(x.e_stiffener, s.core.e_Pa, s.core.g_Pa);
  // Crippling is xc min(1, 1.63 / (h/t2)^0.717): below the wrinkling
  // allowable W once h/t2 > (1.63 xc / W)^(1/0.717); 1e-9 of margin for the
  // powers' round-off. Where wrinkling is at least xc, it always governs.
  const double xc = s.ply.xc_Pa, w = x.web_wrinkling_Pa;
  x.web_crippling_slenderness_limit =
      w >= xc ? 0.0 : (w > 0 ? std::pow(1.63 * xc / w, 1 / 0.717) * (1 + 1e-9) : std::numeric_limits<double>::infinity());
  return x;
}

StiffenedChoice make_choice(const PanelSpec& s, const std::vector<double>& skin_layup, int stiffener_plies,
                            const SizingOptions& o) {
  return combine(skin_part(s.ply, skin_layup), stiffener_part(s, stiffener_plies), s, o);
}

struct SectionProperties {
  double ea_per_width = 0;  // N/m
  double ei_per_width = 0;  // N m
};

SectionProperties section_properties(const StiffenedChoice& x, const StiffenedGeometry& g) {
  // One stiffener pitch w1: skin (w1 x t1), flange (w2 x t2) on it, web (t2 x h) on the flange.
  const double w1 = g.spacing_m;
  const double a_skin = x.e_skin_x * w1 * x.t1, a_flange = x.e_stiffener * g.flange_width_m * x.t2,
               a_web = x.e_stiffener * x.t2 * g.web_height_m;
  const double z_skin = 0.5 * x.t1, z_flange = x.t1 + 0.5 * x.t2, z_web = x.t1 + x.t2 + 0.5 * g.web_height_m;
  const double ea = a_skin + a_flange + a_web;
  const double zc = (a_skin * z_skin + a_flange * z_flange + a_web * z_web) / ea;
  const double ei = a_skin * (x.t1 * x.t1 / 12 + (z_skin - zc) * (z_skin - zc)) +
                    a_flange * (x.t2 * x.t2 / 12 + (z_flange - zc) * (z_flange - zc)) +
                    a_web * (g.web_height_m * g.web_height_m / 12 + (z_web - zc) * (z_web - zc));
  return {ea / w1, ei / w1};
}

// What one geometry's reserve factors need besides the load cases: its
// section and every allowable but the panel's shear buckling (the one
// search; see min_reserve).
struct GeometryAllowables {
  SectionProperties sp;
  double skin_nx_cr = 0, skin_nxy_cr = 0, web_allowable = 0, column = 0;
  PlateD panel_d;
  double panel_shear_span_m = 0;
};

GeometryAllowables allowables(const PanelSpec& s, const StiffenedChoice& x, const StiffenedGeometry& g,
                              const SizingOptions& o) {
  GeometryAllowables a;
  a.sp = section_properties(x, g);
  const double clear = g.spacing_m - g.flange_width_m;
  a.skin_nx_cr =
      o.buckling_knockdown * compression_buckling(x.skin_d, s.frame_pitch_m, clear, x.skin_fourth_root).n_cr_N_per_m;
  const double span = std::min(clear, s.frame_pitch_m);
  a.skin_nxy_cr = o.buckling_knockdown * x.skin_shear_constant / (span * span);
  // Web: a one-edge-free flange on a foam foundation; the better of crippling
  // (no foam) and wrinkling on the foam.
  const double slenderness = g.web_height_m / x.t2;
  a.web_allowable = slenderness > x.web_crippling_slenderness_limit
                        ? x.web_wrinkling_Pa
                        : std::max(s.ply.xc_Pa * crippling_ratio_one_edge_free(slenderness), x.web_wrinkling_Pa);
  a.column = o.buckling_knockdown * column_buckling_N_per_m(a.sp.ei_per_width, s.frame_pitch_m);
  a.panel_d = {a.sp.ei_per_width, x.skin_d.d12, x.skin_d.d22, x.skin_d.d66};
  a.panel_shear_span_m = std::min(s.width_m, s.frame_pitch_m);
  return a;
}

// The skin's membrane loads (Nx its share of the common axial strain, Ny,
// Nxy; the safety factor applied) and that strain, of one load case.
struct SkinLoads {
  double strain = 0;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
};
SkinLoads skin_loads(const StiffenedChoice& x, const GeometryAllowables& a, const LoadCase& c, double sf) {
  SkinLoads l;
  l.strain = sf * c.nx_N_per_m / a.sp.ea_per_width;  // common axial strain
  l.n = {l.strain * x.e_skin_x * x.t1, sf * c.ny_N_per_m, sf * c.nxy_N_per_m};
  return l;
}

// The skin's Tsai-Hill reserve factor (0) of one load case.
double skin_tsai_hill_reserve(const PanelSpec& s, const StiffenedChoice& x, const SkinLoads& l) {
  const double fi = max_tsai_hill(s.ply, *x.skin_maps, l.n);
  return fi > 0 ? 1 / std::sqrt(fi) : std::numeric_limits<double>::infinity();
}

// A lower bound of skin_tsai_hill_reserve without its max over the ply
// faces: each face's stresses |T Qbar F n| are at most skin_map_bound |n|
// entry by entry, and the index at most (a0^2 + a0 a1) / X^2 + a1^2 / Y^2 +
// a2^2 / S^2 with the lesser of each tension and compression strength.
// 1e-9 of margin for round-off; 0 (no bound) when it is not a number.
double skin_tsai_hill_reserve_bound(const PanelSpec& s, const StiffenedChoice& x, const SkinLoads& l) {
  const Eigen::Vector3d b = x.skin_map_bound * l.n.cwiseAbs();
  const double xs = std::min(s.ply.xt_Pa, s.ply.xc_Pa), ys = std::min(s.ply.yt_Pa, s.ply.yc_Pa);
  const double r0 = b(0) / xs, r01 = b(1) / xs, r1 = b(1) / ys, r2 = b(2) / s.ply.s12_Pa;
  const double index = (r0 * r0 + r0 * r01 + r1 * r1 + r2 * r2) * (1 + 1e-9);
  if (!std::isfinite(index)) return 0;
  return index > 0 ? 1 / std::sqrt(index) : std::numeric_limits<double>::infinity();
}

// The reserve factors 1 to 4 (tsai_hill_stiffener, skin_buckling,
// web_local_buckling, column_buckling) of one load case.
std::array<double, 4> other_reserves(const StiffenedChoice& x, const GeometryAllowables& a, const LoadCase& c,
                                     const SkinLoads& l, double sf) {
  const double inf = std::numeric_limits<double>::infinity();
  double fs = l.strain * l.strain * (l.strain >= 0 ? x.stiffener_index_tension : x.stiffener_index_compression);
  if (!std::isfinite(fs)) fs = inf;  // as tsai_hill_index: an index that is not a finite number is a failure
  const double skin_compression = std::max(0.0, -l.n(0));
  const double web_stress = std::max(0.0, -l.strain) * x.e_stiffener;
  const double compression = std::max(0.0, -c.nx_N_per_m) * sf;
  return {fs > 0 ? 1 / std::sqrt(fs) : inf,
          combined_reserve_factor(skin_compression, a.skin_nx_cr, sf * std::abs(c.nxy_N_per_m), a.skin_nxy_cr),
          web_stress > 0 ? a.web_allowable / web_stress : inf, compression > 0 ? a.column / compression : inf};
}

// The reserve factors 0 to 4 (tsai_hill_skin, tsai_hill_stiffener,
// skin_buckling, web_local_buckling, column_buckling) of one load case; the
// panel's shear buckling (5) is panel_shear / (sf |Nxy|).
std::array<double, 5> case_reserves(const PanelSpec& s, const StiffenedChoice& x, const GeometryAllowables& a,
                                    const LoadCase& c, const SizingOptions& o) {
  const SkinLoads l = skin_loads(x, a, c, o.safety_factor);
  const auto r = other_reserves(x, a, c, l, o.safety_factor);
  return {skin_tsai_hill_reserve(s, x, l), r[0], r[1], r[2], r[3]};
}

double panel_shear_allowable(const GeometryAllowables& a, const SizingOptions& o) {
  return o.buckling_knockdown * shear_buckling(a.panel_d, a.panel_shear_span_m);
}

// A reserve that is not a number is no reserve: never feasible.
double not_nan(double v) { return std::isnan(v) ? 0.0 : v; }

std::vector<ReserveFactor> reserve_factors(const PanelSpec& s, const StiffenedChoice& x, const StiffenedGeometry& g,
                                           const SizingOptions& o) {
  const GeometryAllowables a = allowables(s, x, g, o);
  const double panel_shear = panel_shear_allowable(a, o);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<ReserveFactor> worst = {{"tsai_hill_skin", inf, ""},      {"tsai_hill_stiffener", inf, ""},
                                      {"skin_buckling", inf, ""},       {"web_local_buckling", inf, ""},
                                      {"column_buckling", inf, ""},     {"panel_shear_buckling", inf, ""}};
  auto keep = [&](std::size_t k, double v, const std::string& c) {
    v = not_nan(v);
    if (v < worst[k].value) worst[k] = {worst[k].constraint, v, c};
  };
  for (const auto& c : s.load_cases) {
    const auto r = case_reserves(s, x, a, c, o);
    for (std::size_t k = 0; k < r.size(); ++k) keep(k, r[k], c.name);
    const double shear = std::abs(c.nxy_N_per_m) * o.safety_factor;
    keep(5, shear > 0 ? panel_shear / shear : inf, c.name);
  }
  return worst;
}

// The least reserve factor of one geometry: min_rf(reserve_factors(...)),
// bit for bit, without building the report. The panel's shear buckling
// search is skipped where its closed-form lower bound already clears the
// other reserves: the minimum is then theirs. min_rf over P / s_c is
// P / max s_c exactly, division being monotone.
double min_reserve(const PanelSpec& s, const StiffenedChoice& x, const StiffenedGeometry& g, const SizingOptions& o) {
  const GeometryAllowables a = allowables(s, x, g, o);
  double m = std::numeric_limits<double>::infinity(), max_shear = 0;
  for (const auto& c : s.load_cases) {
    const SkinLoads l = skin_loads(x, a, c, o.safety_factor);
    for (const double v : other_reserves(x, a, c, l, o.safety_factor)) m = std::min(m, not_nan(v));
    max_shear = std::max(max_shear, std::abs(c.nxy_N_per_m) * o.safety_factor);
  }
  // The skin's Tsai-Hill (a max over its ply faces) only where its bound
  // does not already clear the least reserve so far: the minimum is the same.
  for (const auto& c : s.load_cases) {
    const SkinLoads l = skin_loads(x, a, c, o.safety_factor);
    if (skin_tsai_hill_reserve_bound(s, x, l) >= m) continue;
    m = std::min(m, not_nan(skin_tsai_hill_reserve(s, x, l)));
  }
  if (!(max_shear > 0)) return m;
  const double bound = o.buckling_knockdown * shear_buckling_lower_bound(a.panel_d, a.panel_shear_span_m) / max_shear;
  if (bound >= m) return m;
  return std::min(m, not_nan(panel_shear_allowable(a, o) / max_shear));
}

// Every reserve factor of one geometry as the trust-region search takes
// them, each a constraint of its own: per case the five of case_reserves,
// then the panel's shear buckling under the largest shear; each as its
// logarithm (>= 0 where carried; a reserve that is not a number is no
// reserve). The shear buckling is its closed-form lower bound where that is
// at least 1.25 (it cannot limit there: the search only tells how far
// above) when `decide`, and by the search otherwise; without `decide`
// (the difference points of the last point decided) it is taken the way
// last decided, so that no difference spans the two formulas.
void log_reserves(const PanelSpec& s, const StiffenedChoice& x, const StiffenedGeometry& g, const SizingOptions& o,
                  bool decide, bool& search_shear, std::vector<double>& out) {
  const GeometryAllowables a = allowables(s, x, g, o);
  out.clear();
  out.reserve(5 * s.load_cases.size() + 1);
  auto put = [&](double r) { out.push_back(std::log(std::clamp(not_nan(r), 1e-12, 1e12))); };
  double max_shear = 0;
  for (const auto& c : s.load_cases) {
    const auto r = case_reserves(s, x, a, c, o);
    for (const double v : r) put(v);
    max_shear = std::max(max_shear, std::abs(c.nxy_N_per_m) * o.safety_factor);
  }
  if (!(max_shear > 0)) {
    put(std::numeric_limits<double>::infinity());
    return;
  }
  auto bound = [&] {
    return o.buckling_knockdown * shear_buckling_lower_bound(a.panel_d, a.panel_shear_span_m) / max_shear;
  };
  double value = decide ? bound() : 0.0;
  if (decide) search_shear = !(value >= 1.25);
  if (search_shear) {
    value = panel_shear_allowable(a, o) / max_shear;
  } else if (!decide) {
    value = bound();
  }
  put(value);
}

}  // namespace

double stiffened_mass_per_area(const PanelSpec& s, const StiffenedGeometry& g) {
  const double t2 = g.stiffener_plies * s.ply.ply_thickness_m;
  const double skin = g.skin_layup_deg.size() * s.ply.ply_thickness_m * s.ply.density_kg_per_m3;
  const double stiffener = (g.flange_width_m + g.web_height_m) * t2 * s.ply.density_kg_per_m3 / g.spacing_m;
  const double foam = s.core.density_kg_per_m3 * g.web_height_m * (g.spacing_m - t2) / g.spacing_m;
  return skin + stiffener + foam;
}

std::vector<ReserveFactor> stiffened_reserve_factors(const PanelSpec& s, const StiffenedGeometry& g,
                                                     const SizingOptions& o) {
  return reserve_factors(s, make_choice(s, g.skin_layup_deg, g.stiffener_plies, o), g, o);
}

double stiffened_least_reserve(const PanelSpec& s, const StiffenedGeometry& g, const SizingOptions& o) {
  return min_reserve(s, make_choice(s, g.skin_layup_deg, g.stiffener_plies, o), g, o);
}

namespace {

struct StiffenedData {
  const PanelSpec* spec;
  StiffenedGeometry geometry;  ///< the combination; (h, w1, w2) set to each point evaluated (no copy of its layup)
  const SizingOptions* options;
  const StiffenedChoice* choice;
  int evaluations = 0;
  std::exception_ptr error;  ///< what a constraint threw: rethrown after the optimiser stops
};

StiffenedGeometry with(const StiffenedGeometry& g, const double* x) {
  StiffenedGeometry out = g;
  out.web_height_m = x[0];
  out.spacing_m = x[1];
  out.flange_width_m = x[2];
  return out;
}

// The point x in d's geometry, in place.
const StiffenedGeometry& at(StiffenedData* d, const double* x) {
  d->geometry.web_height_m = x[0];
  d->geometry.spacing_m = x[1];
  d->geometry.flange_width_m = x[2];
  return d->geometry;
}

double stiffened_objective(unsigned, const double* x, double*, void* data) {
  auto* d = static_cast<StiffenedData*>(data);
  return stiffened_mass_per_area(*d->spec, at(d, x));
}

double stiffened_constraint(unsigned, const double* x, double*, void* data) {
  auto* d = static_cast<StiffenedData*>(data);
  d->evaluations++;
  try {
    return 1.0 - min_reserve(*d->spec, *d->choice, at(d, x), *d->options);
  } catch (const InvalidInput&) {
    return 1.0;  // COBYLA stepped outside the geometry the formulas hold for (b_m < 0): infeasible there
  } catch (...) {
    d->error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

double flange_limit(unsigned, const double* x, double*, void*) { return x[2] - 0.5 * x[1]; }  // w2 <= w1 / 2

}  // namespace

namespace {

/// Cells of the web height and bisection steps in StiffenedSearch::lower_bound.
constexpr int kBoundCells = 32;
constexpr int kBoundBisections = 14;

// The stiffened concept's search (size_stiffened): one optimisation of
// (h, w1, w2) per combination of skin layup and stiffener plies that its
// lightest geometry and its mass lower bound do not rule out; with COBYLA
// loose, then refined for the few near the lightest.
struct StiffenedSearch {
  StiffenedSearch(const PanelSpec& spec_, const SizingOptions& o_, const StiffenedOptions& so_)
      : spec(spec_), o(o_), so(so_), max_spacing(std::max(so_.min_spacing_m * 1.0001, spec_.width_m)) {
    governing.load_cases = governing_cases(spec);
    best.design.id = spec.id;
    best.design.mass_per_area_kg_per_m2 = std::numeric_limits<double>::infinity();
  }

  struct Found {
    StiffenedGeometry geometry;
    double mass = 0;
  };
  struct Candidate {
    Found found;
    StiffenedChoice choice;
    double shear_ei = 0;  ///< its skin's (shear_ei), for stage 2's bound
  };

  // The bounds of (h, w1, w2): the flange at most half the largest spacing
  // (the flange limit w2 <= w1 / 2 is a constraint of its own).
  Vector3 lower() const { return {so.min_web_height_m, so.min_spacing_m, so.min_flange_width_m}; }
  Vector3 upper() const { return {so.max_web_height_m, max_spacing, 0.5 * max_spacing}; }

  // The inner optimiser (StiffenedOptions::inner) on (h, w1, w2) from x
  // for one combination; the end point is nudged until feasible (the
  // optimiser may stop a hair outside). Returns false when no feasible end
  // point was reached.
  bool optimise(const StiffenedGeometry& g, const StiffenedChoice& choice, std::vector<double> x, double xtol,
                int maxeval, Found& out) {
    if (so.inner == StiffenedOptions::Inner::TrustRegion) {
      trust_region(g, choice, x, xtol, maxeval);
    } else {
      cobyla(g, choice, x, xtol, maxeval);
    }
    return finish_optimum(g, choice, x, out);
  }

  // The trust-region search (trust_region.hpp) on u = the logarithms of
  // (h, w1, w2) scaled to [0, 1] between their bounds: the reserve factors
  // are close to powers of the dimensions, so their logarithms are close to
  // linear there, and the flange limit w2 <= w1 / 2 is linear too. From x,
  // to x; at most `maxeval` COBYLA evaluations' worth: 4 times as many
  // evaluations, 4 a step (a point and its 3 differences).
  void trust_region(const StiffenedGeometry& g0, const StiffenedChoice& choice, std::vector<double>& x, double xtol,
                    int maxeval) {
    const Vector3 lo = lower(), hi = upper();
    Vector3 l0, range;
    for (int i = 0; i < 3; ++i) {
      l0[i] = std::log(lo[i]);
      range[i] = std::max(std::log(hi[i]) - l0[i], 1e-12);  // a dimension held at its bound: a range of round-off
    }
    // What the problem's functions need, behind one pointer (no allocation
    // for the std::function).
    struct Context {
      const StiffenedSearch& search;
      const StiffenedChoice& choice;
      StiffenedGeometry& g;
      const Vector3 &l0, &range;
      bool search_shear = true;
      const StiffenedGeometry& at(const double* u) {
        g.web_height_m = std::exp(l0[0] + range[0] * u[0]);
        g.spacing_m = std::exp(l0[1] + range[1] * u[1]);
        g.flange_width_m = std::exp(l0[2] + range[2] * u[2]);
        return g;
      }
    };
    scratch.skin_layup_deg = g0.skin_layup_deg;
    scratch.stiffener_plies = g0.stiffener_plies;
    Context context{*this, choice, scratch, l0, range};
    TrustRegionProblem& problem = problem_;
    problem.objective = [c = &context](const double* u) { return stiffened_mass_per_area(c->search.spec, c->at(u)); };
    problem.constraints = [c = &context](const double* u, bool derivative, std::vector<double>& out) {
      try {
        log_reserves(c->search.governing, c->choice, c->at(u), c->search.o, !derivative, c->search_shear, out);
      } catch (const InvalidInput&) {
        return false;  // outside where the formulas hold
      }
      return true;
    };
    problem.linear.clear();
    // log w1 + log(1/2) - log w2 >= 0, over range[2].
    problem.linear.push_back({{0, range[1] / range[2], -1}, (l0[2] - l0[1] - std::log(0.5)) / range[2]});
    TrustRegionOptions to;
    to.tolerance = xtol;
    to.max_evaluations = 4 * maxeval;
    Vector3 u0;
    for (int i = 0; i < 3; ++i) u0[i] = std::clamp((std::log(std::max(x[i], lo[i])) - l0[i]) / range[i], 0.0, 1.0);
    const TrustRegionResult r = minimise_trust_region(problem, u0, to);
    best.design.evaluations += r.evaluations;
    const StiffenedGeometry& end = context.at(r.u.data());
    x = {end.web_height_m, end.spacing_m, end.flange_width_m};
  }

  // NLopt's COBYLA on (h, w1, w2) from x, to x, on the least reserve factor.
  void cobyla(const StiffenedGeometry& g, const StiffenedChoice& choice, std::vector<double>& x, double xtol,
              int maxeval) {
    StiffenedData data{&governing, g, &o, &choice, 0, nullptr};
    nlopt::opt opt(nlopt::LN_COBYLA, 3);
    const Vector3 lo = lower(), hi = upper();
    opt.set_lower_bounds(std::vector<double>(lo.begin(), lo.end()));
    opt.set_upper_bounds(std::vector<double>(hi.begin(), hi.end()));
    opt.set_min_objective(stiffened_objective, &data);
    opt.add_inequality_constraint(stiffened_constraint, &data, 1e-9);
    opt.add_inequality_constraint(flange_limit, nullptr, 1e-12);
    opt.set_xtol_rel(xtol);
    opt.set_maxeval(maxeval);
    opt.set_initial_step({0.1 * (so.max_web_height_m - so.min_web_height_m), 0.1 * (max_spacing - so.min_spacing_m),
                          0.05 * max_spacing});
    double f = 0;
    try {
      opt.optimize(x, f);
    } catch (const std::exception&) {
      // roundoff or maxeval: the end point is checked by optimise
    }
    if (data.error) std::rethrow_exception(data.error);
    best.design.evaluations += data.evaluations;
  }

  // The optimiser's end point x brought within the bounds and the flange
  // limit (it may end a hair outside, where the formulas do not hold), then
  // nudged until feasible. Returns false when no feasible point was reached.
  bool finish_optimum(const StiffenedGeometry& g, const StiffenedChoice& choice, const std::vector<double>& x,
                      Found& out) {
    StiffenedGeometry found = with(g, x.data());
    found.web_height_m = std::clamp(found.web_height_m, so.min_web_height_m, so.max_web_height_m);
    found.spacing_m = std::clamp(found.spacing_m, so.min_spacing_m, max_spacing);
    found.flange_width_m = std::min(0.5 * found.spacing_m, std::max(so.min_flange_width_m, found.flange_width_m));
    for (int guard = 0; guard < 40 && min_reserve(governing, choice, found, o) < 1; ++guard) {
      found.web_height_m = std::min(so.max_web_height_m, found.web_height_m * 1.002 + 1e-6);
      found.spacing_m = std::max(so.min_spacing_m, found.spacing_m * 0.998);
      found.flange_width_m = std::min(0.5 * found.spacing_m, found.flange_width_m);
    }
    // Feasible under every case (not only the governing ones): the least
    // reserve of the full report, bit for bit, without building it (only
    // the design picked gets its report, refine()).
    if (min_reserve(spec, choice, found, o) < 1) return false;
    out.geometry = found;
    out.mass = stiffened_mass_per_area(spec, found);
    return true;
  }

  // What every feasible geometry of a choice needs, from the load cases
  // alone (docs/panel.md, "Bounds"). With a = (w2 + h) / w1, the
  // stiffeners' area per width over t2, the axial stiffness per width is
  // EA = E0 + E1 a (E0 = E_skin t1, E1 = E_stiffener t2). Per compression
  // case N (safety factor applied):
  // - stiffener Tsai-Hill: EA >= |N| sqrt(index at unit strain), also in tension;
  // - skin buckling at the narrowest bay the geometry allows (w1 - w2 >=
  //   w1 / 2 >= w1_min / 2; both allowables fall as the bay widens):
  //   |N| E0 / EA <= N_cr (1 - (sf |Nxy| / Nxy_cr)^2); shear alone at
  //   Nxy_cr or more rules the choice out;
  // - web: EA >= |N| E_stiffener / (the web's allowable);
  // - column: EI per width >= |N| L^2 / (kd pi^2);
  // and the panel's shear buckling shear_ei (from the skin's shear_ei).
  struct Needs {
    bool possible = true;
    double ea = 0;         ///< N/m, strength and skin buckling
    double column_ei = 0;  ///< N m, column and panel shear buckling
    double web_load = 0;   ///< N/m, the largest compression
  };
  Needs needs(const StiffenedChoice& x, double shear_ei) const {
    Needs n;
    const double sf = o.safety_factor, pitch = spec.frame_pitch_m;
    const double e0 = x.e_skin_x * x.t1;
    const double bay = 0.5 * so.min_spacing_m, span = std::min(bay, pitch);
    const double skin_ncr = o.buckling_knockdown * compression_buckling(x.skin_d, pitch, bay).n_cr_N_per_m;
    const double skin_scr = o.buckling_knockdown * x.skin_shear_constant / (span * span);
    for (const auto& c : governing.load_cases) {
      const double load = sf * c.nx_N_per_m, rs = sf * std::abs(c.nxy_N_per_m) / skin_scr;
      const double room = 1 - rs * rs;  // of the skin's compression allowable, with the shear
      if (!(room > -1e-9)) n.possible = false;
      if (load > 0) n.ea = std::max(n.ea, load * std::sqrt(x.stiffener_index_tension));
      if (load < 0) {
        n.ea = std::max({n.ea, -load * std::sqrt(x.stiffener_index_compression),
                         room > 0 ? e0 * -load / (skin_ncr * room) : std::numeric_limits<double>::infinity()});
        n.column_ei = std::max(n.column_ei, -load * pitch * pitch / (o.buckling_knockdown * M_PI * M_PI));
        n.web_load = std::max(n.web_load, -load);
      }
    }
    if (!std::isfinite(n.ea)) n.possible = false;
    n.column_ei = std::max(n.column_ei, shear_ei);
    return n;
  }

  // The least EI per width (the panel's D11) for the panel's shear
  // buckling, from the skin alone (shear_buckling_least_d11).
  double shear_ei(const StiffenedChoice& skin) const {
    double shear = 0;
    for (const auto& c : governing.load_cases) shear = std::max(shear, o.safety_factor * std::abs(c.nxy_N_per_m));
    const double b = std::min(spec.width_m, spec.frame_pitch_m);
    return shear > 0 ? shear_buckling_least_d11(skin.skin_d, b, shear / o.buckling_knockdown) : 0.0;
  }

  // The mass per area of a choice's skin and stiffeners of area ratio a and web height h, at least.
  double least_mass(const StiffenedChoice& x, double a, double h) const {
    return x.skin_mass_kg_per_m2 + spec.ply.density_kg_per_m3 * x.t2 * a +
           spec.core.density_kg_per_m3 * (1 - x.t2 / so.min_spacing_m) * h;
  }

  // A lower bound of the mass of every feasible geometry of a choice (+inf
  // when none can be; docs/panel.md, "Bounds"): least_mass minimised over
  // cells of the web height h, with in each cell the least area ratio a that
  // - geometry allows: a >= (w2_min + h) / w1_max, a <= 1/2 + h / w1_min;
  // - strength, skin buckling and the web allow (Needs; the web's
  //   allowable falls with h: taken at the cell's least h);
  // - the column allows: EI per width is at most its largest over the
  //   split of a between web (v = h / w1) and flange (a - v), a concave
  //   quadratic in v, with the cell's greatest h (at a fixed split EI grows
  //   with h); that largest EI grows with a: bisection.
  // Stops at the first cell below `stop`: the value returned is then below
  // it too, but not the least.
  double lower_bound(const StiffenedChoice& x, const Needs& n, double stop) const {
    const double inf = std::numeric_limits<double>::infinity();
    if (!n.possible) return inf;
    const double t1 = x.t1, t2 = x.t2, e0 = x.e_skin_x * t1, e1 = x.e_stiffener * t2;
    const double w1_min = so.min_spacing_m, w1_max = max_spacing, w2_min = so.min_flange_width_m;
    const double h_min = so.min_web_height_m, h_max = so.max_web_height_m;
    double least = inf;
    for (int i = 0; i < kBoundCells; ++i) {
      const double hl = h_min + (h_max - h_min) * i / kBoundCells, hh = h_min + (h_max - h_min) * (i + 1) / kBoundCells;
      const double slenderness = hl / t2, wrinkling = x.web_wrinkling_Pa;  // as allowables()
      const double web_allowable = slenderness > x.web_crippling_slenderness_limit
                                       ? wrinkling
                                       : std::max(spec.ply.xc_Pa * crippling_ratio_one_edge_free(slenderness), wrinkling);
      double a = std::max({(w2_min + hl) / w1_max, (n.ea - e0) / e1, (n.web_load * x.e_stiffener / web_allowable - e0) / e1});
      const double a_max = 0.5 + hh / w1_min;
      if (a > a_max || least_mass(x, a, hl) >= least) continue;
      if (n.column_ei > 0) {
        const double zs = 0.5 * t1, zf = t1 + 0.5 * t2, zw = t1 + t2 + 0.5 * hh;
        const double ss = zs * zs + t1 * t1 / 12, sf2 = zf * zf + t2 * t2 / 12, sw = zw * zw + hh * hh / 12;
        auto largest_ei = [&](double ratio) {
          const double v_lo = std::max({hl / w1_max, ratio - 0.5, 0.0});
          const double v_hi = std::min(hh / w1_min, ratio - w2_min / w1_max);
          if (v_lo > v_hi * (1 + 1e-12)) return -inf;
          const double total = e0 + e1 * ratio, p = e0 * ss + e1 * ratio * sf2, q = e1 * (sw - sf2);
          const double m0 = e0 * zs + e1 * ratio * zf, m1 = e1 * (zw - zf);
          const double v = std::clamp((q * total / (2 * m1) - m0) / m1, std::min(v_lo, v_hi), v_hi);
          return p + q * v - (m0 + m1 * v) * (m0 + m1 * v) / total;
        };
        if (largest_ei(a_max) < n.column_ei) continue;
        if (largest_ei(a) < n.column_ei) {
          // The cell's value is least_mass at the bisection's last lo, in
          // [a, a_max]: known below `stop` once least_mass(hi) is (returned:
          // only the comparison is asked then), and of no use once
          // least_mass(lo) is at least the least so far. Either way the
          // comparisons, and the value where none stops, are the same as
          // after the full bisection.
          double lo = a, hi = a_max;  // largest_ei(lo) < column_ei <= largest_ei(hi)
          bool no_use = false;
          for (int it = 0; it < kBoundBisections && !no_use; ++it) {
            if (least_mass(x, hi, hl) < stop) return least_mass(x, hi, hl);
            const double mid = 0.5 * (lo + hi);
            (largest_ei(mid) >= n.column_ei ? hi : lo) = mid;
            no_use = least_mass(x, lo, hl) >= least;
          }
          if (no_use) continue;
          a = lo;
        }
      }
      least = std::min(least, least_mass(x, a, hl));
      if (least < stop) break;
    }
    return least;
  }

  // Stage 1: every combination of skin layup and stiffener plies that its
  // lightest geometry and its lower bound do not rule out, optimised to
  // scan_tolerance (the trust region's 0.1 %, COBYLA's loose 1 % of a
  // dimension, at most 25 evaluations' worth); loose_best is the lightest found.
  std::vector<Candidate> scan() {
    std::vector<Candidate> candidates;
    for (int k1 = 1; k1 <= so.max_skin_plies; ++k1) {
      const double skin_mass = k1 * spec.ply.ply_thickness_m * spec.ply.density_kg_per_m3;
      if (skin_mass >= loose_best) break;
      for (int n45 = 0; n45 <= k1; ++n45) {
        double previous_mass = std::numeric_limits<double>::infinity();
        std::unique_ptr<StiffenedChoice> skin;  // this skin's part of every choice, once needed
        // Whether the combination of this skin with k2 stiffener plies may
        // come within the margin of the lightest: its lower bound is below. Checked
        // once per k2: loose_best only falls, so a "may" stays true. Where it
        // may not, bounds[k2] is the bound itself (lower_bound did not stop
        // early); where it may, only a value above it.
        std::vector<double> bounds(so.max_stiffener_plies + 1);
        std::vector<int> may_matter(so.max_stiffener_plies + 1, -1);
        double skin_shear_ei = -1;
        auto matters = [&](int k2) {
          if (may_matter[k2] < 0) {
            const StiffenedChoice c = combine(*skin, stiffener(k2), spec, o);
            if (skin_shear_ei < 0) skin_shear_ei = shear_ei(c);
            bounds[k2] = lower_bound(c, needs(c, skin_shear_ei), margin * loose_best);
            may_matter[k2] = bounds[k2] < margin * loose_best;
          }
          return may_matter[k2] == 1;
        };
        for (int k2 = 1; k2 <= so.max_stiffener_plies; ++k2) {
          StiffenedGeometry g;
          g.skin_layup_deg = facing_layup(k1, n45);
          g.stiffener_plies = k2;
          // Lower bound of this combination's mass: the lightest geometry.
          StiffenedGeometry lightest = g;
          lightest.web_height_m = so.min_web_height_m;
          lightest.spacing_m = max_spacing;
          lightest.flange_width_m = so.min_flange_width_m;
          if (stiffened_mass_per_area(spec, lightest) >= loose_best) break;
          best.design.layups_tried++;
          if (!skin) skin = std::make_unique<StiffenedChoice>(cached_skin_part(spec, g.skin_layup_deg));
          const StiffenedChoice choice = combine(*skin, stiffener(k2), spec, o);
          // Start from the stiffest corner, which is feasible when anything is.
          const std::vector<double> x = {so.max_web_height_m, so.min_spacing_m, 0.5 * so.min_spacing_m};
          const double start = min_reserve(governing, choice, with(g, x.data()), o);
          if (start < 1) {
            if (start > best_infeasible_rf) {
              best_infeasible_rf = start;
              best_infeasible_geometry = with(g, x.data());  // its report only if nothing is feasible
            }
            continue;
          }
          // A combination whose lower bound is `margin` times the lightest
          // found or more can be neither refined (stage 2 refines only those
          // within the margin of the lightest) nor the lightest (the margin
          // is 1 for the trust region's precise optima). Left out, with the rest of this
          // skin, when none of those may matter either, or when its optimum,
          // at least its bound, would be growing (see below); otherwise run,
          // so that the heuristic's chain is the same. Every design is the
          // same as without (docs/panel.md, "Bounds").
          if (so.bound_pruning && std::isfinite(loose_best) && !matters(k2)) {
            bool rest = false;
            for (int later = k2 + 1; later <= so.max_stiffener_plies && !rest; ++later) rest = matters(later);
            if (!rest || bounds[k2] > previous_mass) break;
          }
          Found found;
          if (!optimise(g, choice, x, scan_tolerance, 25, found)) continue;
          // Heuristic: for one skin, the optimum mass is unimodal in the
          // stiffener ply count; stop once it grows (docs/panel.md).
          const bool growing = found.mass > previous_mass;
          previous_mass = std::min(previous_mass, found.mass);
          loose_best = std::min(loose_best, found.mass);
          if (skin_shear_ei < 0) skin_shear_ei = shear_ei(choice);
          candidates.push_back({found, choice, skin_shear_ei});
          if (growing) break;
        }
      }
    }
    return candidates;
  }

  // Stage 2 (COBYLA): the combinations within 5 % of the lightest refined
  // from there (0.1 %, 60 evaluations): far below manufacturing tolerances,
  // at a third of the cost of refining them all; but those whose lower
  // bound is no lighter than the lightest refined before them. With the
  // trust region, the lightest of stage 1 is picked.
  void refine(const std::vector<Candidate>& candidates) {
    const StiffenedChoice* picked = nullptr;  // the lightest's combination
    for (const auto& c : candidates) {
      if (c.found.mass > margin * loose_best) continue;
      if (precise) {
        // The scan's optima are the designs: the lightest is picked.
        if (c.found.mass < best.design.mass_per_area_kg_per_m2) {
          best.design.status = SizingStatus::Feasible;
          best.design.mass_per_area_kg_per_m2 = c.found.mass;
          best.geometry = c.found.geometry;
          picked = &c.choice;
        }
        continue;
      }
      // No lighter than the lightest refined one: it cannot be picked.
      const double lightest = best.design.mass_per_area_kg_per_m2;
      if (so.bound_pruning && std::isfinite(lightest) && lower_bound(c.choice, needs(c.choice, c.shear_ei), lightest) >= lightest) {
        continue;
      }
      const auto& g0 = c.found.geometry;
      Found refined;
      const Found* pick = &c.found;
      if (optimise(g0, c.choice, {g0.web_height_m, g0.spacing_m, g0.flange_width_m}, 1e-3, 60, refined) &&
          refined.mass < c.found.mass) {
        pick = &refined;
      }
      if (pick->mass < best.design.mass_per_area_kg_per_m2) {
        best.design.status = SizingStatus::Feasible;
        best.design.mass_per_area_kg_per_m2 = pick->mass;
        best.geometry = pick->geometry;
        picked = &c.choice;
      }
    }
    // The report (every case, named), of the design picked only.
    if (picked) best.design.reserve_factors = reserve_factors(spec, *picked, best.geometry, o);
  }

  // The stiffener's part of a choice of k2 plies, computed once per panel.
  const StiffenedChoice& stiffener(int k2) {
    auto& part = stiffeners[k2];
    if (!part) part = std::make_unique<StiffenedChoice>(stiffener_part(spec, k2));
    return *part;
  }

  const PanelSpec& spec;
  PanelSpec governing = spec;  ///< the cases that can limit (governing_cases): the search's checks; the report takes all
  const SizingOptions& o;
  const StiffenedOptions& so;
  const double max_spacing;
  std::map<int, std::unique_ptr<StiffenedChoice>> stiffeners;
  StiffenedDesign best;
  std::vector<ReserveFactor> best_infeasible;  ///< the report of best_infeasible_geometry, once asked
  StiffenedGeometry best_infeasible_geometry;  ///< the stiffest corner of the combination nearest to feasible
  double best_infeasible_rf = -1;
  double loose_best = std::numeric_limits<double>::infinity();
  /// The trust-region search ends within 0.1 % of a dimension of its
  /// optimum: one stage, every combination to that, and a combination is
  /// left out only when its bound is no lighter than the lightest found.
  /// COBYLA runs loose (1 %, 25 evaluations) and refines the combinations
  /// within 5 % of the lightest (refine).
  const bool precise = so.inner == StiffenedOptions::Inner::TrustRegion;
  const double scan_tolerance = precise ? 1e-3 : 1e-2;
  const double margin = precise ? 1.0 : 1.05;
  StiffenedGeometry scratch;      ///< the trust region's point being evaluated
  TrustRegionProblem problem_;    ///< its problem, set per combination
};

}  // namespace

double stiffened_mass_lower_bound(const PanelSpec& spec, const std::vector<double>& skin_layup_deg, int stiffener_plies,
                                  const SizingOptions& o, const StiffenedOptions& so) {
  validate(spec);
  validate(o);
  require_in_range("stiffened_mass_lower_bound", "stiffener_plies", stiffener_plies, 1, 100);
  if (skin_layup_deg.empty()) throw InvalidInput("stiffened_mass_lower_bound: the skin layup has no ply");
  const StiffenedSearch search(spec, o, so);
  const StiffenedChoice x = make_choice(spec, skin_layup_deg, stiffener_plies, o);
  return search.lower_bound(x, search.needs(x, search.shear_ei(x)), -std::numeric_limits<double>::infinity());
}

StiffenedDesign size_stiffened(const PanelSpec& spec, const SizingOptions& o, const StiffenedOptions& so) {
  validate(spec);
  validate(o);
  trim_skin_cache();
  StiffenedSearch search(spec, o, so);
  search.refine(search.scan());
  StiffenedDesign& best = search.best;
  PanelDesign& d = best.design;
  if (d.status == SizingStatus::Infeasible && search.best_infeasible_rf >= 0) {
    const StiffenedGeometry& g = search.best_infeasible_geometry;
    search.best_infeasible = stiffened_reserve_factors(spec, g, o);
  }
  if (!finish(d, spec, search.best_infeasible,
              std::to_string(so.max_skin_plies) + " skin plies, " + std::to_string(so.max_stiffener_plies) +
                  " stiffener plies, web up to " + format_value(so.max_web_height_m) + " m")) {
    return std::move(best);
  }
  const StiffenedChoice x = make_choice(spec, best.geometry.skin_layup_deg, best.geometry.stiffener_plies, o);
  const SectionProperties sp = section_properties(x, best.geometry);
  d.facing_layup_deg = best.geometry.skin_layup_deg;
  d.facing_thickness_m = x.t1;
  d.height_m = x.t1 + x.t2 + best.geometry.web_height_m;
  // Equivalent: membrane A of skin + smeared stiffeners, bending D11 of the
  // stiffened section, D22 and D66 of the skin.
  Abd smeared = x.skin_abd;
  smeared.a(0, 0) += x.e_stiffener * x.t2 * (best.geometry.flange_width_m + best.geometry.web_height_m) / best.geometry.spacing_m;
  smeared.d(0, 0) = sp.ei_per_width;
  const double skin_mass = x.skin->mass_per_area_kg_per_m2();
  d.equivalent = equivalent_of(smeared, d.mass_per_area_kg_per_m2, skin_mass / d.mass_per_area_kg_per_m2,
                               std::max(d.height_m, 2.5 * o.equivalent_skin_thickness_m),
                               o.equivalent_skin_thickness_m, spec.core.g_Pa);
  return std::move(best);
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
}  // namespace

EquivalentPanel equivalent_of(const Abd& s, double mass, double skin_fraction, double height, double requested_ts,
                              double core_shear) {
  EquivalentPanel e;
  if (!(height > 2 * requested_ts)) {
    throw InvalidInput("equivalent panel: height_m = " + format_value(height) +
                       " must exceed twice the equivalent skin thickness " + format_value(2 * requested_ts));
  }
  // A = 2 ts Qs + tc Qc;  D = alpha Qs + beta Qc, solved per component.
  // A symmetric two-material panel can only have D/A between the core-only
  // value beta/tc = tc^2/12 and the skins-only value alpha/(2 ts). Two things
  // fall outside: (1) a skin thicker than the design's facings would need a
  // negative core: the skin is thinned (10 % steps) until both Qs and Qc are
  // positive definite (Qc's least eigenvalue at least 1e-6 of Qs's largest);
  // (2) a stiffened panel's transverse D22, D66 (the skin alone, about its own
  // mid-plane) lie below the core-only value: those entries are raised to it,
  // keeping A exact (docs/panel.md). Thin enough skins always work.
  Eigen::Matrix3d qs, qc;
  auto definite = [](const Eigen::Matrix3d& q, double floor) {
    return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(q).eigenvalues().minCoeff() >= floor;
  };
  // A symmetric matrix's least eigenvalue is at most its least diagonal entry
  // and its largest at least its largest: a diagonal entry below the floor
  // by more than the eigensolver's round-off already fails the test, without
  // the two eigensolves (most steps of the thinning below end so). Only what
  // is computed is skipped: every decision, and so every equivalent panel,
  // is the same.
  auto surely_not_definite = [](const Eigen::Matrix3d& q, double floor, double norm) {
    return q.diagonal().minCoeff() < floor - 1e-9 * norm;
  };
  auto solve = [&](double ts, bool clamp) {
    const double tc = height - 2 * ts;
    const double alpha = 2.0 / 3.0 * (std::pow(tc / 2 + ts, 3) - std::pow(tc / 2, 3));
    const double beta = tc * tc * tc / 12.0;
    const double det = 2 * ts * beta - tc * alpha;
    Eigen::Matrix3d d = s.d;
    if (clamp) {
      const double lo = beta / tc * (1 + 1e-3), hi = alpha / (2 * ts) * (1 - 1e-3);
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
          if (s.a(i, j) > 0) d(i, j) = std::clamp(s.d(i, j), lo * s.a(i, j), hi * s.a(i, j));
        }
      }
    }
    qs = (beta * s.a - tc * d) / det;
    qc = (2 * ts * d - alpha * s.a) / det;
    const double norm = std::max(qs.cwiseAbs().maxCoeff(), qc.cwiseAbs().maxCoeff());
    if (surely_not_definite(qs, 0, norm) || surely_not_definite(qc, 1e-6 * qs.diagonal().maxCoeff(), norm)) return false;
    const auto qs_eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(qs).eigenvalues();
    const double scale = qs_eigenvalues.maxCoeff();
    return qs_eigenvalues.minCoeff() >= 0 && definite(qc, 1e-6 * scale);
  };
  double ts = requested_ts;
  bool found = false;
  for (int step = 0; step <= 200 && !found; ++step, ts *= 0.9) found = solve(ts, false);
  if (found) {
    ts /= 0.9;
  } else {
    for (ts = requested_ts; ts > 1e-3 * requested_ts && !found; ts *= 0.9) found = solve(ts, true);
    if (found) ts /= 0.9;
  }
  if (!found) {
    throw InvalidInput("equivalent panel: no skin thickness up to " + format_value(requested_ts) +
                       " m reproduces A and D with a positive core (height " + format_value(height) + " m)");
  }
  const double tc = height - 2 * ts;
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
  Abd out;
  out.a = domain::membrane_stiffness(e);
  out.b.setZero();
  out.d = domain::bending_stiffness(e);
  return out;
}

}  // namespace flexmdo::panel
