#include "flexmdo/loads/bulk_data_export.hpp"
#include "flexmdo/loads/free_field.hpp"

#include "flexmdo/util/errors.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace flexmdo::loads {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

using free_field::Card;
using free_field::real;

struct Axes {
  Vector3d d, e2, e3;
};

}  // namespace

BulkDataExport export_bulk_data(const LinearModel& model, const BulkDataExportOptions& o) {
  const Aircraft& a = model.aircraft();
  if (a.stick) throw InvalidInput("export-bdf: aircraft '" + a.name + "' is a Nastran aircraft already (" + a.stick->model.source + ")");
  require_in_range("export-bdf", "rigid_factor", o.rigid_factor, 1e2, 1e8);
  const auto& beams = a.beams;
  const int nb = static_cast<int>(beams.size());
  // The stations (one per node, beam by beam) carry the nodes' positions and
  // the surfaces' element axes.
  std::vector<std::vector<int>> station(nb);
  for (std::size_t s = 0; s < model.stations().size(); ++s) station[model.stations()[s].beam].push_back(static_cast<int>(s));
  auto position = [&](int b, std::size_t i) { return model.stations()[station[b][i]].position_m; };
  auto element_axes = [&](int b, std::size_t e) {
    Axes x;
    if (is_fuselage(beams[b].role)) {
      x.d = (position(b, e + 1) - position(b, e)).normalized();
      x.e2 = Vector3d::UnitY();
      x.e3 = Vector3d::UnitZ();
    } else {
      const Matrix3d& m = model.stations()[station[b][e]].axes;
      x.d = m.col(0);
      x.e2 = m.col(1);
      x.e3 = m.col(2);
    }
    return x;
  };
  // GRID 1: where the fuselage beams start.
  std::vector<int> fuselages;
  for (int b = 0; b < nb; ++b) if (is_fuselage(beams[b].role)) fuselages.push_back(b);
  const Vector3d origin = fuselages.empty() ? Vector3d::Zero() : position(fuselages.front(), 0);
  for (int b : fuselages) {
    if ((position(b, 0) - origin).norm() > 1e-9) {
      throw InvalidInput("export-bdf: the fuselage beams start at different points (beam '" + beams[b].name +
                         "'); the deck's reference GRID 1 is where both start");
    }
  }
  BulkDataExport out;
  std::ostringstream d;
  d << "$ flexmdo-loads export-bdf: aircraft '" << a.name << "' as bulk data (free field, SI, basic = body axes).\n"
    << "$ Axial and in-plane stiffness, rigid in the case file, are " << real(o.rigid_factor)
    << " times the bending stiffness.\n$ Read back with aircraft: {nastran_bulk_data, reference_grid: 1, beams: [{grids}]}.\n"
    << "BEGIN BULK\n";
  d << Card("MAT1").i(1).r(o.e_Pa).r(o.g_Pa).line();
  d << Card("GRID").i(1).blank().r(origin.x()).r(origin.y()).r(origin.z()).line();
  out.chains.assign(nb, {});
  int property = 0, element = 0, mass = 0, link = 0;
  for (int b = 0; b < nb; ++b) {
    const Beam& beam = beams[b];
    const std::size_t ns = beam.sections.size();
    const bool fus = is_fuselage(beam.role);
    for (std::size_t i = 0; i < ns; ++i) {
      const int id = (fus && i == 0) ? 1 : 1000 * (b + 1) + static_cast<int>(i);
      out.chains[b].push_back(id);
      if (id == 1) continue;
      const Vector3d p = position(b, i);
      d << Card("GRID").i(id).blank().r(p.x()).r(p.y()).r(p.z()).line();
    }
    if (!fus) {
      // Hung on the nearest fuselage node by a rigid arm (GRID 1 at a root).
      int parent = 1;
      double best = std::numeric_limits<double>::infinity();
      for (int f : fuselages) {
        for (std::size_t i = 0; i < beams[f].sections.size(); ++i) {
          const double dist = (position(f, i) - beam.attach_m).norm();
          if (dist < best) {
            best = dist;
            parent = i == 0 ? 1 : 1000 * (f + 1) + static_cast<int>(i);
          }
        }
      }
      d << Card("RBE2").i(90000 + (++link)).i(parent).i(123456).i(out.chains[b][0]).line();
    }
    for (std::size_t e = 0; e + 1 < ns; ++e) {
      const Section& s0 = beam.sections[e];
      const Section& s1 = beam.sections[e + 1];
      const Axes x = element_axes(b, e);
      const double gj = 0.5 * (s0.gj_N_m2 + s1.gj_N_m2);
      double i1 = 0, i2 = 0, area = 0;
      if (fus) {  // plane 1 (x-y, v = y): bending about z
        i1 = 0.5 * (s0.ei_z_N_m2 + s1.ei_z_N_m2) / o.e_Pa;
        i2 = 0.5 * (s0.ei_y_N_m2 + s1.ei_y_N_m2) / o.e_Pa;
        area = o.rigid_factor * std::max(i1, i2);
      } else {    // plane 1 (x-y, v = chord): in plane, near rigid; plane 2: normal bending
        i2 = 0.5 * (s0.ei_normal_N_m2 + s1.ei_normal_N_m2) / o.e_Pa;
        i1 = o.rigid_factor * i2;
        area = o.rigid_factor * i2;
      }
      d << Card("PBAR").i(++property).i(1).r(area).r(i1).r(i2).r(gj / o.g_Pa).line();
      d << Card("CBAR").i(++element).i(property).i(out.chains[b][e]).i(out.chains[b][e + 1]).r(x.e2.x()).r(x.e2.y())
               .r(x.e2.z()).line();
    }
    // Sections as CONM2s: offsets and inertias in the node's axes (the
    // inboard element's), half in each side's at a kink.
    for (std::size_t i = 0; i < ns; ++i) {
      const Section& s = beam.sections[i];
      const bool kink = i > 0 && i + 1 < ns && (element_axes(b, i - 1).d - element_axes(b, i).d).norm() > 1e-12;
      std::vector<std::pair<Axes, double>> parts;
      if (kink) parts = {{element_axes(b, i - 1), 0.5}, {element_axes(b, i), 0.5}};
      else parts = {{element_axes(b, i == 0 ? 0 : i - 1), 1.0}};
      for (const auto& [x, share] : parts) {
        const Vector3d offset = s.cg_offset_y_m * x.e2 + s.cg_offset_z_m * x.e3;
        const double m = share * s.mass_kg;
        const double ixx_cg = share * s.inertia_xx_kg_m2 - m * offset.squaredNorm();
        Matrix3d r;
        r << x.d, x.e2, x.e3;
        const Matrix3d j = r * Vector3d(ixx_cg, share * s.inertia_yy_kg_m2, share * s.inertia_zz_kg_m2).asDiagonal() *
                           r.transpose();
        // Nastran's signs of the products of inertia: I21 = -J_yx, ...
        d << Card("CONM2").i(++mass).i(out.chains[b][i]).i(0).r(m).r(offset.x()).r(offset.y()).r(offset.z()).blank()
                 .r(j(0, 0)).r(-j(1, 0)).r(j(1, 1)).r(-j(2, 0)).r(-j(2, 1)).r(j(2, 2)).line();
      }
    }
  }
  d << "ENDDATA\n";
  out.deck = d.str();
  return out;
}

}  // namespace flexmdo::loads
