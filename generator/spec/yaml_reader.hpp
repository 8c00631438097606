#pragma once
// The spec reader's walk over one YAML document: every accessor names the key path it reads and
// fails at the offending token (file:line:column), so each block reader (spec_reader.cpp,
// control_block.cpp) reports errors the same way.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io/text.hpp"
#include "spec/given.hpp"
#include "spec/spec.hpp"
#include "spec/spec_reader.hpp"

namespace pcdgen {

// Levenshtein distance, for "did you mean" hints on unknown keys.
std::size_t edit_distance(const std::string& a, const std::string& b);
// "a mapping", "a list", "a scalar", "empty": what a node is, for messages.
const char* kind_name(const YAML::Node& n);

// Walks one YAML document with locations; every accessor names the key path it reads.
class YamlReader {
 public:
  YamlReader(std::string file, const std::string& source) : file_(std::move(file)), source_(source) {}

  SourceLocation at(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    if (m.line < 0) return {file_, 0, 0};
    return {file_, m.line + 1, m.column + 1};
  }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& message) const { throw SpecError(at(n), message); }

  void expect_map(const YAML::Node& n, const std::string& what) const {
    if (!n.IsMap()) fail(n, "'" + what + "' must be a mapping, not " + kind_name(n));
  }
  void expect_list(const YAML::Node& n, const std::string& what) const {
    if (!n.IsSequence()) fail(n, "'" + what + "' must be a list, not " + kind_name(n));
  }

  // Rejects keys outside `allowed`, with the closest allowed key as a hint.
  void check_keys(const YAML::Node& map, const std::vector<std::string>& allowed, const std::string& what) const {
    std::set<std::string> seen;
    for (const auto& item : map) {
      const std::string key = scalar_text(item.first, what + " key");
      if (!seen.insert(key).second) fail(item.first, "key '" + key + "' appears twice in " + what);
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string hint, best;
      std::size_t best_d = 3;
      for (const auto& a : allowed) {
        std::size_t d = edit_distance(key, a);
        if (d < best_d) best_d = d, best = a;
      }
      if (!best.empty()) hint = " (did you mean '" + best + "'?)";
      fail(item.first, "unknown key '" + key + "' in " + what + hint + "; allowed: " + joined(allowed));
    }
  }

