#pragma once
// A case-file aircraft written as Nastran bulk data (flexmdo-loads
// export-bdf): its beams as 3-D CBAR chains, its sections as CONM2s, each
// surface on an RBE2 arm to its fuselage node, GRID 1 at the fuselage
// roots; and the beams as GRID chains for a case that reads the deck back
// (aircraft: {nastran_bulk_data, reference_grid: 1, beams: [{grids}]}).
// docs/loads.md, "Export to bulk data".
#include "flexmdo/loads/structure.hpp"

#include <string>
#include <vector>

namespace flexmdo::loads {

struct BulkDataExportOptions {
  /// The case-file beams are rigid axially and in their plane; the deck
  /// gives them EA and in-plane EI this many times their bending stiffness
  /// (EA per 1 m^2), [1e2, 1e8].
  double rigid_factor = 1e6;
  double e_Pa = 70e9;   ///< the MAT1 the sections are written with (I = EI / E, J = GJ / G)
  double g_Pa = 27e9;
};

struct BulkDataExport {
  std::string deck;                           ///< the bulk data (free field, full precision)
  std::vector<std::vector<int>> chains;       ///< per beam: its GRIDs, root first
};

/// InvalidInput for an aircraft the deck cannot say: fuselage beams that do
/// not start at one point, or a Nastran aircraft (already a deck).
BulkDataExport export_bulk_data(const LinearModel& model, const BulkDataExportOptions& options = {});

}  // namespace flexmdo::loads
