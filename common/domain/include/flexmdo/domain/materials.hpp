#pragma once
// The materials of the fuselage panels: fabric plies and foam cores.
#include <string>

namespace flexmdo::domain {

/// An orthotropic ply material (a woven fabric is orthotropic with E1 = E2).
struct PlyMaterial {
  std::string name;
  double e1_Pa = 0, e2_Pa = 0, g12_Pa = 0, nu12 = 0;
  double density_kg_per_m3 = 0;
  double ply_thickness_m = 0;
  double xt_Pa = 0, xc_Pa = 0, yt_Pa = 0, yc_Pa = 0, s12_Pa = 0;  ///< strengths, all > 0
};

/// Throws InvalidInput naming the material, field, value and rule.
void validate(const PlyMaterial& m);

struct CoreMaterial {
  std::string name;
  double e_Pa = 0, g_Pa = 0, density_kg_per_m3 = 0;
  double compressive_strength_Pa = 0, shear_strength_Pa = 0;
};

void validate(const CoreMaterial& c);

}  // namespace flexmdo::domain
