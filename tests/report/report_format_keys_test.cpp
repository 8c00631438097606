// The JSON report against docs/report-format.md, both ways: every key path the reports of a
// representative set of specs emit is documented, and every documented key is emitted by at
// least one of them. The document's key tables are read as data (the rules are in its section
// "JSON schema"): a table whose header starts with `key` or `key in `P`, `Q`` lists paths
// relative to the root or to each P; `a.b` is key b of object a, `a[]` an element of list a, and
// `*` any name of a map, as is every key whose type reads `object K → V`.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/witness.hpp"
#include "report/analyze_in_process.hpp"
#include "report/json_report.hpp"
#include "support/golden.hpp"

namespace pcdgen {
namespace {

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// The cells of a Markdown table row; `\|` is a pipe inside a cell.
std::vector<std::string> table_cells(const std::string& row) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t i = 1; i < row.size(); ++i) {  // row[0] is the leading '|'
    if (row[i] == '\\' && i + 1 < row.size() && row[i + 1] == '|') {
      cell += '|';
      ++i;
    } else if (row[i] == '|') {
      cells.push_back(trimmed(cell));
      cell.clear();
    } else {
      cell += row[i];
    }
  }
  return cells;
}

std::vector<std::string> backticked(const std::string& text) {
  std::vector<std::string> items;
  static const std::regex code("`([^`]*)`");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), code); it != std::sregex_iterator(); ++it)
    items.push_back((*it)[1]);
  return items;
}

// `a.b[][]` -> `a.b`: a path of a list element names its list.
std::string without_list_marks(std::string path) {
  while (path.size() >= 2 && path.compare(path.size() - 2, 2, "[]") == 0) path.resize(path.size() - 2);
  return path;
}

struct DocumentedKeys {
  std::vector<std::string> rows;  // every path a key table lists, as written
  std::set<std::string> maps;     // paths of map objects (names under them read as `*`)
};

DocumentedKeys read_documented_keys(const std::string& document) {
  DocumentedKeys doc;
  std::istringstream lines(document);
  std::string line;
  bool in_table = false;
  std::vector<std::string> prefixes;  // empty: not a key table
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] != '|') {
      in_table = false;
      continue;
    }
    const std::vector<std::string> cells = table_cells(line);
    if (!in_table) {  // the header
      in_table = true;
      prefixes.clear();
      if (cells.empty()) continue;
      if (cells[0] == "key")
        prefixes.push_back("");
      else if (cells[0].rfind("key in ", 0) == 0)
        for (const std::string& p : backticked(cells[0])) prefixes.push_back(p + ".");
      continue;
    }
    if (prefixes.empty() || cells.size() < 2 || cells[0].rfind("---", 0) == 0) continue;
    for (const std::string& prefix : prefixes)
      for (const std::string& key : backticked(cells[0])) {
        doc.rows.push_back(prefix + key);
        if (cells[1].find("→") != std::string::npos && cells[1].rfind("object", 0) == 0) {
          doc.maps.insert(without_list_marks(prefix + key));
          doc.rows.push_back(prefix + key + ".*");  // its names
        }
      }
  }
  for (const std::string& row : doc.rows)  // `a.*.b` makes `a` a map too
    for (std::size_t at = row.find(".*"); at != std::string::npos; at = row.find(".*", at + 2))
      doc.maps.insert(without_list_marks(row.substr(0, at)));
  return doc;
}

// A path with every name under a map replaced by `*` (keeping its `[]`).
std::string normalised(const std::string& path, const std::set<std::string>& maps) {
  std::string out;
  std::istringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (!out.empty() && maps.count(without_list_marks(out)))
      part = "*" + part.substr(std::min(part.find('['), part.size()));
    out += (out.empty() ? "" : ".") + part;
  }
  return out;
}

// Every key path of `v`, normalised; lists add `[]` to the path of their elements.
void collect_paths(const nlohmann::json& v, const std::string& path, const std::set<std::string>& maps,
                   std::set<std::string>& out) {
  if (v.is_object()) {
    const bool map = maps.count(without_list_marks(path)) > 0;
    for (const auto& [key, child] : v.items()) {
      const std::string p = path.empty() ? key : path + "." + (map ? "*" : key);
      out.insert(p);
      collect_paths(child, p, maps, out);
    }
  } else if (v.is_array()) {
    for (const auto& child : v) collect_paths(child, path + "[]", maps, out);
  }
}

