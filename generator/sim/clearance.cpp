#include "sim/clearance.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

namespace pcdgen {

namespace {

// The CSV's fields of one row, as views.
std::vector<std::string_view> fields(std::string_view row) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = row.find(',', start);
    out.push_back(row.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

double number(std::string_view field, std::size_t line, std::size_t k) {
  double v = 0;
  const auto r = std::from_chars(field.data(), field.data() + field.size(), v);
  if (r.ec != std::errc() || r.ptr != field.data() + field.size())
    throw std::runtime_error(fmt::format("the simulator's CSV row {} has no number in field {}", line + 1, k + 1));
  return v;
}

// The pairs (command, applied) of the header's inputs: u_cmd_NAME and NAME.
std::vector<std::pair<std::size_t, std::size_t>> input_columns(const std::vector<std::string_view>& header) {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  constexpr std::string_view prefix = "u_cmd_";
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (header[k].substr(0, prefix.size()) != prefix) continue;
    const std::string_view name = header[k].substr(prefix.size());
    for (std::size_t a = 0; a < header.size(); ++a)
      if (header[a] == name) pairs.emplace_back(k, a);
  }
  return pairs;
}

}  // namespace

std::string add_clearance_columns(const ObstacleSetup& o, unsigned ns, const std::string& csv,
                                  nlohmann::json& summary) {
  const std::vector<std::string> names = clearance_names(o);
  std::vector<double> least(names.size(), std::numeric_limits<double>::infinity()), at(names.size(), 0);
  std::string out;
  out.reserve(csv.size() + csv.size() / 4);
  std::vector<double> s(ns);
  std::vector<std::pair<std::size_t, std::size_t>> inputs;
  ContactApproach contact;
  std::size_t start = 0, line = 0, samples = 0;
  while (start < csv.size()) {
    std::size_t end = csv.find('\n', start);
    if (end == std::string::npos) end = csv.size();
    const std::string_view row(csv.data() + start, end - start);
    out.append(row);
    if (line == 0) {
      inputs = input_columns(fields(row));
      for (const auto& name : names) out += ",clearance_" + name;
    } else if (!row.empty()) {
      // t, then the coordinates: s is fields 1 … ns; the inputs' command and applied value after them.
      const std::vector<std::string_view> f = fields(row);
      if (f.size() <= ns)
        throw std::runtime_error(
            fmt::format("the simulator's CSV row {} has no number in field {}", line + 1, f.size() + 1));
      const double t = number(f[0], line, 0);
      for (unsigned k = 0; k < ns; ++k) s[k] = number(f[k + 1], line, k + 1);
      bool clipped = false;
      for (const auto& [cmd, applied] : inputs) {
        if (std::max(cmd, applied) >= f.size())
          throw std::runtime_error(fmt::format("the simulator's CSV row {} is shorter than its header", line + 1));
        clipped = clipped || input_clipped(number(f[cmd], line, cmd), number(f[applied], line, applied));
      }
      const std::vector<double> c = clearances(o, s.data());
      double row_least = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < c.size(); ++k) {
        char text[32];
        const auto w = std::to_chars(text, text + sizeof text, c[k]);
        out += ',';
        out.append(text, w.ptr);
        if (!(c[k] >= least[k])) least[k] = c[k], at[k] = t;  // a NaN counts as the least
        row_least = least_of(row_least, c[k]);
      }
      contact.observe(t, row_least, clipped);
      ++samples;
    }
    out += '\n';
    start = end + 1;
    ++line;
  }
  nlohmann::json j;
  double overall = std::numeric_limits<double>::infinity();
  std::string which;
  for (std::size_t k = 0; k < names.size(); ++k) {
    j[names[k]] = {{"least", std::isfinite(least[k]) ? nlohmann::json(least[k]) : nlohmann::json()}, {"t", at[k]}};
    if (!(least[k] >= overall)) overall = least[k], which = names[k];
  }
  j["least"] = std::isfinite(overall) ? nlohmann::json(overall) : nlohmann::json();
  j["least_to"] = which;
  j["samples"] = samples;
  j["positive"] = samples > 0 && overall > 0;
  // The approach to the first contact (runtime/pcdgen/clearance.hpp): null if none.
  j["contact"] = contact.touched ? nlohmann::json{{"t", contact.t},
                                                  {"approach_samples", contact.approach_samples},
                                                  {"clipped_samples", contact.clipped_samples}}
                                 : nlohmann::json();
  summary["clearance"] = j;
  return out;
}

}  // namespace pcdgen
