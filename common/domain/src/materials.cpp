#include "flexmdo/domain/materials.hpp"

#include "flexmdo/util/errors.hpp"

#include <cmath>

namespace flexmdo::domain {

void validate(const PlyMaterial& m) {
  const std::string where = "ply material '" + m.name + "'";
  require_positive(where, "e1_Pa", m.e1_Pa);
  require_positive(where, "e2_Pa", m.e2_Pa);
  require_positive(where, "g12_Pa", m.g12_Pa);
  const double nu_max = std::sqrt(m.e1_Pa / m.e2_Pa);
  require_in_range(where, "nu12", m.nu12, 0.0, nu_max * (1 - 1e-9));
  require_positive(where, "density_kg_per_m3", m.density_kg_per_m3);
  require_positive(where, "ply_thickness_m", m.ply_thickness_m);
  require_positive(where, "xt_Pa", m.xt_Pa);
  require_positive(where, "xc_Pa", m.xc_Pa);
  require_positive(where, "yt_Pa", m.yt_Pa);
  require_positive(where, "yc_Pa", m.yc_Pa);
  require_positive(where, "s12_Pa", m.s12_Pa);
}

void validate(const CoreMaterial& c) {
  const std::string where = "core material '" + c.name + "'";
  require_positive(where, "e_Pa", c.e_Pa);
  require_positive(where, "g_Pa", c.g_Pa);
  require_positive(where, "density_kg_per_m3", c.density_kg_per_m3);
  require_positive(where, "compressive_strength_Pa", c.compressive_strength_Pa);
  require_positive(where, "shear_strength_Pa", c.shear_strength_Pa);
}

}  // namespace flexmdo::domain