// A documented path and all its ancestors (`a.b[].c` gives `a`, `a.b`, `a.b[].c`).
void with_ancestors(const std::string& path, std::set<std::string>& out) {
  for (std::size_t at = path.find('.'); at != std::string::npos; at = path.find('.', at + 1)) {
    out.insert(without_list_marks(path.substr(0, at)));
  }
  out.insert(without_list_marks(path));
}

// The specs whose reports are checked: the systems of systems/ (but wmr_experiment3, whose
// analysis takes 9 s and whose keys are wmr_formation4's), and specs that reach what those do
// not: singular sets of the basis, an undecided claim, a profile design, the reasons of what
// could not be done.
const char* kSpecs[] = {
    "systems/hopping_robot.yaml",
    "systems/vertical_coin.yaml",
    "systems/wmr.yaml",
    "systems/wmr_formation4.yaml",
    "tests/analysis/specs/new_systems/normal_plane_sphere.yaml",
    "tests/analysis/specs/new_systems/free_body_offset_com.yaml",  // β ≠ 0: lemma1.findings with witnesses
    "tests/analysis/specs/claims/undecided_coupling.yaml",
    "tests/design/specs/hopping_quartic.yaml",
    "tests/report/specs/coin_without_certificate_or_design.yaml",
    "tests/report/specs/coin_without_controller.yaml",
    "systems/vertical_coin_obstacles.yaml",           // the obstacles section with discs
    "tests/report/specs/coin_obstacle_polygon.yaml",  // and a polygon
};

// No valid spec refutes a claim of a correct pcdgen (a refuted structure claim is an input
// error, and tests/analysis/claims_test.cpp refutes claims in-process), so the keys of a refuted
// and of an undecided claim come from the report's own claim_json.
void collect_claim_paths(const std::set<std::string>& maps, std::set<std::string>& out) {
  Claim refuted, undecided;
  refuted.symbolic = Verdict::refuted;
  refuted.witness = Witness{"entry", "point", "1", true, {}};
  undecided.symbolic = Verdict::not_decided;
  for (const Claim* c : {&refuted, &undecided}) {
    collect_paths(claim_json(*c), "checks.structure.claims[]", maps, out);
    collect_paths(claim_json(*c), "checks.prop1.claims[]", maps, out);
    collect_paths(claim_json(*c), "checks.lemma1", maps, out);
  }
}

TEST(ReportFormat, JsonKeysAreTheDocumentedOnes) {
  const DocumentedKeys doc =
      read_documented_keys(test::read_whole_file(std::string(PCDGEN_SOURCE_DIR) + "/docs/report-format.md"));
  ASSERT_GT(doc.rows.size(), 100u) << "docs/report-format.md: the key tables were not found";
  std::set<std::string> documented, rows;
  for (const std::string& row : doc.rows) {
    rows.insert(without_list_marks(normalised(row, doc.maps)));
    with_ancestors(normalised(row, doc.maps), documented);
  }

  std::set<std::string> emitted;
  for (const char* spec : kSpecs) {
    std::set<std::string> paths;
    collect_paths(test::analyze_in_process(spec).json, "", doc.maps, paths);
    for (const std::string& p : paths)
      EXPECT_TRUE(documented.count(p)) << spec << " emits `" << p << "`, which docs/report-format.md does not document";
    emitted.insert(paths.begin(), paths.end());
  }
  std::set<std::string> claims;
  collect_claim_paths(doc.maps, claims);
  for (const std::string& p : claims)
    EXPECT_TRUE(documented.count(p)) << "a claim emits `" << p << "`, which docs/report-format.md does not document";
  emitted.insert(claims.begin(), claims.end());
  for (const std::string& row : rows)
    EXPECT_TRUE(emitted.count(row)) << "docs/report-format.md documents `" << row
                                    << "`, which no report of the checked specs emits";
}

}  // namespace
}  // namespace pcdgen