  std::string scalar_text(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, "'" + what + "' must be a scalar, not " + kind_name(n));
    return n.Scalar();
  }

  double number(const YAML::Node& n, const std::string& what) const {
    const std::string text = scalar_text(n, what);
    std::istringstream in(text);
    double v = 0;
    in >> v;
    if (in.fail() || !in.eof() || !std::isfinite(v))
      fail(n, "'" + what + "' must be a finite number, not '" + text + "'");
    // Subnormal numbers underflow in CLN's floating point (and are no physical value anyway).
    if (v != 0 && !std::isnormal(v))
      fail(n, "'" + what + "' = " + text + " is too close to zero to compute with (|x| < 2.2e-308)");
    return v;
  }

  double positive(const YAML::Node& n, const std::string& what) const {
    const double v = number(n, what);
    if (!(v > 0)) fail(n, "'" + what + "' must be positive");
    return v;
  }
  double non_negative(const YAML::Node& n, const std::string& what) const {
    const double v = number(n, what);
    if (v < 0) fail(n, "'" + what + "' must not be negative");
    return v;
  }

  int integer(const YAML::Node& n, const std::string& what) const {
    const double v = number(n, what);
    if (v != std::floor(v)) fail(n, "'" + what + "' must be an integer");
    if (std::abs(v) > 1e9) fail(n, "'" + what + "' = " + scalar_text(n, what) + " is too large");
    return static_cast<int>(v);
  }

  Name name(const YAML::Node& n, const std::string& what) const {
    Name out{scalar_text(n, what), at(n)};
    const std::string problem = name_problem(out.text);
    if (!problem.empty()) fail(n, "bad name '" + out.text + "' for " + what + ": " + problem);
    return out;
  }

  // An expression text; the location points at its first character (inside quotes).
  ExprText expr(const YAML::Node& n, const std::string& what) const {
    ExprText out{scalar_text(n, what), at(n), {}};
    while (!out.text.empty() && std::isspace(static_cast<unsigned char>(out.text.back()))) out.text.pop_back();
    if (out.text.empty()) fail(n, "'" + what + "' is an empty expression");
    align(n, out);
    if (!out.positions.empty() && out.positions[0].first > 0)
      out.where = {file_, out.positions[0].first, out.positions[0].second};
    return out;
  }

  // Maps each character of a (possibly folded) scalar back to its source line and column by
  // walking the source from the node's start: a character matches itself, and folding only
  // removes line breaks and indentation. Stops at the first character it cannot align.
  void align(const YAML::Node& n, ExprText& e) const {
    const YAML::Mark m = n.Mark();
    if (m.pos < 0 || static_cast<std::size_t>(m.pos) >= source_.size()) return;
    std::size_t p = static_cast<std::size_t>(m.pos);
    int line = m.line + 1, column = m.column + 1;
    auto advance = [&] {
      if (source_[p] == '\n')
        ++line, column = 1;
      else
        ++column;
      ++p;
    };
    const char first = source_[p];
    if (first == '|' || first == '>') {  // block scalar: its text starts on the next line
      while (p < source_.size() && source_[p] != '\n') advance();
    } else if (first == '"' || first == '\'') {
      advance();
    }
    e.positions.assign(e.text.size(), {0, 0});
    for (std::size_t i = 0; i < e.text.size(); ++i) {
      const char c = e.text[i];
      while (p < source_.size() && source_[p] != c && std::isspace(static_cast<unsigned char>(source_[p]))) advance();
      if (p >= source_.size() || source_[p] != c) {
        if (!std::isspace(static_cast<unsigned char>(c))) break;  // escapes etc.: keep what aligned
        continue;                                                 // a folded line break became a space
      }
      e.positions[i] = {line, column};
      advance();
    }
  }

  std::vector<Name> names(const YAML::Node& n, const std::string& what) const {
    expect_list(n, what);
    std::vector<Name> out;
    for (const auto& item : n) out.push_back(name(item, what));
    return out;
  }

  std::vector<ExprText> exprs(const YAML::Node& n, const std::string& what) const {
    expect_list(n, what);
    std::vector<ExprText> out;
    for (const auto& item : n) out.push_back(expr(item, what));
    return out;
  }

  // name -> scalar expression, or (multi-agent) name -> list of per-agent expressions.
  // A mapping's key as a name, rejecting a key given twice (YAML would keep one silently).
  Name unique_key(const YAML::Node& key, std::set<std::string>& seen, const std::string& what) const {
    Name out = name(key, what + " key");
    if (!seen.insert(out.text).second) fail(key, "'" + out.text + "' is given twice in " + what);
    return out;
  }

  std::map<std::string, AgentValues> values_by_name(const YAML::Node& n, const std::string& what) const {
    expect_map(n, what);
    std::map<std::string, AgentValues> out;
    std::set<std::string> seen;
    for (const auto& item : n) {
      const Name key = unique_key(item.first, seen, what);
      AgentValues v{{}, at(item.first)};
      if (item.second.IsSequence()) {
        v.values = exprs(item.second, what + "." + key.text);
        if (v.values.empty()) fail(item.second, "'" + what + "." + key.text + "' is empty");
      } else {
        v.values.push_back(expr(item.second, what + "." + key.text));
      }
      out.emplace(key.text, std::move(v));
    }
    return out;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
  const std::string& source_;
};

// `uncertain` is allowed for the system's parameters only (gains are the controller's own).
void read_parameters(const YamlReader& rd, const YAML::Node& n, std::vector<Parameter>& out, const std::string& what);

// The number fields of one settings struct (runtime/pcdgen/settings.hpp has the keys, the signs
// and the defaults), allowed beside `other` keys the caller reads itself.
template <class Settings, std::size_t N>
void read_number_fields(const YamlReader& rd, const YAML::Node& n, const std::string& what,
                        const std::array<NumberField<Settings>, N>& fields, Given<Settings>& out,
                        const std::vector<std::string>& before = {}, const std::vector<std::string>& after = {}) {
  rd.expect_map(n, what);
  std::vector<std::string> allowed = before;
  for (const auto& f : fields) allowed.emplace_back(f.key);
  allowed.insert(allowed.end(), after.begin(), after.end());
  rd.check_keys(n, allowed, "'" + what + "'");
  out.where = rd.at(n);
  for (const auto& f : fields) {
    const std::string key(f.key);
    const YAML::Node v = n[key];
    if (!v) continue;
    const std::string path = what + "." + key;
    out.value.*f.member = f.sign == Sign::positive ? rd.positive(v, path) : rd.non_negative(v, path);
    out.given.insert(key);
  }
}

}  // namespace pcdgen
