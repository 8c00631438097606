#include "sim/clearance.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace pcdgen {

std::string add_clearance_columns(const ObstacleSetup& o, unsigned ns, const std::string& csv,
                                  nlohmann::json& summary) {
  const std::vector<std::string> names = clearance_names(o);
  std::vector<double> least(names.size(), std::numeric_limits<double>::infinity()), at(names.size(), 0);
  std::string out;
  out.reserve(csv.size() + csv.size() / 4);
  std::vector<double> s(ns);
  std::size_t start = 0, line = 0, samples = 0;
  while (start < csv.size()) {
    std::size_t end = csv.find('\n', start);
    if (end == std::string::npos) end = csv.size();
    const std::string_view row(csv.data() + start, end - start);
    out.append(row);
    if (line == 0) {
      for (const auto& name : names) out += ",clearance_" + name;
    } else if (!row.empty()) {
      // t, then the coordinates: s is fields 1 … ns.
      const char* p = row.data();
      const char* const last = row.data() + row.size();
      double t = 0;
      for (unsigned k = 0; k <= ns; ++k) {
        double v = 0;
        const auto r = std::from_chars(p, last, v);
        if (r.ec != std::errc() || (r.ptr != last && *r.ptr != ','))
          throw std::runtime_error(
              fmt::format("the simulator's CSV row {} has no number in field {}", line + 1, k + 1));
        (k == 0 ? t : s[k - 1]) = v;
        p = r.ptr + (r.ptr != last);
      }
      const std::vector<double> c = clearances(o, s.data());
      for (std::size_t k = 0; k < c.size(); ++k) {
        char text[32];
        const auto w = std::to_chars(text, text + sizeof text, c[k]);
        out += ',';
        out.append(text, w.ptr);
        if (!(c[k] >= least[k])) least[k] = c[k], at[k] = t;  // a NaN counts as the least
      }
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
  summary["clearance"] = j;
  return out;
}

}  // namespace pcdgen
