#include "sim/decimation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace pcdgen {
namespace {

std::string_view next_line(std::string_view text, std::size_t& at) {
  const std::size_t end = text.find('\n', at);
  const std::size_t stop = end == std::string_view::npos ? text.size() : end;
  std::string_view line = text.substr(at, stop - at);
  at = end == std::string_view::npos ? text.size() : end + 1;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

std::vector<std::string> split_header(std::string_view line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.emplace_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

// from_chars reads "inf" and "nan" but not a leading '+', which to_chars never writes.
bool parse_number(std::string_view field, double& value) {
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  return ec == std::errc() && end == field.data() + field.size();
}

}  // namespace

CsvShape csv_shape(std::string_view text) {
  CsvShape shape;
  std::size_t at = 0;
  const std::string_view head = next_line(text, at);
  if (head.empty()) throw std::runtime_error("the simulation CSV has no header");
  shape.header = split_header(head);
  while (at < text.size())
    if (!next_line(text, at).empty()) ++shape.rows;
  return shape;
}

void for_each_csv_row(std::string_view text, std::size_t columns,
                      const std::function<void(std::size_t, const std::vector<double>&)>& row) {
  std::size_t at = 0;
  next_line(text, at);
  std::vector<double> values(columns);
  for (std::size_t index = 0; at < text.size();) {
    const std::string_view line = next_line(text, at);
    if (line.empty()) continue;
    std::size_t start = 0, fields = 0;
    for (bool more = true; more; ++fields) {
      const std::size_t comma = line.find(',', start);
      const std::size_t stop = comma == std::string_view::npos ? line.size() : comma;
      more = comma != std::string_view::npos;
      if (fields < columns && !parse_number(line.substr(start, stop - start), values[fields]))
        throw std::runtime_error(
            fmt::format("the simulation CSV's row {} has no number in column {}", index + 1, fields + 1));
      start = stop + 1;
    }
    if (fields != columns)
      throw std::runtime_error(
          fmt::format("the simulation CSV's row {} has {} fields, its header {}", index + 1, fields, columns));
    row(index++, values);
  }
}

std::size_t decimation_stride(std::size_t rows, std::size_t max_items) {
  if (max_items == 0 || rows <= max_items) return 1;
  return (rows + max_items - 1) / max_items;
}

std::vector<std::size_t> frame_rows(std::size_t rows, std::size_t max_frames) {
  std::vector<std::size_t> out;
  const std::size_t stride = decimation_stride(rows, max_frames);
  for (std::size_t k = 0; k < rows; k += stride) out.push_back(k);
  if (rows > 0 && out.back() != rows - 1) out.push_back(rows - 1);
  return out;
}

std::string min_max_decimated_csv(std::string_view text, std::size_t max_buckets, std::size_t& stride) {
  const CsvShape shape = csv_shape(text);
  stride = 1;
  if (shape.rows <= 2 * max_buckets) return std::string(text);
  stride = decimation_stride(shape.rows, max_buckets);
  std::size_t at = 0;
  std::string out(next_line(text, at));
  out += '\n';
  const std::size_t n = shape.header.size();
  // Per column: the bucket's min and max with the row where each occurred (NaN wins, as a gap).
  std::vector<double> lo(n), hi(n);
  std::vector<std::size_t> lo_at(n), hi_at(n);
  double t_first = 0, t_last = 0;
  std::size_t in_bucket = 0;
  const auto flush = [&] {
    std::string first, second;
    for (std::size_t c = 0; c < n; ++c) {
      const bool min_first = lo_at[c] <= hi_at[c];
      const double a = c == 0 ? t_first : min_first ? lo[c] : hi[c];
      const double b = c == 0 ? t_last : min_first ? hi[c] : lo[c];
      first += fmt::format("{}{}", c ? "," : "", a);
      second += fmt::format("{}{}", c ? "," : "", b);
    }
    out += first + "\n" + second + "\n";
    in_bucket = 0;
  };
  for_each_csv_row(text, n, [&](std::size_t index, const std::vector<double>& v) {
    if (in_bucket == 0) {
      lo = hi = v;
      std::fill(lo_at.begin(), lo_at.end(), index);
      std::fill(hi_at.begin(), hi_at.end(), index);
      t_first = v[0];
    } else {
      for (std::size_t c = 0; c < n; ++c) {
        if (std::isnan(lo[c])) continue;
        if (std::isnan(v[c])) {
          lo[c] = hi[c] = v[c];
        } else if (v[c] < lo[c]) {
          lo[c] = v[c], lo_at[c] = index;
        } else if (v[c] > hi[c]) {
          hi[c] = v[c], hi_at[c] = index;
        }
      }
    }
    t_last = v[0];
    if (++in_bucket == stride) flush();
  });
  if (in_bucket > 0) flush();
  return out;
}

}  // namespace pcdgen
