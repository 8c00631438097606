// `pcdgen clearance SPEC [--csv FILE]`: the clearance of a run to the spec's obstacles, by
// sim/clearance.hpp's add_clearance_columns as `pcdgen simulate` computes it, for a run made
// elsewhere: the Python module's simulate() (generator/python/pcdgen/_clearance.py), whose arrays
// it gets as a CSV of t and q. Prints one JSON object: "names" (the clearance columns, empty
// without control.obstacles), and with --csv "columns" (one array per name, a value per row) and
// "clearance" (the summary's block).
#include <fmt/format.h>

#include <charconv>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string_view>

#include "cli/commands.hpp"
#include "io/text.hpp"
#include "model/build_model.hpp"
#include "model/obstacles.hpp"
#include "sim/clearance.hpp"
#include "spec/diagnostic.hpp"
#include "spec/spec_reader.hpp"

namespace pcdgen::cli {

namespace {

// The last `count` fields of each data row of `csv` (the columns add_clearance_columns appended).
std::vector<std::vector<double>> last_columns(const std::string& csv, std::size_t count) {
  std::vector<std::vector<double>> out(count);
  std::size_t start = csv.find('\n');
  start = start == std::string::npos ? csv.size() : start + 1;  // after the header
  while (start < csv.size()) {
    std::size_t end = csv.find('\n', start);
    if (end == std::string::npos) end = csv.size();
    const std::string_view row(csv.data() + start, end - start);
    start = end + 1;
    if (row.empty()) continue;
    std::size_t from = row.size();
    for (std::size_t k = 0; k < count; ++k) from = row.rfind(',', from - 1);
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t next = row.find(',', from + 1);
      const std::string_view field = row.substr(from + 1, next == std::string_view::npos ? next : next - from - 1);
      double v = 0;
      std::from_chars(field.data(), field.data() + field.size(), v);  // the function's own to_chars text
      out[k].push_back(v);
      from = next;
    }
  }
  return out;
}

}  // namespace

std::function<int()> add_clearance(CLI::App& app) {
  auto spec = std::make_shared<std::string>();
  auto csv = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "clearance",
      "The clearance to the spec's obstacles of a run given as a CSV of t and q (for the Python module's simulate())");
  cmd->add_option("spec", *spec, "spec file (YAML)")->required();
  cmd->add_option("--csv", *csv, "the run: a header, then rows t, q (s first)")->check(CLI::ExistingFile);
  return [cmd, spec, csv]() -> int {
    if (!cmd->parsed()) return -1;
    const Model model = build_model(read_spec_file(*spec));
    nlohmann::json out = {{"names", nlohmann::json::array()}};
    if (!model.control.obstacles) {
      std::cout << out.dump() << "\n";
      return 0;
    }
    const std::vector<std::string> names = clearance_names(*model.control.obstacles);
    for (const auto& name : names) out["names"].push_back(name);
    if (!csv->empty()) {
      const auto text = read_file(*csv);
      if (!text) throw SpecError({*csv, 0, 0}, "cannot read the run's CSV");
      nlohmann::json summary;
      const std::string with = add_clearance_columns(*model.control.obstacles, model.ns(), *text, summary);
      const std::vector<std::vector<double>> columns = last_columns(with, names.size());
      for (std::size_t k = 0; k < names.size(); ++k) out["columns"][names[k]] = columns[k];
      out["clearance"] = summary["clearance"];
    }
    std::cout << out.dump() << "\n";
    return 0;
  };
}

}  // namespace pcdgen::cli
