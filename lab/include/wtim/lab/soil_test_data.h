// The CSV files of the standard soil tests, read strictly: a header row names
// the columns (any order; unknown columns are an error, so that a misspelt
// optional column is not silently ignored), one reading per row, no quoting.
// A bad row is rejected with its line and the column and value at fault, and
// counted; it is never silently dropped.
//
// Plate sinkage (bevameter), one row per reading of a plate test:
//   plate_width_m    b [m]: the smaller dimension of a rectangular plate, the
//                    radius of a circular one (Bekker's convention), > 0
//   sinkage_m        z [m], > 0
//   pressure_Pa      p [Pa], > 0
//   optional: pressure_std_Pa (sigma of p [Pa], > 0), test (a label)
//
// Shear box or annular shear ring, one row per reading of a shear curve:
//   normal_stress_Pa      sigma_n [Pa] of the curve, > 0
//   shear_displacement_m  j [m], >= 0
//   shear_stress_Pa       tau [Pa], finite
//   optional: shear_stress_std_Pa (sigma of tau [Pa], > 0), test (a label;
//   without it a curve is the set of rows of one normal stress)
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "wtim/io/measurement_csv.h"

namespace wtim::lab {

struct PlateReading {
  int line = 0;
  std::string test;
  double plate_width_m = 0.0, sinkage_m = 0.0, pressure_Pa = 0.0;
  std::optional<double> pressure_std_Pa;
};

struct ShearReading {
  int line = 0;
  std::string test;
  double normal_stress_Pa = 0.0, shear_displacement_m = 0.0, shear_stress_Pa = 0.0;
  std::optional<double> shear_stress_std_Pa;
};

template <typename Row>
struct SoilTestTable {
  std::string source;
  std::vector<Row> rows;
  std::vector<RejectedRow> rejected;  ///< line and reason (column and value)
};

using PlateTable = SoilTestTable<PlateReading>;
using ShearTable = SoilTestTable<ShearReading>;

/// Throw std::runtime_error for an unreadable file or a bad header (naming
/// the missing or unknown column); bad rows go to `rejected`.
PlateTable read_plate_csv(const std::string& path);
PlateTable parse_plate_csv(std::istream& in, const std::string& source_name);
ShearTable read_shear_csv(const std::string& path);
ShearTable parse_shear_csv(std::istream& in, const std::string& source_name);

}  // namespace wtim::lab
