#pragma once
// The sidecar `<stem>.csv.json` of `pcdgen simulate`: each column of the run's CSV with its unit
// and meaning, as a Frictionless Table Schema (https://specs.frictionlessdata.io/table-schema/),
// so that a reader (pandas, frictionless, a lab's own script) knows what every number is without
// the docs. Units come from the spec's `units` block (angles are rad); a derived column's unit
// follows from its coordinate's or input's (d<x>: m/s for x in m; tau_<theta>: N m for theta in
// rad); where nothing says, `unit` is null rather than a guess.
#include <string>
#include <string_view>
#include <vector>

namespace pcdgen {

struct CsvColumnUnits {
  std::vector<std::string> coordinates, coordinate_units;  // q = [s; r], "" = not stated
  std::vector<std::string> inputs, input_units;
  std::size_t ns = 0;  // how many of the coordinates are s
};

// The schema of the CSV whose first line is `header` (the column names, comma-separated); a
// column the rules below do not know is listed with its name only, so the schema always has one
// field per column, in order.
std::string csv_table_schema(const CsvColumnUnits& units, std::string_view header);

// The unit of a rate of change of a quantity in `unit` ("" if that is ""): m → m/s, kg m → (kg m)/s.
std::string per_second(const std::string& unit);
// The unit of the generalized force that does work on a coordinate in `unit`: m → N, rad → N m;
// "" for any other unit (the spec's parameters are not checked for SI).
std::string generalized_force_unit(const std::string& unit);

}  // namespace pcdgen
