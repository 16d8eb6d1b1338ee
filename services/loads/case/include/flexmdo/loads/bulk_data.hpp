#pragma once
// Nastran bulk data -> a 3-D beam-stick model (stick_model.hpp): GRID (CP
// and CD through CORD2R), CBAR and CBEAM with PBAR, PBARL (BAR, TUBE, I,
// BOX), PBEAM (end A) and MAT1, CONM2, RBE2, SPC1, INCLUDE; small-field,
// large-field and free-field (comma) formats with continuation lines.
// Units: the deck's numbers are taken as SI (N, m, kg, s). Other cards are
// listed once with their count (StickModel::ignored_cards), not errors.
// Errors name the file, line, card, field and value (docs/loads.md).
#include "flexmdo/loads/stick_model.hpp"

#include <string>
#include <vector>

namespace flexmdo::loads {

/// Reads a bulk data file (and what it INCLUDEs). Lines before BEGIN BULK,
/// when there is one, and after ENDDATA are not read.
StickModel read_bulk_data(const std::string& path);
/// The same from text; `source` names it in messages, INCLUDEs are
/// relative to `directory`.
StickModel read_bulk_data_text(const std::string& text, const std::string& source, const std::string& directory = ".");

/// The model written back as bulk data (free field, 17 digits), so that
/// read_bulk_data_text gives the same model: every property with its own
/// MAT1, displacement systems as CORD2Rs, CONM2 and CONM1 in basic; cards
/// the model did not read are not written. How a Nastran aircraft travels
/// in a LoadsRequest.
std::string write_bulk_data(const StickModel& model);

/// A Nastran real field: "1.5", "-2.", ".5", "1.5E3", "1.5+3" (= 1.5E3),
/// "1.-4", "2.5D-2". InvalidInput naming `where` when it is none.
double nastran_real(const std::string& field, const std::string& where);

/// A PBARL section's A, I1, I2, J (I12 is 0 for these shapes). DIM1..n as
/// Nastran's PBARL (element y along the vertical of its figures):
///   BAR:  DIM1 width (z), DIM2 height (y)
///   TUBE: DIM1 outer radius, DIM2 inner radius
///   I:    DIM1 height, DIM2 bottom flange width, DIM3 top flange width,
///         DIM4 web thickness, DIM5 bottom flange and DIM6 top flange thickness
///   BOX:  DIM1 width, DIM2 height, DIM3 top and bottom wall thickness, DIM4 side wall thickness
struct SectionConstants {
  double area_m2 = 0, i1_m4 = 0, i2_m4 = 0, j_m4 = 0;
};
SectionConstants pbarl_section(const std::string& type, const std::vector<double>& dims, const std::string& where);

}  // namespace flexmdo::loads
