#pragma once
// Reducing a simulation's CSV (one row per control sample, hundreds of thousands of rows for a long
// run) to what a screen or a figure can show, without hiding what matters:
//
// - frames (the run viewer): row k·stride for k = 0, 1, … with stride = ⌈rows / max_frames⌉, and
//   the last row too when the stride skips it, so the first and the final state are always shown;
//   frame k stands for the rows from its own up to the next frame's (the bucket), whose min and
//   max the viewer draws so a spike between frames stays visible.
// - plots (gnuplot): the rows in buckets of `stride` rows, each bucket written as two rows that
//   hold, column by column, its min and its max in the order they occurred (t: the bucket's first
//   and last time), so every extreme (a spike, a saturated input) is on the curve.
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace pcdgen {

// The header's column names and the number of data rows of a CSV text (throws on a text without
// a header).
struct CsvShape {
  std::vector<std::string> header;
  std::size_t rows = 0;
};
CsvShape csv_shape(std::string_view text);

// Calls `row(index, values)` for every data row, the values parsed as doubles (inf and nan too).
// Throws std::runtime_error naming the row and column of a field that is not a number, or a row
// whose field count differs from the header's.
void for_each_csv_row(std::string_view text, std::size_t columns,
                      const std::function<void(std::size_t, const std::vector<double>&)>& row);

// The stride of the rule above: ⌈rows / max_items⌉, at least 1.
std::size_t decimation_stride(std::size_t rows, std::size_t max_items);

// The frame rows (indices into the data rows) of the rule above.
std::vector<std::size_t> frame_rows(std::size_t rows, std::size_t max_frames);

// The CSV for a figure: unchanged when it has at most 2·max_buckets rows, else the min/max
// buckets of the rule above (about 2·max_buckets rows). `stride` is set to the bucket size
// (1: unchanged).
std::string min_max_decimated_csv(std::string_view text, std::size_t max_buckets, std::size_t& stride);

}  // namespace pcdgen
